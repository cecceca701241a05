#include "core/geometry/uv_cell.h"

#include <algorithm>
#include <limits>

namespace cuvtrack::geometry {

double UvConstraintMargin(const Vec2& x, std::size_t index, std::span<const RobotEstimate> robots) {
  const RobotEstimate& self = robots[index];
  const double to_self = (x - self.position).norm();
  double worst = -std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < robots.size(); ++j) {
    if (j == index) continue;
    worst = std::max(worst, to_self - (x - robots[j].position).norm() - (self.rho + robots[j].rho));
  }
  return worst;
}

bool IsInUvCell(const Environment& environment, const Vec2& x, std::size_t index,
                std::span<const RobotEstimate> robots) {
  return environment.Contains(x) && UvConstraintMargin(x, index, robots) <= 0.0;
}

}  // namespace cuvtrack::geometry
