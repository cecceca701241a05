#pragma once
/// @file
/// The scan oracle of the cells: geometry::ComputeDiagram is checked and benchmarked against it.
/// For tests and benchmarks only, like every oracle here.

#include <span>
#include <vector>

#include "core/geometry/diagram.h"

namespace cuvtrack::oracle {

/// Every robot's candidates found by scanning the team (V_i clipped by every other robot, the 2R
/// rule's range queries by scans), O(n²) and more next to empty regions, where 2R covers most of
/// the team. The same result as geometry::ComputeDiagram bit for bit, and the same errors.
[[nodiscard]] std::vector<geometry::RobotCells> ComputeDiagramByScan(const geometry::Environment& environment,
                                                                     std::span<const geometry::RobotEstimate> robots,
                                                                     double b_buffer, const geometry::CuvOptions& options = {});

}  // namespace cuvtrack::oracle
