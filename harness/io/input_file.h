#pragma once
/// @file
/// The one way the harness reads an input file: only a regular file (or standard input where a
/// command documents "-"), checked before it is opened for reading and read with a bound, so
/// that a FIFO never blocks the tool, a device such as /dev/zero is never read without end,
/// and an oversized file is refused before a byte of it is read.

#include <cstdint>
#include <istream>
#include <string>

namespace cuvtrack::io {

/// The largest input any command reads: 512 MiB (a recording of the robots is bounded well
/// below this by its recorder; scenarios and traces are far smaller).
inline constexpr std::uint64_t kMaxInputBytes = std::uint64_t{512} << 20;

/// The whole regular file at `path`, at most `max_bytes` long. Throws InputError(path, why)
/// when it is not one: "is a directory", "is a FIFO", "is a device", "is not a regular file",
/// "is larger than the 512 MiB an input may be", or "cannot be read: <reason>".
[[nodiscard]] std::string ReadInputFile(const std::string& path, std::uint64_t max_bytes = kMaxInputBytes);

/// All of `in` (standard input), at most `max_bytes`. Throws InputError(name, why) when it is
/// longer or cannot be read.
[[nodiscard]] std::string ReadInputStream(std::istream& in, const std::string& name, std::uint64_t max_bytes = kMaxInputBytes);

/// True when `path` is a regular file that could be read (no error; for probes such as "is this
/// a recording?").
[[nodiscard]] bool IsRegularFile(const std::string& path);

}  // namespace cuvtrack::io
