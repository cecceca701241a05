#include "core/agent/phd_regions.h"

#include "core/agent/exchange_set.h"
#include "core/agent/phd_agent.h"

namespace cuvtrack::agent {
namespace {

constexpr double kTravelMargin = 1e-6;
constexpr double kResolutionMargin = 1e-9;
constexpr double kRangeMargin = 1e-9;

}  // namespace

geometry::Polygon ExpandedCell(const PhdContext& context, const geometry::Polygon& cell) {
  if (context.target.kernel_radius_cells() == 0) return cell;
  const double margin =
      context.target.max_travel() * (1.0 + kTravelMargin) + kResolutionMargin * context.grid.resolution();
  return ExpandPolygon(cell, margin);
}

geometry::Polygon FieldOfViewPolygon(const PhdContext& context, const geometry::Vec2& position) {
  return DiscPolygon(position, context.sensor.params().range * (1.0 + kRangeMargin));
}

}  // namespace cuvtrack::agent
