// A robot's own cells by local discovery from the beacons it heard, their certification,
// and the overlap graph of the announced cells.
#include "core/robot/robot_agent.h"

#include <algorithm>

#include "core/agent/exchange_set.h"
#include "core/geometry/convex_polygon.h"
#include "core/robot/internal/bounds.h"
#include "core/robot/internal/walk_graphs.h"

namespace cuvtrack::robot {

using agent::Outbox;
using geometry::Polygon;
using geometry::Vec2;
using messages::Kind;
using internal::FarthestVertex;
using internal::kPreviousCells;

namespace {

// The robots a cell computation uses: itself and the heard beacons, ascending by id, without
// beacons outside E or on an estimate already taken (they would make the diagram undefined).
std::vector<geometry::RobotEstimate> KnownRobots(const geometry::Environment& environment,
                                                 const geometry::RobotEstimate& self,
                                                 const internal::IdMap<geometry::RobotEstimate>& beacons,
                                                 std::vector<std::int32_t>* rejected) {
  std::vector<geometry::RobotEstimate> robots = {self};
  robots.reserve(beacons.size() + 1);
  // The positions taken so far, sorted (x, then y) for an O(log n) look-up: the first robot at
  // a position keeps it. Only finite points go in, so the order never meets a NaN.
  const auto before = [](const Vec2& a, const Vec2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); };
  std::vector<Vec2> taken;
  taken.reserve(beacons.size() + 1);
  if (self.position.allFinite()) taken.push_back(self.position);
  for (const auto& [id, b] : beacons) {
    const bool valid = id != self.id && b.position.allFinite() && environment.Contains(b.position) && b.rho >= 0.0;
    const auto at = valid ? std::lower_bound(taken.begin(), taken.end(), b.position, before) : taken.end();
    if (!valid || (at != taken.end() && *at == b.position)) {
      rejected->push_back(id);
      continue;
    }
    taken.insert(at, b.position);
    robots.push_back(b);
  }
  std::sort(robots.begin(), robots.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  return robots;
}

// A gone robot plans nothing, so Prop. 2's argument (each robot keeps its ball inside its own
// Voronoi cell) does not cover it: its obstacle ball B(e, R) may reach across the bisector into
// V_i (finding 35). Every estimate x the CAR allows must keep i's ball off it, ‖x − e‖ ≥ R + ρ_i:
// the CAR is cut by the half-plane tangent to B(e, R + ρ_i) that faces q̂_i, which keeps it
// convex. Empty (nullopt) when nothing is left, or when q̂_i is at e.
std::optional<Polygon> ClearOf(const Polygon& car, const Vec2& self, double rho, const geometry::RobotEstimate& obstacle) {
  const Vec2 away = self - obstacle.position;
  const double length = away.norm();
  if (!(length > 0.0)) return std::nullopt;
  const Vec2 u = away / length;
  Polygon clipped = geometry::ClipByHalfPlane(car, -u, -u.dot(obstacle.position) - (obstacle.rho + rho));
  if (clipped.size() < 3 || !(geometry::Area(clipped) > 0.0)) return std::nullopt;
  return clipped;
}

}  // namespace

std::optional<Polygon> RobotAgent::ClearOfObstacles(const Polygon& car, const std::vector<geometry::RobotEstimate>& silent_balls,
                                                    const std::vector<std::int32_t>& gone) const {
  std::optional<Polygon> out = car;
  for (const geometry::RobotEstimate& ball : silent_balls) {
    if (out && agent::ids::Contains(gone, ball.id)) out = ClearOf(*out, tick_.estimate, tick_.rho, ball);
  }
  return out;
}

std::vector<std::int32_t> RobotAgent::HeardBeacons() const {
  std::vector<std::int32_t> heard;
  for (const auto& entry : knowledge_.at(epoch_)->beacons) heard.push_back(entry.first);
  return heard;  // an IdMap: ascending
}

void RobotAgent::ComputeCells(Outbox* out) {
  BuildOutput(HeardBeacons());
  Knowledge& k = knowledge_.at(epoch_).mut();
  for (const std::int32_t j : k.output->heard) k.heard_cells += k.cells.contains(j) ? 1 : 0;
  // One broadcast: it reaches the same robots as the beacon (nobody moves within an epoch).
  Send(out, agent::MakeMessage(Kind::kCell, config_.id, messages::kBroadcastId, epoch_, {}, k.output->owned_cell));
  // The previous cells' walk finds the suppliers of a filter step: none before the filter runs.
  if (tracking() && phd_) StartWalks(kPreviousCells, out);
}

// A stale robot shapes i's knowledge when its grown ball (where it can be now) comes within
// `needed` + ρ_i of q̂_i: farther, it can neither shape i's cells nor scan into them (a robot
// that left radio range is stale too, and far; finding 40).
bool RobotAgent::StaleShapes(const std::vector<geometry::RobotEstimate>& stale_balls, double needed) const {
  for (const geometry::RobotEstimate& ball : stale_balls) {
    if ((ball.position - tick_.estimate).norm() - ball.rho <= needed + tick_.rho) return true;
  }
  return false;
}

void RobotAgent::BuildOutput(std::vector<std::int32_t> heard) {
  Knowledge& k = knowledge_.at(epoch_).mut();
  EpochOutput o;
  o.epoch = epoch_;
  o.heard = std::move(heard);
  // o.heard is ascending, as k.beacons: its beacons are found by one walk along them (at(j)
  // otherwise, which throws for a robot not heard).
  auto beacon_of = [&k, b = k.beacons.begin()](std::int32_t j) mutable -> const geometry::RobotEstimate& {
    while (b != k.beacons.end() && b->first < j) ++b;
    return b != k.beacons.end() && b->first == j ? b->second : k.beacons.at(j);
  };
  internal::IdMap<geometry::RobotEstimate> used;
  used.reserve(o.heard.size());
  for (const std::int32_t j : o.heard) used.emplace(j, beacon_of(j));
  o.cells = CellsOf(used, &o.rejected);
  internal::IdMap<geometry::RobotEstimate> silent;
  AddStaleBeacons(used, &silent, &o.stale);
  std::vector<geometry::RobotEstimate> stale_balls;
  for (const std::int32_t j : o.stale) stale_balls.push_back(silent.at(j));
  for (const auto& [j, obstacle] : gone_) {
    if (!used.contains(j)) silent.emplace(j, obstacle);  // no-op when already stale
  }
  for (const auto& [j, ball] : silent) {
    o.silent_balls.push_back(ball);
    if (!agent::ids::Contains(o.stale, j)) o.gone.push_back(j);
  }
  if (!silent.empty()) {
    // The silent robots bound where it may move (CAR), not what it owns: their regions stay
    // held by the robots that hear no one there, so no particle is orphaned.
    internal::IdMap<geometry::RobotEstimate> with_silent = used;
    with_silent.InsertAbsent(silent);
    std::vector<std::int32_t> ignored;
    o.safety_cells = CellsOf(with_silent, &ignored);
    if (o.safety_cells->car && config_.seeded_bug != SeededBug::kCarIgnoresObstacles) o.safety_cells->car = ClearOfObstacles(*o.safety_cells->car, o.silent_balls, o.gone);
    if (config_.seeded_bug == SeededBug::kSilentOwnsRegion) o.cells = *o.safety_cells;
  }
  if (config_.stale_beacon_epochs > 0) {
    for (const auto& [j, beacon] : used) {
      last_beacons_[j] = {epoch_, beacon};
      gone_.erase(j);
    }
  }
  const bool baseline = config_.method == control::CellMethod::kBaseline;
  o.owned_cell = baseline ? o.cells.voronoi : o.cells.cuv;
  // Who must have been heard: every robot within 2R of q̂_i (it may shape the cells) and, when
  // tracking, every robot whose field of view can meet C_i (its scan updates i's particles).
  double needed = baseline ? 2.0 * FarthestVertex(o.cells.voronoi, tick_.estimate) : o.cells.discovery_radius;
  if (tracking()) needed = std::max(needed, FarthestVertex(o.owned_cell, tick_.estimate) + agent::FieldOfViewReach(*config_.phd));
  // Estimates lie within ρ of the truth, and nobody is farther away than E is wide. From epoch
  // 1 on, a robot that may shape the cells and was heard at t − 1 must also be one it waited
  // for (ExpectedPeers): its estimate of t − 1 lies within needed + 2ρ̄ + v_max Δt of q̂_i^t
  // (docs/design.md §5, "Certified knowledge without a delivery report").
  const double diameter = config_.environment->diameter();
  const double step = config_.motion.max_speed * config_.motion.time_step;
  const double guard = epoch_ == 0 ? 0.0 : 2.0 * (config_.max_rho + step);
  o.certified = std::min(needed + tick_.rho + config_.max_rho + guard, diameter) <= config_.comm_range && !StaleShapes(stale_balls, needed);
  k.output = std::move(o);
}

geometry::RobotCells RobotAgent::CellsOf(const internal::IdMap<geometry::RobotEstimate>& beacons,
                                        std::vector<std::int32_t>* rejected) const {
  std::vector<geometry::RobotEstimate> robots = KnownRobots(*config_.environment, knowledge_.at(epoch_)->self, beacons, rejected);
  const bool baseline = config_.method == control::CellMethod::kBaseline;
  if (baseline) {
    for (geometry::RobotEstimate& r : robots) r.rho = 0.0;
  }
  const auto self = std::find_if(robots.begin(), robots.end(), [this](const auto& r) { return r.id == config_.id; });
  // Discovery starts from last epoch's cell when there is one, grown by half a step of motion:
  // the robots have moved since, so the new cell's shaping robots lie a little beyond the old
  // one's. The same cells (the local rule does not depend on where it starts), mostly built
  // once instead of twice.
  const auto before = knowledge_.find(epoch_ - 1);
  geometry::Polygon start;
  if (before != knowledge_.end() && before->second->output) {
    const double half_step = 0.5 * config_.motion.max_speed * config_.motion.time_step;
    start = geometry::DilateBySquare(before->second->output->cells.cuv, half_step);
  }
  const std::size_t index = config_.seeded_bug == SeededBug::kCellOfLowestId ? 0 : static_cast<std::size_t>(self - robots.begin());
  geometry::RobotCells cells = geometry::ComputeRobotCellsFrom(*config_.environment, robots, index,
                                                               start, config_.seeded_bug == SeededBug::kBufferTooSmall ? 0.0 : config_.b_buffer);
  if (baseline) cells.car.reset();
  return cells;
}

void RobotAgent::LearnGraph() {
  Knowledge& k = knowledge_.at(epoch_).mut();
  EpochOutput& o = *k.output;
  o.overlap_neighbors.clear();
  for (const std::int32_t j : o.heard) {
    const auto cell = k.cells.find(j);  // absent only in a degraded epoch (lost kCell)
    if (cell != k.cells.end() && agent::CellsOverlap(o.owned_cell, cell->second, config_.environment->diameter())) {
      o.overlap_neighbors.push_back(j);
    }
  }
  k.graph_ready = true;
}

}  // namespace cuvtrack::robot
