#pragma once
/// @file
/// `cuv cells --certify`: every float cell checked against the exact CUV oracle
/// (core/oracle/exact_cuv.h).

#include <span>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/geometry/diagram.h"
#include "core/geometry/environment.h"
#include "core/oracle/exact_cuv.h"

namespace cuvtrack::cli {

/// The certificate of cells[k] (the cell of robots[k]) for every k. Slow: exact arithmetic,
/// about quadratic in the robots each cell consults. Throws std::invalid_argument when the
/// spans differ in length.
[[nodiscard]] std::vector<oracle::CellCertificate> CertifyCells(const geometry::Environment& environment,
                                                                std::span<const geometry::RobotEstimate> robots,
                                                                std::span<const geometry::RobotCells> cells);

/// {"certified": bool, "contains": bool, "gap": d_H in metres, "gap_bound": metres,
///  "outside": metres, "missing": [ids], "overlap_disagreements": [ids]}.
[[nodiscard]] nlohmann::ordered_json CertificateToJson(const oracle::CellCertificate& certificate);

}  // namespace cuvtrack::cli
