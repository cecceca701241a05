#include "harness/cli/cells_certify.h"

#include <stdexcept>
#include <vector>

namespace cuvtrack::cli {

std::vector<oracle::CellCertificate> CertifyCells(const geometry::Environment& environment,
                                                  std::span<const geometry::RobotEstimate> robots,
                                                  std::span<const geometry::RobotCells> cells) {
  if (robots.size() != cells.size()) throw std::invalid_argument("CertifyCells: one cell per robot expected");
  std::vector<oracle::CellCertificate> out;
  out.reserve(cells.size());
  for (std::size_t k = 0; k < cells.size(); ++k) {
    const geometry::CuvCell cell{cells[k].cuv, cells[k].cuv_neighbors, cells[k].ball_overlaps};
    out.push_back(oracle::CertifyCuvCell(environment, robots, k, cell));
  }
  return out;
}

nlohmann::ordered_json CertificateToJson(const oracle::CellCertificate& certificate) {
  nlohmann::ordered_json out;
  out["certified"] = certificate.certified();
  out["contains"] = certificate.contains;
  out["gap"] = certificate.hausdorff;
  out["gap_bound"] = certificate.hausdorff_bound;
  out["outside"] = certificate.outside;
  out["missing"] = certificate.missing;
  out["overlap_disagreements"] = certificate.spurious;
  return out;
}

}  // namespace cuvtrack::cli
