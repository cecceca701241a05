#pragma once
/// @file
/// The output of `cuv cells`: one JSON object, robots in input order.
///
/// @code{.json}
/// {"robots": [{"id": 0, "rho": 0.3,
///    "voronoi": [[x,y],...], "cuv": [[x,y],...], "car": [[x,y],...] or null,
///    "voronoi_neighbors": [1], "cuv_neighbors": [1], "ball_overlaps": []}]}
/// @endcode

#include <span>
#include <string>

#include <nlohmann/json.hpp>

#include "core/geometry/diagram.h"

namespace cuvtrack::cli {

/// A polygon as [[x, y], ...]: the vertex order of the input (CCW), closing vertex not repeated.
[[nodiscard]] nlohmann::ordered_json PolygonToJson(const geometry::Polygon& polygon);

/// The `cuv cells` output document for the cells of a team, keys in the documented order. Throws std::logic_error when a
/// coordinate is not finite, since JSON would silently print it as null.
[[nodiscard]] nlohmann::ordered_json CellsToJson(std::span<const geometry::RobotCells> cells);

/// A CellsToJson document as text, one robot per line, without a final newline. Doubles are
/// printed in the shortest form that parses back to the same bits.
[[nodiscard]] std::string DumpCellsJson(const nlohmann::ordered_json& document);

}  // namespace cuvtrack::cli
