#include "harness/io/output_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <utility>

namespace cuvtrack::io {
namespace {

// A name beside `path` that no other process (pid) or call (counter) uses.
std::filesystem::path TemporaryName(const std::filesystem::path& path) {
  static std::atomic<unsigned long long> counter{0};
  return path.string() + ".tmp-" + std::to_string(static_cast<long long>(::getpid())) + "-" + std::to_string(counter++);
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
  if (!IsDevice(path_)) temporary_ = TemporaryName(path_);
  errno = 0;
  file_ = std::fopen((temporary_.empty() ? path_ : temporary_).c_str(), "wb");
  if (file_ == nullptr) Fail(path_, std::strerror(LastError()));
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
