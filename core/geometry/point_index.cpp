#include "core/geometry/point_index.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace cuvtrack::geometry {
namespace {

/// Relative slack of every disc test: a point reported by the tree is within (1 + kSlack) r.
constexpr double kSlack = 1e-12;

/// Squared distance from c to the box [lo, hi] (0 inside).
double SquaredDistanceToBox(const Vec2& c, const Vec2& lo, const Vec2& hi) {
  const Vec2 gap = (lo - c).cwiseMax(c - hi).cwiseMax(0.0);
  return gap.squaredNorm();
}

double SlackSquared(double radius) {
  const double r = radius * (1.0 + kSlack);
  return r * r;
}

}  // namespace

PointIndex::PointIndex(std::span<const Vec2> points) : points_(points.begin(), points.end()) {
  if (points_.size() >= std::numeric_limits<std::int32_t>::max())
    throw std::invalid_argument("PointIndex: too many points");
  order_.resize(points_.size());
  for (std::size_t k = 0; k < order_.size(); ++k) order_[k] = static_cast<std::uint32_t>(k);
  leaf_of_.assign(points_.size(), -1);
  if (!points_.empty()) {
    nodes_.reserve(2 * points_.size() / kLeafSize + 2);
    Build(0, static_cast<std::uint32_t>(points_.size()));
  }
}

std::int32_t PointIndex::Build(std::uint32_t begin, std::uint32_t end) {
  Vec2 lo = points_[order_[begin]];
  Vec2 hi = lo;
  for (std::uint32_t k = begin; k < end; ++k) {
    lo = lo.cwiseMin(points_[order_[k]]);
    hi = hi.cwiseMax(points_[order_[k]]);
  }
  const auto self = static_cast<std::int32_t>(nodes_.size());
  nodes_.push_back({lo, hi, begin, end, -1, -1});
  if (end - begin <= kLeafSize) {
    for (std::uint32_t k = begin; k < end; ++k) leaf_of_[order_[k]] = self;
    return self;
  }
  // Median split of the wider side; ties by index keep the tree independent of the sort.
  const int axis = (hi - lo).x() >= (hi - lo).y() ? 0 : 1;
  const std::uint32_t middle = begin + (end - begin) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + middle, order_.begin() + end,
                   [&](std::uint32_t l, std::uint32_t r) {
                     const double a = points_[l][axis];
                     const double b = points_[r][axis];
                     return a != b ? a < b : l < r;
                   });
  const std::int32_t left = Build(begin, middle);
  const std::int32_t right = Build(middle, end);
  nodes_[static_cast<std::size_t>(self)].left = left;
  nodes_[static_cast<std::size_t>(self)].right = right;
  return self;
}

std::vector<std::size_t> PointIndex::InDiscs(std::span<const Disc> discs) const {
  return InDiscs(discs, Disc{Vec2::Zero(), std::numeric_limits<double>::infinity()});
}

std::vector<std::size_t> PointIndex::InDiscs(std::span<const Disc> discs, const Disc& within) const {
  std::vector<std::size_t> out;
  InDiscsInto(discs, within, out);
  return out;
}

void PointIndex::InDiscsInto(std::span<const Disc> discs, const Disc& within, std::vector<std::size_t>& out) const {
  out.clear();
  if (nodes_.empty() || discs.empty()) return;
  thread_local std::vector<double> reach;
  reach.resize(discs.size());
  for (std::size_t d = 0; d < discs.size(); ++d) reach[d] = SlackSquared(discs[d].radius);
  const double bound = SlackSquared(within.radius);
  const bool bounded = std::isfinite(within.radius);
  // Depth-first, a pending sibling per level: the tree is balanced (median splits), so its
  // depth stays below 32 for any index (fewer than 2^31 points) and the stack below kMaxDepth.
  constexpr std::size_t kMaxDepth = 64;
  std::array<std::int32_t, kMaxDepth> stack;
  std::size_t top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[static_cast<std::size_t>(stack[--top])];
    if (bounded && SquaredDistanceToBox(within.centre, node.lo, node.hi) > bound) continue;
    bool meets = false;
    for (std::size_t d = 0; d < discs.size() && !meets; ++d)
      meets = SquaredDistanceToBox(discs[d].centre, node.lo, node.hi) <= reach[d];
    if (!meets) continue;
    if (node.left >= 0) {
      stack[top++] = node.left;
      stack[top++] = node.right;
      continue;
    }
    for (std::uint32_t k = node.begin; k < node.end; ++k) {
      const Vec2& p = points_[order_[k]];
      if (bounded && (p - within.centre).squaredNorm() > bound) continue;
      for (std::size_t d = 0; d < discs.size(); ++d) {
        if ((p - discs[d].centre).squaredNorm() <= reach[d]) {
          out.push_back(order_[k]);
          break;
        }
      }
    }
  }
  std::sort(out.begin(), out.end());
}

double PointIndex::LeafReach(std::size_t k) const {
  const Node& leaf = nodes_.at(static_cast<std::size_t>(leaf_of_.at(k)));
  double reach = 0.0;
  for (std::uint32_t m = leaf.begin; m < leaf.end; ++m) reach = std::max(reach, (points_[order_[m]] - points_[k]).norm());
  return reach;
}

}  // namespace cuvtrack::geometry
