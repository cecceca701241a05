#pragma once
/// @file
/// The one way the harness writes an output: nothing that looks finished unless it is.
///
/// A file is written to a temporary name beside it (unique per process and call, so two
/// processes writing the same path never mix bytes), every write and the close are checked,
/// and only a complete file is renamed onto the final name (rename is atomic on POSIX: a
/// reader sees the old file or the new one, never half of one). On failure the temporary
/// is removed and OutputError names the path and the reason.

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace cuvtrack::io {

/// An output could not be written (disk full, no permission, ...): exit 1 in `cuv`.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A file written piece by piece (a long run's trajectory) under the same contract as
/// WriteFileAtomically: the bytes go to a temporary name beside `path`, every write is
/// checked, and Commit() renames the complete file onto `path`. Destroyed uncommitted (an
/// error or an interruption half-way), it removes the temporary and leaves `path` as it was;
/// so does a process ended by SIGINT, SIGTERM or SIGHUP (a handler, installed where the signal
/// was at its default, removes every open temporary and re-raises). A device or pipe the user
/// named is written in place.
class StreamingOutputFile {
 public:
  /// Opens the temporary. Throws OutputError("cannot write <path>: <reason>").
  explicit StreamingOutputFile(std::filesystem::path path);
  StreamingOutputFile(const StreamingOutputFile&) = delete;
  StreamingOutputFile& operator=(const StreamingOutputFile&) = delete;
  ~StreamingOutputFile();

  /// Appends `bytes`. Throws OutputError on a failed write.
  void Write(std::string_view bytes);
  /// Flushes, closes and renames onto the final path. Throws OutputError; call once.
  void Commit();

 private:
  void Abandon() noexcept;

  std::filesystem::path path_;
  std::filesystem::path temporary_;  // empty when writing a device in place
  std::FILE* file_ = nullptr;
  int slot_ = -1;  // where the temporary is registered for removal on SIGINT/SIGTERM/SIGHUP
};

/// Writes `bytes` to `path` through a temporary name and an atomic rename. Throws
/// OutputError("cannot write <path>: <reason>"), leaving `path` as it was.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes);

/// Flushes standard output (both the C++ stream and C stdio below it) and throws
/// OutputError("cannot write standard output: <reason>") when anything written to it since
/// the start was lost, e.g. to /dev/full or a closed pipe.
void FlushStandardOutput();

}  // namespace cuvtrack::io
