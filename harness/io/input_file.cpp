#include "harness/io/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "harness/io/input_error.h"

namespace cuvtrack::io {
namespace {

std::string Bound(std::uint64_t max_bytes) {
  if (max_bytes % (std::uint64_t{1} << 20) == 0) return std::to_string(max_bytes >> 20) + " MiB";
  return std::to_string(max_bytes) + " bytes";
}

// Why a file of this type is no input, or empty for a regular file.
std::string Kind(mode_t mode) {
  if (S_ISREG(mode)) return "";
  if (S_ISDIR(mode)) return "is a directory";
  if (S_ISFIFO(mode)) return "is a FIFO";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "is a device";
  return "is not a regular file";
}

// Closes the descriptor on every way out.
struct Descriptor {
  int fd = -1;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string ReadInputFile(const std::string& path, std::uint64_t max_bytes) {
  struct stat before{};
  if (::stat(path.c_str(), &before) != 0) throw InputError(path, std::string("cannot be read: ") + std::strerror(errno));
  if (const std::string why = Kind(before.st_mode); !why.empty()) throw InputError(path, why);
  // O_NONBLOCK: should the path have become a FIFO since, opening it must not wait for a writer.
  Descriptor file{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (file.fd < 0) throw InputError(path, std::string("cannot be read: ") + std::strerror(errno));
  struct stat now{};
  if (::fstat(file.fd, &now) != 0) throw InputError(path, std::string("cannot be read: ") + std::strerror(errno));
  if (const std::string why = Kind(now.st_mode); !why.empty()) throw InputError(path, why);
  if (static_cast<std::uint64_t>(now.st_size) > max_bytes) {
    throw InputError(path, "is larger than the " + Bound(max_bytes) + " an input may be");
  }
  std::string text;
  text.reserve(static_cast<std::size_t>(now.st_size));
  char buffer[1 << 16];
  while (true) {
    const ssize_t got = ::read(file.fd, buffer, sizeof buffer);
    if (got < 0) {
      if (errno == EINTR) continue;
      throw InputError(path, std::string("cannot be read: ") + std::strerror(errno));
    }
    if (got == 0) break;
    if (text.size() + static_cast<std::size_t>(got) > max_bytes) {
      throw InputError(path, "is larger than the " + Bound(max_bytes) + " an input may be");  // it grew while read
    }
    text.append(buffer, static_cast<std::size_t>(got));
  }
  return text;
}

std::string ReadInputStream(std::istream& in, const std::string& name, std::uint64_t max_bytes) {
  std::string text;
  char buffer[1 << 16];
  while (in) {
    in.read(buffer, sizeof buffer);
    const auto got = static_cast<std::size_t>(in.gcount());
    if (text.size() + got > max_bytes) throw InputError(name, "is larger than the " + Bound(max_bytes) + " an input may be");
    text.append(buffer, got);
  }
  if (in.bad()) throw InputError(name, "cannot be read");
  return text;
}

bool IsRegularFile(const std::string& path) {
  struct stat s{};
  return ::stat(path.c_str(), &s) == 0 && S_ISREG(s.st_mode);
}

}  // namespace cuvtrack::io
