#include "harness/cli/cells_output.h"

#include <cmath>
#include <stdexcept>

namespace cuvtrack::cli {
namespace {

// Keeps the keys in the documented order, which reads better than sorted keys.
using json = nlohmann::ordered_json;

void RequireFinite(const geometry::Polygon& polygon, const char* what, int id) {
  for (const geometry::Vec2& p : polygon) {
    if (!p.allFinite()) {
      throw std::logic_error(std::string("internal error: non-finite vertex in the ") + what + " cell of robot " + std::to_string(id));
    }
  }
}

json RobotToJson(const geometry::RobotCells& robot) {
  RequireFinite(robot.voronoi, "Voronoi", robot.id);
  RequireFinite(robot.cuv, "CUV", robot.id);
  if (robot.car) RequireFinite(*robot.car, "CAR", robot.id);
  if (!std::isfinite(robot.rho)) throw std::logic_error("internal error: non-finite rho of robot " + std::to_string(robot.id));
  return json{{"id", robot.id},
              {"rho", robot.rho},
              {"voronoi", PolygonToJson(robot.voronoi)},
              {"cuv", PolygonToJson(robot.cuv)},
              {"car", robot.car ? PolygonToJson(*robot.car) : json(nullptr)},
              {"voronoi_neighbors", robot.voronoi_neighbors},
              {"cuv_neighbors", robot.cuv_neighbors},
              {"ball_overlaps", robot.ball_overlaps}};
}

}  // namespace

nlohmann::ordered_json PolygonToJson(const geometry::Polygon& polygon) {
  json vertices = json::array();
  for (const geometry::Vec2& p : polygon) vertices.push_back(json::array({p.x(), p.y()}));
  return vertices;
}

json CellsToJson(std::span<const geometry::RobotCells> cells) {
  json robots = json::array();
  for (const geometry::RobotCells& robot : cells) robots.push_back(RobotToJson(robot));
  return json{{"robots", std::move(robots)}};
}

std::string DumpCellsJson(const json& document) {
  // One robot per line: still a single JSON object for tools, and readable and diffable by
  // robot for people. nlohmann's dtoa (Grisu2 with a round-trip guarantee) prints the
  // shortest digits that read back to the same double, which the contract requires.
  const json& robots = document.at("robots");
  if (robots.empty()) return "{\"robots\": []}";
  std::string text = "{\"robots\": [\n";
  for (std::size_t k = 0; k < robots.size(); ++k) {
    text += "  " + robots[k].dump();
    text += k + 1 < robots.size() ? ",\n" : "\n";
  }
  text += "]}";
  return text;
}

}  // namespace cuvtrack::cli
