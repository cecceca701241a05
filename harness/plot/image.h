#pragma once
/// @file
/// Image file formats of the plots and writing rendered bytes to a file.

#include <string>

namespace cuvtrack::plot {

/// The file formats a plot can be rendered to.
enum class ImageFormat { kSvg, kPng };

/// The format named by the extension of `path`: ".svg" or ".png", in any letter case.
/// Throws std::invalid_argument for any other extension (or none).
[[nodiscard]] ImageFormat FormatFromPath(const std::string& path);

/// Writes `bytes` (e.g. a rendered SVG or PNG) to the file at `path`, replacing it only when
/// complete (io::WriteFileAtomically). Throws io::OutputError (a std::runtime_error) naming
/// the path and the reason when the file cannot be written completely.
void WriteFile(const std::string& path, const std::string& bytes);

}  // namespace cuvtrack::plot
