#include "harness/plot/image.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>

#include "harness/io/output_file.h"

namespace cuvtrack::plot {

ImageFormat FormatFromPath(const std::string& path) {
  const std::size_t dot = path.find_last_of('.');
  const std::size_t slash = path.find_last_of('/');
  std::string extension;
  if (dot != std::string::npos && (slash == std::string::npos || dot > slash)) extension = path.substr(dot);
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".svg") return ImageFormat::kSvg;
  if (extension == ".png") return ImageFormat::kPng;
  throw std::invalid_argument("cannot tell the image format of " + path + ": expected a .svg or .png file");
}

void WriteFile(const std::string& path, const std::string& bytes) { io::WriteFileAtomically(path, bytes); }

}  // namespace cuvtrack::plot
