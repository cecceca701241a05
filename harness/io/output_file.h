#pragma once
/// @file
/// The one way the harness writes an output: nothing that looks finished unless it is.
///
/// A file is written to a temporary name beside it (unique per process and call, so two
/// processes writing the same path never mix bytes), every write and the close are checked,
/// and only a complete file is renamed onto the final name (rename is atomic on POSIX: a
/// reader sees the old file or the new one, never half of one). On failure the temporary
/// is removed and OutputError names the path and the reason.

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

/// Writes `bytes` to `path` through a temporary name and an atomic rename. Throws
/// OutputError("cannot write <path>: <reason>"), leaving `path` as it was.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes);

/// Flushes standard output (both the C++ stream and C stdio below it) and throws
/// OutputError("cannot write standard output: <reason>") when anything written to it since
/// the start was lost, e.g. to /dev/full or a closed pipe.
void FlushStandardOutput();

}  // namespace cuvtrack::io
