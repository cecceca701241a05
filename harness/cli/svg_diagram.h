#pragma once
/// @file
/// Drawing of a CUV diagram as SVG, in the style of the paper's Fig. 2 and 4: the environment,
/// every robot's Voronoi cell (thin grey), CUV cell (coloured outline, translucent fill), CAR
/// (dashed), uncertainty ball (circle), estimated position (square marker) and id label.

#include <span>
#include <string>

#include "core/geometry/diagram.h"
#include "core/geometry/environment.h"
#include "core/geometry/types.h"
#include "harness/plot/image.h"

namespace cuvtrack::cli {

/// Canvas geometry of the drawing.
struct SvgStyle {
  /// Length of the canvas's longer side, in px; the shorter side keeps the aspect ratio.
  double long_side_px = 800.0;
  /// Blank border around the drawing, in px.
  double margin_px = 24.0;
};

/// Renders the diagram as an SVG document (cairo's SVG surface). `robots` and `cells` are
/// parallel (cells[k] belongs to robots[k]). The output depends only on the arguments, so
/// equal inputs give byte-identical documents. Throws std::invalid_argument when the two
/// spans differ in length or the style is degenerate, std::runtime_error when cairo fails.
[[nodiscard]] std::string RenderSvgDiagram(const geometry::Environment& environment,
                                           std::span<const geometry::RobotEstimate> robots,
                                           std::span<const geometry::RobotCells> cells, const SvgStyle& style = {});

/// Writes `text` to the file at `path` (e.g. a rendered SVG), as plot::WriteFile does: throws
/// std::runtime_error naming the path and the reason when the file cannot be written completely.
inline void WriteTextFile(const std::string& path, const std::string& text) { plot::WriteFile(path, text); }

}  // namespace cuvtrack::cli
