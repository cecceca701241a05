#pragma once
/// @file
/// The fixed particle grid of the PHD (Sec. 5.2): particles at cell centres, stable ids.

#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

#include "core/geometry/types.h"

namespace cuvtrack::phd {

using geometry::Polygon;
using geometry::Vec2;

/// Extent and resolution of the grid: the rectangle [x₀, x₀ + W] × [y₀, y₀ + H] cut into
/// square cells of side h. Defaults (paper, Sec. 5.2): 60 m × 60 m, h = 1 m.
struct GridParams {
  /// Lower-left corner (x₀, y₀) in metres. Default (0, 0) (ours: the paper gives no origin).
  Vec2 origin = Vec2::Zero();
  /// Width W in metres. Default 60 m (paper).
  double width = 60.0;
  /// Height H in metres. Default 60 m (paper).
  double height = 60.0;
  /// Cell side h in metres. Default 1 m (paper).
  double resolution = 1.0;
};

/// sign((b − a) × (c − a)) ∈ {−1, 0, 1}, exact for all finite inputs whose products do not
/// underflow: a floating-point filter (Shewchuk's bound) decides clear cases, and the rest
/// expand the determinant into twelve exact product terms (fused multiply–add) summed by
/// ExactSum.
[[nodiscard]] int Orientation(const Vec2& a, const Vec2& b, const Vec2& c);

/// Membership of x in the closed polygon P (counter-clockwise, the geometry module's
/// convention), decided exactly: x ∈ P ⇔ (p_{k+1} − p_k) × (x − p_k) ≥ 0 for every edge.
/// Points exactly on an edge or vertex belong to P. A one-vertex polygon is that point, a
/// two-vertex polygon the closed segment, an empty polygon the empty set.
///
/// This is the single boundary rule of the PHD code: a particle on the common boundary of two
/// closed cells belongs to both (cells overlap, copies agree); the agent layer picks one copy
/// per id when counting.
[[nodiscard]] bool ContainsClosed(const Polygon& polygon, const Vec2& x);

/// A window of the grid: the columns column0 … column0 + width − 1 of the rows row0 … row0 +
/// height − 1, its slots row-major, slot(column, row) = (row − row0) · width + column − column0
/// (ascending slots are ascending ids).
struct GridWindow {
  int column0 = 0;  ///< The window's first column.
  int row0 = 0;     ///< Its first row.
  int width = 0;    ///< Its columns.
  int height = 0;   ///< Its rows.
  /// width · height.
  [[nodiscard]] std::size_t size() const { return static_cast<std::size_t>(width) * static_cast<std::size_t>(height); }
  /// The slot of (column, row), which the window holds.
  [[nodiscard]] std::size_t Slot(int column, int row) const {
    return static_cast<std::size_t>(row - row0) * static_cast<std::size_t>(width) + static_cast<std::size_t>(column - column0);
  }
};

/// The particle grid: n_x · n_y particles, n_x = W/h, n_y = H/h, particle (i, j) at the cell
/// centre x_{ij} = (x₀ + (i + ½) h, y₀ + (j + ½) h), with the stable row-major id
/// id = j · n_x + i (i the column along x, j the row along y).
class ParticleGrid {
 public:
  /// @throws std::invalid_argument naming the parameter if h ≤ 0, W or H ≤ 0, W/h or H/h is
  /// not an integer (to 10⁻⁹ relative), the grid exceeds 2³¹ − 1 particles, or a value is not
  /// finite.
  explicit ParticleGrid(const GridParams& params);

  /// The parameters the grid was built from.
  [[nodiscard]] const GridParams& params() const { return params_; }
  /// Number of columns n_x.
  [[nodiscard]] int columns() const { return columns_; }
  /// Number of rows n_y.
  [[nodiscard]] int rows() const { return rows_; }
  /// Number of particles n_x · n_y.
  [[nodiscard]] int size() const { return columns_ * rows_; }
  /// Cell side h.
  [[nodiscard]] double resolution() const { return params_.resolution; }
  /// Cell area h².
  [[nodiscard]] double cell_area() const { return params_.resolution * params_.resolution; }

