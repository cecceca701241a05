#include "harness/io/output_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>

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

// Writes and closes `file`, checking each; the errno of the first failure, 0 on success.
int WriteAndClose(std::FILE* file, std::string_view bytes) {
  errno = 0;
  const bool written = bytes.empty() || std::fwrite(bytes.data(), 1, bytes.size(), file) == bytes.size();
  int error = written ? 0 : (errno != 0 ? errno : EIO);
  if (std::fflush(file) != 0 && error == 0) error = errno != 0 ? errno : EIO;
  if (std::fclose(file) != 0 && error == 0) error = errno != 0 ? errno : EIO;
  return error;
}

}  // namespace

void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes) {
  // A device or pipe the user named (/dev/stdout, a fifo) cannot be replaced by a rename:
  // it is written in place, still checked.
  std::error_code status_error;
  const auto status = std::filesystem::status(path, status_error);
  if (!status_error && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status) &&
      !std::filesystem::is_directory(status)) {
    std::FILE* device = std::fopen(path.c_str(), "wb");
    if (device == nullptr) Fail(path, std::strerror(errno));
    if (const int error = WriteAndClose(device, bytes); error != 0) Fail(path, std::strerror(error));
    return;
  }
  const std::filesystem::path temporary = TemporaryName(path);
  std::FILE* file = std::fopen(temporary.c_str(), "wb");
  if (file == nullptr) Fail(path, std::strerror(errno));
  if (const int error = WriteAndClose(file, bytes); error != 0) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    Fail(path, std::strerror(error));
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    Fail(path, error.message());
  }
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
