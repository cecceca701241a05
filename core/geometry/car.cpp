#include "core/geometry/car.h"

#include <cmath>
#include <stdexcept>

#include "core/geometry/convex_polygon.h"

namespace cuvtrack::geometry {

std::optional<Polygon> ComputeCar(const Polygon& voronoi_cell, double b, double b_buffer) {
  if (!std::isfinite(b) || b < 0.0) throw std::invalid_argument("b: must be finite and non-negative");
  if (!std::isfinite(b_buffer) || b_buffer < 0.0)
    throw std::invalid_argument("b_buffer: must be finite and non-negative");
  // Erosion can leave near-duplicate vertices; dropping them shrinks the CAR, which is safe.
  Polygon car = RemoveNearlyCollinear(Erode(voronoi_cell, b + b_buffer), 1e-12 * Diameter(voronoi_cell));
  if (car.size() < 3 || Area(car) <= 0.0) return std::nullopt;
  return car;
}

}  // namespace cuvtrack::geometry