  /// id = row · n_x + column. Precondition: 0 ≤ column < n_x, 0 ≤ row < n_y.
  [[nodiscard]] int Id(int column, int row) const { return row * columns_ + column; }
  /// id mod n_x.
  [[nodiscard]] int Column(int id) const { return id % columns_; }
  /// ⌊id / n_x⌋.
  [[nodiscard]] int Row(int id) const { return id / columns_; }
  /// True when 0 ≤ column < n_x and 0 ≤ row < n_y.
  [[nodiscard]] bool InGrid(int column, int row) const {
    return column >= 0 && column < columns_ && row >= 0 && row < rows_;
  }

  /// The particle's position, the centre of its cell. Precondition: 0 ≤ id < size().
  [[nodiscard]] Vec2 Position(int id) const;

  /// The id of the half-open cell [x₀ + i h, x₀ + (i+1) h) × [y₀ + j h, y₀ + (j+1) h) that
  /// contains x; the grid's top and right edges belong to the last row and column. nullopt
  /// outside the closed grid rectangle.
  [[nodiscard]] std::optional<int> Locate(const Vec2& x) const;

  /// Ids of the particles inside the closed polygon (ContainsClosed), ascending.
  /// @throws std::invalid_argument ("polygon") for a non-finite vertex.
  [[nodiscard]] std::vector<int> IdsInPolygon(const Polygon& polygon) const;

  /// Ids of the particles in the closed disc ‖x_id − c‖² ≤ r² (evaluated as
  /// Δx·Δx + Δy·Δy ≤ r·r in double, the same expression everywhere), ascending; empty for
  /// r < 0. @throws std::invalid_argument ("centre", "radius") for non-finite values.
  [[nodiscard]] std::vector<int> IdsInDisc(const Vec2& centre, double radius) const;

  /// IdsInDisc(centre, radius), with Position(id) of each in *positions (replaced), bit for
  /// bit, from the same pass (no division per id).
  [[nodiscard]] std::vector<int> IdsInDisc(const Vec2& centre, double radius, std::vector<Vec2>* positions) const;

  /// IdsInDisc(centre, radius, positions), into *ids (replaced; its capacity reused).
  void IdsInDisc(const Vec2& centre, double radius, std::vector<int>* ids, std::vector<Vec2>* positions) const;

  /// The ids of IdsInDisc(centre, radius, positions) that `window` holds, into *ids and
  /// *positions (replaced), from the same expressions; the call above is this on the whole grid.
  void IdsInDisc(const Vec2& centre, double radius, const GridWindow& window, std::vector<int>* ids,
                 std::vector<Vec2>* positions) const;

  /// IdsInDisc(centre, radius, window, ids, positions), with each particle's squared distance
  /// Δx·Δx + Δy·Δy (the disc test's value, bit for bit (Position(id) − centre).squaredNorm())
  /// in *squared_distances (replaced) when it is not null.
  void IdsInDisc(const Vec2& centre, double radius, const GridWindow& window, std::vector<int>* ids,
                 std::vector<Vec2>* positions, std::vector<double>* squared_distances) const;

  /// The whole grid as a window.
  [[nodiscard]] GridWindow Window() const { return GridWindow{0, 0, columns_, rows_}; }

  /// The grid rectangle as a counter-clockwise polygon.
  [[nodiscard]] Polygon Boundary() const;

 private:
  // Column/row index range whose cell centres can lie in [lo, hi] along one axis.
  [[nodiscard]] std::pair<int, int> IndexRange(double lo, double hi, double origin, int count) const;

  GridParams params_;
  int columns_ = 0;
  int rows_ = 0;
};

}  // namespace cuvtrack::phd
