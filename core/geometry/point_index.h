#pragma once
/// @file
/// A static 2-d tree over a team's estimated positions: the range queries of the local
/// discovery rule and of the Voronoi ring search in O(log n + found) instead of a scan of the
/// team. Adapts to any spread of the points (clusters, empty regions), unlike a uniform grid.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/geometry/types.h"

namespace cuvtrack::geometry {

/// Points in a balanced kd-tree (split at the median of the wider side of each box, leaves of
/// at most kLeafSize points, every node keeps the bounding box of its points).
class PointIndex {
 public:
  static constexpr std::size_t kLeafSize = 8;

  /// Indexes points[0..n), copied. The points must be finite.
  explicit PointIndex(std::span<const Vec2> points);

  /// The indices k with ‖points[k] − d.centre‖ ≤ d.radius for at least one disc d, ascending,
  /// each once. A point up to a relative 1e-12 beyond a disc may be reported as well: callers
  /// that need an exact predicate apply it themselves to this superset.
  [[nodiscard]] std::vector<std::size_t> InDiscs(std::span<const Disc> discs) const;

  /// InDiscs(discs), restricted to the points in `within` (with the same slack).
  [[nodiscard]] std::vector<std::size_t> InDiscs(std::span<const Disc> discs, const Disc& within) const;

  /// InDiscs(discs, within) into `out` (its previous content dropped, its capacity kept): for
  /// callers that query in a loop.
  void InDiscsInto(std::span<const Disc> discs, const Disc& within, std::vector<std::size_t>& out) const;

  /// The distance from points[k] to the farthest point of its leaf: a local spacing (the
  /// distance to about the kLeafSize-th nearest point), 0 when k is alone.
  [[nodiscard]] double LeafReach(std::size_t k) const;

  [[nodiscard]] std::size_t size() const { return points_.size(); }

 private:
  struct Node {
    Vec2 lo;
    Vec2 hi;
    std::uint32_t begin;  ///< order_[begin, end) are the node's points
    std::uint32_t end;
    std::int32_t left;  ///< child nodes, -1 for a leaf (then right is -1 too)
    std::int32_t right;
  };

  std::int32_t Build(std::uint32_t begin, std::uint32_t end);

  std::vector<Vec2> points_;
  std::vector<std::uint32_t> order_;
  std::vector<Node> nodes_;
  std::vector<std::int32_t> leaf_of_;  ///< leaf node of each point
};

}  // namespace cuvtrack::geometry
