#include "core/agent/phd_regions.h"

#include <cmath>
#include <numbers>

#include "core/agent/exchange_set.h"
#include "core/agent/phd_agent.h"

namespace cuvtrack::agent {
namespace {

constexpr double kTravelMargin = 1e-6;
constexpr double kResolutionMargin = 1e-9;
constexpr double kRangeMargin = 1e-9;
constexpr int kExpansionSides = 16;
constexpr int kFieldOfViewSides = 24;
// Rounding of the polygons' vertices, far above what it can be.
constexpr double kReachSlack = 1e-9;

double ExpansionMargin(const PhdContext& context) {
  return context.target.max_travel() * (1.0 + kTravelMargin) + kResolutionMargin * context.grid.resolution();
}

double Circumradius(double apothem, int sides) { return apothem / std::cos(std::numbers::pi / sides) * (1.0 + kReachSlack); }

}  // namespace

geometry::Polygon ExpandedCell(const PhdContext& context, const geometry::Polygon& cell) {
  if (context.target.kernel_radius_cells() == 0) return cell;
  return ExpandPolygon(cell, ExpansionMargin(context), kExpansionSides);
}

std::optional<bool> ExpandedCellMeetsIfClear(const PhdContext& context, const geometry::Polygon& cell,
                                             const geometry::Polygon& other) {
  if (context.target.kernel_radius_cells() == 0) return std::nullopt;  // C̃_r = C_r: the test itself is cheap
  return ExpandedPolygonMeetsIfClear(cell, ExpansionMargin(context), kExpansionSides, other);
}

geometry::Polygon FieldOfViewPolygon(const PhdContext& context, const geometry::Vec2& position) {
  return DiscPolygon(position, context.sensor.params().range * (1.0 + kRangeMargin), kFieldOfViewSides);
}

std::optional<bool> FieldOfViewMeetsIfClear(const PhdContext& context, const geometry::Vec2& position, const geometry::Polygon& cell) {
  return DiscPolygonMeetsIfClear(position, context.sensor.params().range * (1.0 + kRangeMargin), kFieldOfViewSides, cell);
}

double ExpandedCellReach(const PhdContext& context) {
  if (context.target.kernel_radius_cells() == 0) return 0.0;
  return Circumradius(ExpansionMargin(context), kExpansionSides);
}

double FieldOfViewReach(const PhdContext& context) {
  return Circumradius(context.sensor.params().range * (1.0 + kRangeMargin), kFieldOfViewSides);
}

}  // namespace cuvtrack::agent
