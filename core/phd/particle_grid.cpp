#include "core/phd/particle_grid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/phd/exact_sum.h"

namespace cuvtrack::phd {
namespace {

// Shewchuk's ccwerrboundA = (3 + 16ε) ε, ε = 2⁻⁵³.
constexpr double kEpsilon = 1.1102230246251565e-16;
constexpr double kOrientationBound = (3.0 + 16.0 * kEpsilon) * kEpsilon;
constexpr double kIntegerTolerance = 1e-9;

// Number of cells along one side; throws unless length / h is an integer.
int CellCount(double length, double resolution, const char* name) {
  if (!std::isfinite(length) || length <= 0.0) {
    throw std::invalid_argument(std::string("GridParams: ") + name + " must be finite and > 0");
  }
  const double cells = length / resolution;
  const double rounded = std::round(cells);
  if (std::abs(cells - rounded) > kIntegerTolerance * std::max(1.0, cells) || rounded < 1.0 ||
      rounded > static_cast<double>(std::numeric_limits<int>::max())) {
    throw std::invalid_argument(std::string("GridParams: ") + name + " must be a positive integer multiple of resolution");
  }
  return static_cast<int>(rounded);
}

// Exact sign of Σ_k a_k b_k − Σ_k c_k d_k via error-free products.
int ExactOrientation(const Vec2& a, const Vec2& b, const Vec2& c) {
  const std::array<std::array<double, 3>, 6> terms = {{
      {b.x(), c.y(), 1.0},
      {b.x(), a.y(), -1.0},
      {a.x(), c.y(), -1.0},
      {b.y(), c.x(), -1.0},
      {b.y(), a.x(), 1.0},
      {a.y(), c.x(), 1.0},
  }};
  ExactSum sum;
  for (const auto& [u, v, sign] : terms) {
    const double product = u * v;
    const double error = std::fma(u, v, -product);
    sum.Add(sign * product);
    sum.Add(sign * error);
  }
  return sum.Sign();
}

}  // namespace

int Orientation(const Vec2& a, const Vec2& b, const Vec2& c) {
  const double left = (a.x() - c.x()) * (b.y() - c.y());
  const double right = (a.y() - c.y()) * (b.x() - c.x());
  const double det = left - right;
  const double bound = kOrientationBound * (std::abs(left) + std::abs(right));
  if (det > bound) return 1;
  if (-det > bound) return -1;
  return ExactOrientation(a, b, c);
}

bool ContainsClosed(const Polygon& polygon, const Vec2& x) {
  const std::size_t n = polygon.size();
  if (n == 0) return false;
  if (n == 1) return polygon[0] == x;
  if (n == 2) {
    const Vec2& p = polygon[0];
    const Vec2& q = polygon[1];
    return Orientation(p, q, x) == 0 && x.x() >= std::min(p.x(), q.x()) && x.x() <= std::max(p.x(), q.x()) &&
           x.y() >= std::min(p.y(), q.y()) && x.y() <= std::max(p.y(), q.y());
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (Orientation(polygon[k], polygon[(k + 1) % n], x) < 0) return false;
  }
  return true;
}

ParticleGrid::ParticleGrid(const GridParams& params) : params_(params) {
  if (!std::isfinite(params.resolution) || params.resolution <= 0.0) {
    throw std::invalid_argument("GridParams: resolution must be finite and > 0");
  }
  if (!params.origin.allFinite()) throw std::invalid_argument("GridParams: origin must be finite");
  columns_ = CellCount(params.width, params.resolution, "width");
  rows_ = CellCount(params.height, params.resolution, "height");
  if (static_cast<double>(columns_) * rows_ > std::numeric_limits<int>::max()) {
    throw std::invalid_argument("GridParams: width·height/resolution² must be below 2^31");
  }
}

Vec2 ParticleGrid::Position(int id) const {
  const double h = params_.resolution;
  return {params_.origin.x() + (Column(id) + 0.5) * h, params_.origin.y() + (Row(id) + 0.5) * h};
}

std::optional<int> ParticleGrid::Locate(const Vec2& x) const {
  const double h = params_.resolution;
  const double u = (x.x() - params_.origin.x()) / h;
  const double v = (x.y() - params_.origin.y()) / h;
  if (!(u >= 0.0 && u <= columns_ && v >= 0.0 && v <= rows_)) return std::nullopt;
  const int column = std::min(static_cast<int>(std::floor(u)), columns_ - 1);
  const int row = std::min(static_cast<int>(std::floor(v)), rows_ - 1);
  return Id(column, row);
}

std::pair<int, int> ParticleGrid::IndexRange(double lo, double hi, double origin, int count) const {
  const double h = params_.resolution;
  const double first = std::floor((lo - origin) / h - 0.5) - 1.0;
  const double last = std::ceil((hi - origin) / h - 0.5) + 1.0;
  const double clamped_first = std::clamp(first, 0.0, static_cast<double>(count));
  const double clamped_last = std::clamp(last, -1.0, static_cast<double>(count - 1));
  return {static_cast<int>(clamped_first), static_cast<int>(clamped_last)};
}

std::vector<int> ParticleGrid::IdsInPolygon(const Polygon& polygon) const {
  std::vector<int> ids;
  if (polygon.empty()) return ids;
  Vec2 lo = polygon[0];
  Vec2 hi = polygon[0];
  for (const Vec2& p : polygon) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if (!lo.allFinite() || !hi.allFinite()) {
    throw std::invalid_argument("IdsInPolygon: polygon vertices must be finite");
  }
  const auto [column_first, column_last] = IndexRange(lo.x(), hi.x(), params_.origin.x(), columns_);
  const auto [row_first, row_last] = IndexRange(lo.y(), hi.y(), params_.origin.y(), rows_);
  for (int row = row_first; row <= row_last; ++row) {
    for (int column = column_first; column <= column_last; ++column) {
      const int id = Id(column, row);
      if (ContainsClosed(polygon, Position(id))) ids.push_back(id);
    }
  }
  return ids;
}

std::vector<int> ParticleGrid::IdsInDisc(const Vec2& centre, double radius) const { return IdsInDisc(centre, radius, nullptr); }

std::vector<int> ParticleGrid::IdsInDisc(const Vec2& centre, double radius, std::vector<Vec2>* positions) const {
  std::vector<int> ids;
  IdsInDisc(centre, radius, &ids, positions);
  return ids;
}

void ParticleGrid::IdsInDisc(const Vec2& centre, double radius, std::vector<int>* ids, std::vector<Vec2>* positions) const {
  IdsInDisc(centre, radius, Window(), ids, positions);
}

void ParticleGrid::IdsInDisc(const Vec2& centre, double radius, const GridWindow& window, std::vector<int>* ids,
                             std::vector<Vec2>* positions) const {
  IdsInDisc(centre, radius, window, ids, positions, nullptr);
}

void ParticleGrid::IdsInDisc(const Vec2& centre, double radius, const GridWindow& window, std::vector<int>* ids,
                             std::vector<Vec2>* positions, std::vector<double>* squared_distances) const {
  ids->clear();
  if (positions != nullptr) positions->clear();
  if (squared_distances != nullptr) squared_distances->clear();
  if (!centre.allFinite() || !std::isfinite(radius)) {
    throw std::invalid_argument("IdsInDisc: centre and radius must be finite");
  }
  if (radius < 0.0) return;
  const auto [column_first_all, column_last_all] =
      IndexRange(centre.x() - radius, centre.x() + radius, params_.origin.x(), columns_);
  const auto [row_first_all, row_last_all] = IndexRange(centre.y() - radius, centre.y() + radius, params_.origin.y(), rows_);
  const int column_first = std::max(column_first_all, window.column0);
  const int column_last = std::min(column_last_all, window.column0 + window.width - 1);
  const int row_first = std::max(row_first_all, window.row0);
  const int row_last = std::min(row_last_all, window.row0 + window.height - 1);
  const double radius_squared = radius * radius;
  if (row_first > row_last || column_first > column_last) return;
  // Every cell of the box written, the count advanced only for those in the disc: no branch
  // per cell (about one in five of the box's cells is outside, in no predictable pattern).
  // Positions and squared distances always written (into per-thread spares when not asked
  // for), so the loop tests nothing but the disc.
  thread_local std::vector<Vec2> spare_positions;
  thread_local std::vector<double> spare_squared;
  std::vector<Vec2>& position_buffer = positions != nullptr ? *positions : spare_positions;
  std::vector<double>& squared_buffer = squared_distances != nullptr ? *squared_distances : spare_squared;
  const auto box = static_cast<std::size_t>(row_last - row_first + 1) * static_cast<std::size_t>(column_last - column_first + 1);
  ids->resize(box);
  position_buffer.resize(box);
  squared_buffer.resize(box);
  int* id_out = ids->data();
  Vec2* position_out = position_buffer.data();
  double* squared_out = squared_buffer.data();
  std::size_t found = 0;
  // Position(Id(column, row)) without its division: the same expressions, so the same bits
  // (locals, so that the stores do not reload them).
  const double h = params_.resolution;
  const double origin_x = params_.origin.x();
  const double centre_x = centre.x();
  const int columns = columns_;
  for (int row = row_first; row <= row_last; ++row) {
    const double y = params_.origin.y() + (row + 0.5) * h;
    const double dy = y - centre.y();
    const double dy_squared = dy * dy;
    // fl(fl(dx²) + dy²) ≥ dy² > r²: no cell of the row is in the disc.
    if (dy_squared > radius_squared) continue;
    for (int column = column_first; column <= column_last; ++column) {
      const double x = origin_x + (column + 0.5) * h;
      const double dx = x - centre_x;
      const double distance_squared = dx * dx + dy_squared;
      id_out[found] = row * columns + column;
      position_out[found] = Vec2(x, y);
      squared_out[found] = distance_squared;
      found += distance_squared <= radius_squared ? 1 : 0;
    }
  }
  ids->resize(found);
  position_buffer.resize(found);
  squared_buffer.resize(found);
}

Polygon ParticleGrid::Boundary() const {
  const Vec2 o = params_.origin;
  const double w = columns_ * params_.resolution;
  const double h = rows_ * params_.resolution;
  return {o, o + Vec2(w, 0.0), o + Vec2(w, h), o + Vec2(0.0, h)};
}

}  // namespace cuvtrack::phd
