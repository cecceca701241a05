#include "core/metrics/collisions.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>

namespace cuvtrack::metrics {
namespace {

struct Disc {
  int id = 0;
  geometry::Vec2 centre;
  double radius = 0.0;
};

struct SweepResult {
  std::vector<IdPair> pairs;  // Sorted.
  double min_gap = std::numeric_limits<double>::infinity();
};

// Every pair with gap g_ij = ‖c_i − c_j‖ − (r_i + r_j) < threshold (threshold ≥ 0), and
// min(bound, min_ij g_ij). Sweeps the discs in order of (x, id): g_ij ≥ |x_j − x_i| − (r_i + r_max),
// so once that lower bound reaches max(threshold, smallest gap so far) no later j matters. The
// relative slack keeps rounding in the bound from skipping a pair that matters.
SweepResult Sweep(std::vector<Disc> discs, double threshold, double bound) {
  std::sort(discs.begin(), discs.end(), [](const Disc& a, const Disc& b) {
    return a.centre.x() != b.centre.x() ? a.centre.x() < b.centre.x() : a.id < b.id;
  });
  double r_max = 0.0;
  for (const Disc& d : discs) r_max = std::max(r_max, d.radius);
  SweepResult result{.pairs = {}, .min_gap = bound};
  for (std::size_t i = 0; i < discs.size(); ++i) {
    const Disc& a = discs[i];
    for (std::size_t j = i + 1; j < discs.size(); ++j) {
      const Disc& b = discs[j];
      const double limit = std::max(threshold, result.min_gap);
      if (b.centre.x() - a.centre.x() > (limit + a.radius + r_max) * (1.0 + 1e-12)) break;
      const double gap = (b.centre - a.centre).norm() - (a.radius + b.radius);
      result.min_gap = std::min(result.min_gap, gap);
      if (gap < threshold) result.pairs.push_back(std::minmax(a.id, b.id));
    }
  }
  std::sort(result.pairs.begin(), result.pairs.end());
  return result;
}

// |current \ previous| for sorted pair lists: the pairs that entered the state at this step.
std::int64_t CountEntered(const std::vector<IdPair>& previous, const std::vector<IdPair>& current) {
  std::int64_t entered = 0;
  auto it = previous.begin();
  for (const IdPair& pair : current) {
    it = std::lower_bound(it, previous.end(), pair);
    if (it == previous.end() || *it != pair) ++entered;
  }
  return entered;
}

void Validate(std::span<const RobotSample> team) {
  std::vector<int> ids;
  ids.reserve(team.size());
  for (const RobotSample& robot : team) {
    if (!robot.estimate.allFinite() || !robot.truth.allFinite()) {
      throw std::invalid_argument("CollisionCounter::Observe: team: robot " + std::to_string(robot.id) +
                                  " has a non-finite position");
    }
    if (!std::isfinite(robot.rho) || robot.rho < 0.0) {
      throw std::invalid_argument("CollisionCounter::Observe: team: robot " + std::to_string(robot.id) +
                                  " has rho not finite and >= 0");
    }
    ids.push_back(robot.id);
  }
  std::sort(ids.begin(), ids.end());
  const auto repeated = std::adjacent_find(ids.begin(), ids.end());
  if (repeated != ids.end()) {
    throw std::invalid_argument("CollisionCounter::Observe: team: id " + std::to_string(*repeated) + " repeated");
  }
}

}  // namespace

CollisionCounter::CollisionCounter(double body_radius) : body_radius_(body_radius) {
  if (!std::isfinite(body_radius) || body_radius < 0.0) {
    throw std::invalid_argument("CollisionCounter: body_radius must be finite and >= 0");
  }
}

void CollisionCounter::Observe(std::span<const RobotSample> team) {
  Validate(team);
  std::vector<Disc> balls;
  std::vector<Disc> bodies;
  balls.reserve(team.size());
  bodies.reserve(team.size());
  for (const RobotSample& robot : team) {
    balls.push_back(Disc{.id = robot.id, .centre = robot.estimate, .radius = robot.rho});
    // Radius 0 and threshold 2 body_radius: the gap is then the distance itself.
    bodies.push_back(Disc{.id = robot.id, .centre = robot.truth, .radius = 0.0});
  }
  SweepResult overlap = Sweep(std::move(balls), 0.0, stats_.min_ball_gap);
  SweepResult contact = Sweep(std::move(bodies), 2.0 * body_radius_, stats_.min_true_distance);

  ++stats_.steps;
  stats_.ball_overlap_events += CountEntered(overlapping_, overlap.pairs);
  stats_.ball_overlap_pair_steps += static_cast<std::int64_t>(overlap.pairs.size());
  stats_.contact_events += CountEntered(contact_, contact.pairs);
  stats_.contact_pair_steps += static_cast<std::int64_t>(contact.pairs.size());
  stats_.min_ball_gap = overlap.min_gap;
  stats_.min_true_distance = contact.min_gap;
  if (!overlap.pairs.empty()) {
    std::vector<IdPair> ever;
    std::set_union(ever_overlapping_.begin(), ever_overlapping_.end(), overlap.pairs.begin(), overlap.pairs.end(),
                   std::back_inserter(ever));
    ever_overlapping_ = std::move(ever);
    stats_.ball_overlap_pairs = static_cast<std::int64_t>(ever_overlapping_.size());
  }
  overlapping_ = std::move(overlap.pairs);
  contact_ = std::move(contact.pairs);
}

}  // namespace cuvtrack::metrics
