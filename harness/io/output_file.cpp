#include "harness/io/output_file.h"

#include <signal.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <mutex>
#include <stdexcept>
#include <utility>

namespace cuvtrack::io {
namespace {

// A name beside `path` that no other process (pid) or call (counter) uses.
std::filesystem::path TemporaryName(const std::filesystem::path& path) {
  static std::atomic<unsigned long long> counter{0};
  return path.string() + ".tmp-" + std::to_string(static_cast<long long>(::getpid())) + "-" + std::to_string(counter++);
}

// The temporaries open right now, so that SIGINT, SIGTERM or SIGHUP (Ctrl-C, a kill, a closed
// terminal) can remove them before the process dies: a slot holds a path when its flag is set.
// Fixed buffers, because the handler may only read memory and call unlink (async-signal-safe);
// a path that does not fit, or a 65th open file, is simply not registered (SIGKILL leaves
// temporaries behind anyway). A write in flight when the signal lands is lost with the process.
constexpr std::size_t kSlots = 64;
std::array<std::atomic<bool>, kSlots> slot_used{};
std::array<std::array<char, PATH_MAX>, kSlots> slot_path{};
std::mutex slot_mutex;  // registration only, never in the handler

void RemoveTemporariesAndDie(int signal_number) {
  for (std::size_t k = 0; k < kSlots; ++k)
    if (slot_used[k].load(std::memory_order_acquire)) ::unlink(slot_path[k].data());
  ::signal(signal_number, SIG_DFL);
  ::raise(signal_number);
}

// Installs the handler for each signal still at its default (a parent's SIG_IGN, e.g. nohup,
// or a handler of the embedding program is kept).
void InstallHandlersOnce() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (const int signal_number : {SIGINT, SIGTERM, SIGHUP}) {
      struct sigaction old {};
      if (::sigaction(signal_number, nullptr, &old) != 0 || old.sa_handler != SIG_DFL) continue;
      struct sigaction action {};
      action.sa_handler = RemoveTemporariesAndDie;
      sigemptyset(&action.sa_mask);
      ::sigaction(signal_number, &action, nullptr);
    }
  });
}

// The slot now holding `temporary`, or -1 when none is free or the path is too long.
int RegisterTemporary(const std::filesystem::path& temporary) {
  const std::string& path = temporary.native();
  if (path.size() + 1 > PATH_MAX) return -1;
  InstallHandlersOnce();
  const std::lock_guard<std::mutex> lock(slot_mutex);
  for (std::size_t k = 0; k < kSlots; ++k) {
    if (slot_used[k].load(std::memory_order_relaxed)) continue;
    std::memcpy(slot_path[k].data(), path.c_str(), path.size() + 1);
    slot_used[k].store(true, std::memory_order_release);
    return static_cast<int>(k);
  }
  return -1;
}

void UnregisterTemporary(int slot) {
  if (slot < 0) return;
  const std::lock_guard<std::mutex> lock(slot_mutex);
  slot_used[static_cast<std::size_t>(slot)].store(false, std::memory_order_release);
}

[[noreturn]] void Fail(const std::filesystem::path& path, const std::string& reason) {
  throw OutputError("cannot write " + path.string() + ": " + reason);
}

// The errno of a failed stdio call, EIO when it set none.
int LastError() { return errno != 0 ? errno : EIO; }

// A device or pipe the user named (/dev/stdout, a fifo) cannot be replaced by a rename.
bool IsDevice(const std::filesystem::path& path) {
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  return !error && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status) &&
         !std::filesystem::is_directory(status);
}

}  // namespace

StreamingOutputFile::StreamingOutputFile(std::filesystem::path path) : path_(std::move(path)) {
  if (!IsDevice(path_)) {
    temporary_ = TemporaryName(path_);
    slot_ = RegisterTemporary(temporary_);  // before the file exists, so no signal can miss it
  }
  errno = 0;
  file_ = std::fopen((temporary_.empty() ? path_ : temporary_).c_str(), "wb");
  if (file_ == nullptr) {
    const int error = LastError();
    UnregisterTemporary(std::exchange(slot_, -1));
    Fail(path_, std::strerror(error));
  }
}

StreamingOutputFile::~StreamingOutputFile() { Abandon(); }

void StreamingOutputFile::Abandon() noexcept {
  if (file_ != nullptr) std::fclose(file_);
  file_ = nullptr;
  if (!temporary_.empty()) {
    std::error_code ignored;
    std::filesystem::remove(temporary_, ignored);
    temporary_.clear();
  }
  UnregisterTemporary(std::exchange(slot_, -1));
}

void StreamingOutputFile::Write(std::string_view bytes) {
  if (file_ == nullptr) throw std::logic_error("StreamingOutputFile::Write after Commit");
  errno = 0;
  if (!bytes.empty() && std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    const int error = LastError();
    Abandon();
    Fail(path_, std::strerror(error));
  }
}

void StreamingOutputFile::Commit() {
  if (file_ == nullptr) throw std::logic_error("StreamingOutputFile::Commit called twice");
  errno = 0;
  int error = std::fflush(file_) != 0 ? LastError() : 0;
  if (std::fclose(file_) != 0 && error == 0) error = LastError();
  file_ = nullptr;
  if (error != 0) {
    Abandon();
    Fail(path_, std::strerror(error));
  }
  if (temporary_.empty()) return;
  std::error_code rename_error;
  std::filesystem::rename(temporary_, path_, rename_error);
  if (rename_error) {
    Abandon();
    Fail(path_, rename_error.message());
  }
  temporary_.clear();
  UnregisterTemporary(std::exchange(slot_, -1));
}

void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes) {
  StreamingOutputFile file(path);
  file.Write(bytes);
  file.Commit();
}

void FlushStandardOutput() {
  std::cout.flush();
  const bool stream_ok = static_cast<bool>(std::cout);
  errno = 0;
  const bool stdio_ok = std::fflush(stdout) == 0 && std::ferror(stdout) == 0;
  if (stream_ok && stdio_ok) return;
  const int error = errno;
  throw OutputError(std::string("cannot write standard output: ") + (error != 0 ? std::strerror(error) : "write failed"));
}

}  // namespace cuvtrack::io
