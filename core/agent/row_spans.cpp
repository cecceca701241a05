#include "core/agent/row_spans.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>

namespace cuvtrack::agent {
namespace {

// Spans from an id list (degenerate polygons): per row the smallest and largest column.
RowSpans SpansFromIds(const phd::ParticleGrid& grid, std::span<const int> ids) {
  RowSpans spans;
  if (ids.empty()) return spans;
  spans.first_row = grid.Row(ids.front());
  for (const int id : ids) {
    const auto k = static_cast<std::size_t>(grid.Row(id) - spans.first_row);
    if (spans.spans.size() <= k) spans.spans.resize(k + 1, {1, 0});
    auto& [lo, hi] = spans.spans[k];
    if (lo > hi) {
      lo = hi = grid.Column(id);
    } else {
      lo = std::min(lo, grid.Column(id));
      hi = std::max(hi, grid.Column(id));
    }
  }
  return spans;
}

}  // namespace

RowSpans ComputeRowSpans(const phd::ParticleGrid& grid, const geometry::Polygon& polygon) {
  if (polygon.size() < 3) return SpansFromIds(grid, grid.IdsInPolygon(polygon));
  geometry::Vec2 lo = polygon.front();
  geometry::Vec2 hi = lo;
  double scale = 1.0;
  for (const geometry::Vec2& p : polygon) {
    if (!p.allFinite()) throw std::invalid_argument("ComputeRowSpans: polygon vertices must be finite");
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    scale = std::max({scale, std::abs(p.x()), std::abs(p.y())});
  }
  const double epsilon = 1e-9 * scale;
  const double h = grid.resolution();
  const geometry::Vec2 origin = grid.params().origin;
  const int first_row = std::clamp(static_cast<int>(std::floor((lo.y() - origin.y()) / h - 0.5)) - 1, 0, grid.rows());
  const int last_row = std::clamp(static_cast<int>(std::ceil((hi.y() - origin.y()) / h - 0.5)) + 1, -1, grid.rows() - 1);
  RowSpans spans;
  spans.first_row = first_row;
  for (int row = first_row; row <= last_row; ++row) {
    const double y = grid.Position(grid.Id(0, row)).y();
    // Crossings of the line with the edges: the sign tests are exact, so "no crossing" is.
    double a = std::numeric_limits<double>::infinity();
    double b = -a;
    for (std::size_t k = 0; k < polygon.size(); ++k) {
      const geometry::Vec2& p = polygon[k];
      const geometry::Vec2& q = polygon[(k + 1) % polygon.size()];
      const double dp = p.y() - y;
      const double dq = q.y() - y;
      if ((dp > 0.0 && dq > 0.0) || (dp < 0.0 && dq < 0.0)) continue;
      if (dp == 0.0 && dq == 0.0) {
        a = std::min({a, p.x(), q.x()});
        b = std::max({b, p.x(), q.x()});
        continue;
      }
      const double x = dp == 0.0 ? p.x() : dq == 0.0 ? q.x() : p.x() + (y - p.y()) * (q.x() - p.x()) / (q.y() - p.y());
      a = std::min(a, x);
      b = std::max(b, x);
    }
    std::pair<int, int> span{1, 0};
    if (a <= b) {
      const auto column_of = [&](double x) { return static_cast<int>(std::floor((x - origin.x()) / h - 0.5)); };
      const int first = std::clamp(column_of(a - epsilon) - 1, 0, grid.columns());
      const int last = std::clamp(column_of(b + epsilon) + 2, -1, grid.columns() - 1);
      const auto inside = [&](int column) {
        const geometry::Vec2 x = grid.Position(grid.Id(column, row));
        if (x.x() >= a + epsilon && x.x() <= b - epsilon) return true;
        if (x.x() < a - epsilon || x.x() > b + epsilon) return false;
        return phd::ContainsClosed(polygon, x);
      };
      int left = first;
      while (left <= last && !inside(left)) ++left;
      int right = last;
      while (right >= left && !inside(right)) --right;
      if (left <= right) span = {left, right};
    }
    spans.spans.push_back(span);
  }
  return spans;
}

std::vector<std::int32_t> CellIds(const phd::ParticleGrid& grid, const geometry::Polygon& polygon) {
  const RowSpans spans = ComputeRowSpans(grid, polygon);
  std::vector<std::int32_t> ids;
  for (std::size_t k = 0; k < spans.spans.size(); ++k) {
    const int row = spans.first_row + static_cast<int>(k);
    for (int column = spans.spans[k].first; column <= spans.spans[k].second; ++column) ids.push_back(grid.Id(column, row));
  }
  return ids;
}

}  // namespace cuvtrack::agent
