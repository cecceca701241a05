/// @file
/// Fuzz target: bytes become a team in a rectangle (positions on a fine lattice so that
/// near-collinear, near-touching and wall-hugging layouts are common). For every robot the CUV
/// cell must be a convex CCW polygon inside E that contains its Voronoi cell, its own estimate
/// and every lattice point that satisfies the UV predicate.

#include <cstdint>
#include <cstdlib>
#include <vector>

#include "core/geometry/convex_polygon.h"
#include "core/geometry/cuv_cell.h"
#include "core/geometry/uv_cell.h"
#include "core/geometry/voronoi.h"

namespace {

using namespace cuvtrack::geometry;

/// Reads one byte at a time, then zeros.
class ByteStream {
 public:
  ByteStream(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::uint8_t Next() { return at_ < size_ ? data_[at_++] : 0; }
  bool Empty() const { return at_ >= size_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

void CheckCell(const Environment& environment, const std::vector<RobotEstimate>& robots, std::size_t i) {
  const CuvCell cuv = ComputeCuvCell(environment, robots, i);
  const double tolerance = 1e-9 * environment.diameter();
  if (!IsConvexCcw(cuv.polygon)) std::abort();
  if (!Contains(cuv.polygon, robots[i].position, tolerance)) std::abort();
  for (const Vec2& v : cuv.polygon)
    if (!Contains(environment.polygon(), v, tolerance)) std::abort();
  for (const Vec2& v : ComputeVoronoiCell(environment, robots, i).polygon)
    if (!Contains(cuv.polygon, v, tolerance)) std::abort();
  const Polygon& e = environment.polygon();
  for (int gx = 0; gx <= 40; ++gx)
    for (int gy = 0; gy <= 40; ++gy) {
      const Vec2 x(e[0].x() + (e[2].x() - e[0].x()) * gx / 40.0, e[0].y() + (e[2].y() - e[0].y()) * gy / 40.0);
      if (IsInUvCell(environment, x, i, robots) && !Contains(cuv.polygon, x)) std::abort();
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ByteStream in(data, size);
  const double width = 1.0 + in.Next() / 8.0;
  const double height = 1.0 + in.Next() / 8.0;
  const Environment environment({{0, 0}, {width, 0}, {width, height}, {0, height}});
  std::vector<RobotEstimate> robots;
  while (!in.Empty() && robots.size() < 12) {
    const Vec2 position(width * in.Next() / 255.0, height * in.Next() / 255.0);
    const double rho = (in.Next() % 64) * 0.005;
    bool coincident = false;
    for (const RobotEstimate& r : robots) coincident = coincident || r.position == position;
    if (!coincident) robots.push_back({static_cast<int>(robots.size()), position, rho});
  }
  if (robots.empty()) return 0;
  for (std::size_t i = 0; i < robots.size(); ++i) CheckCell(environment, robots, i);
  return 0;
}
