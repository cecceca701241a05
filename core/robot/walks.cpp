// Exchange sets: the FindExgSet walks a robot starts, serves and returns (graph 0 over the
// owned cells of t − 1, graph 1 over those of t), and the compact form of S they carry.
#include "core/robot/robot_agent.h"

#include <algorithm>
#include <cstring>
#include <span>

#include <Eigen/Geometry>

#include "core/agent/exchange_set.h"
#include "core/agent/phd_regions.h"
#include "core/robot/internal/bounds.h"
#include "core/robot/internal/walk_graphs.h"

namespace cuvtrack::robot {

using agent::Outbox;
using geometry::Polygon;
using geometry::Vec2;
using messages::Kind;
using messages::Message;
using internal::kCurrentCells;
using internal::kPreviousCells;
using internal::BoxesMeet;
using internal::GrownBox;

std::int64_t RobotAgent::WalkKey(int epoch, std::int32_t origin, int graph) const {
  return (static_cast<std::int64_t>(epoch) << 33) | (static_cast<std::int64_t>(static_cast<std::uint32_t>(origin)) << 1) | graph;
}

namespace {

// The ids of a walk message before its step's: (origin, graph, |found| to be set), with room
// for `capacity` ids in all.
std::vector<std::int32_t> WalkIds(std::int32_t origin, int graph, std::size_t capacity) {
  std::vector<std::int32_t> ids;
  ids.reserve(capacity);
  ids.insert(ids.end(), {origin, graph, 0});
  return ids;
}

// A robot's return when it declines a walk, its ids in `ids` (WalkIds): the set so far as
// received (canonical), then the canonical checked robots with `self` added.
agent::WalkStep Declined(std::int32_t to, std::span<const std::int32_t> found, std::span<const std::int32_t> checked, std::int32_t self,
                         std::vector<std::int32_t>* ids) {
  agent::AppendCanonical(found, ids);
  const auto first = static_cast<std::ptrdiff_t>(ids->size());
  const agent::WalkStep step{.visit = false, .to = to, .found = ids->size() - 3};
  agent::AppendCanonical(checked, ids);
  const auto at = std::lower_bound(ids->begin() + first, ids->end(), self);
  if (at == ids->end() || *at != self) ids->insert(at, self);
  return step;
}

// Bit for bit the same coordinates (so that a test on one gives the other's answer).
bool SameBits(std::span<const double> a, std::span<const double> b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0);
}

// The vertices' coordinates, x₀ y₀ x₁ y₁ … (Vec2 is two packed doubles).
static_assert(sizeof(Vec2) == 2 * sizeof(double));
std::span<const double> Coordinates(const Polygon& p) { return {p.empty() ? nullptr : p.front().data(), 2 * p.size()}; }

bool SameBits(const Polygon& a, const Polygon& b) { return SameBits(Coordinates(a), Coordinates(b)); }

}  // namespace

bool RobotAgent::HandleWalk(const Message& message, Outbox* out) {
  // ids = (origin, graph, |found|, found…, checked…).
  const std::vector<std::int32_t>& ids = message.ids;
  if (ids.size() < 3 || (ids[1] != kPreviousCells && ids[1] != kCurrentCells) || ids[2] < 0 ||
      static_cast<std::size_t>(ids[2]) > ids.size() - 3) {
    ++rejected_messages_;
    return true;
  }
  const int epoch = message.session;
  if (epoch < epoch_ || (epoch == epoch_ && knowledge_.at(epoch)->output && knowledge_.at(epoch)->output->degraded)) {
    ++stale_messages_;  // its walk was abandoned at a deadline (never happens without faults)
    return true;
  }
  const std::int32_t origin = ids[0];
  const int graph = ids[1];
  const auto found = std::span<const std::int32_t>(ids).subspan(3, static_cast<std::size_t>(ids[2]));
  const auto checked = std::span<const std::int32_t>(ids).subspan(3 + found.size());
  const std::int64_t key = WalkKey(epoch, origin, graph);
  // A step's sets are those received with at most this robot added.
  const std::size_t capacity = ids.size() + 1;
  if (message.kind == Kind::kExgReturn) {
    std::vector<std::int32_t> next = WalkIds(origin, graph, capacity);
    const std::optional<agent::WalkStep> step = walk_.OnReturnInto(key, message.from, found, checked, &next);
    SendWalk(epoch, origin, graph, step, std::move(next), out);
    return true;
  }
  const int cells_epoch = epoch - 1 + graph;
  if (cells_epoch > epoch_) return false;
  const auto known = knowledge_.find(cells_epoch);
  if (known != knowledge_.end() && !known->second->graph_ready) return false;
  // Declines to join: what the walk decides when S misses the cell.
  const auto decline = [&] {
    std::vector<std::int32_t> next = WalkIds(origin, graph, capacity);
    const agent::WalkStep step = Declined(message.from, found, checked, config_.id, &next);
    SendWalk(epoch, origin, graph, step, std::move(next), out);
  };
  if (known == knowledge_.end() || !known->second->output) {
    decline();  // cells too old to be kept (or never had)
    return true;
  }
  const EpochOutput& o = *known->second->output;
  const bool well_formed = tracking() && (graph == kPreviousCells ? message.region.size() >= 3 && message.values.empty()
                                                                  : message.region.empty() && message.values.size() == 2);
  if (!well_formed) {
    ++rejected_messages_;
    return true;
  }
  const Eigen::AlignedBox2d box = graph == kPreviousCells
                                      ? GrownBox(message.region, agent::ExpandedCellReach(*config_.phd))
                                      : GrownBox(Vec2(message.values[0], message.values[1]), agent::FieldOfViewReach(*config_.phd));
  if (!BoxesMeet(box, GrownBox(o.owned_cell, 0.0)) && !agent::ids::Contains(found, config_.id)) {
    decline();  // S cannot meet the cell: settled without building S
    return true;
  }
  if (!walk_regions_->contains(key)) walk_regions_.mut().emplace(key, std::pair(message.region, message.values));
  std::vector<std::int32_t> next = WalkIds(origin, graph, capacity);
  const agent::WalkStep step = VisitWalk(message, o, found, checked, &next);
  SendWalk(epoch, origin, graph, step, std::move(next), out);
  return true;
}

agent::WalkStep RobotAgent::VisitWalk(const Message& visit, const EpochOutput& o, std::span<const std::int32_t> found,
                                      std::span<const std::int32_t> checked, std::vector<std::int32_t>* ids) {
  const std::int32_t origin = visit.ids[0];
  const int graph = visit.ids[1];
  const std::int64_t key = WalkKey(visit.session, origin, graph);
  const agent::WalkGeometry geometry{.cell = &o.owned_cell, .neighbors = o.overlap_neighbors, .walk_own_cell = false, .skip_checked = true};
  // The frame keeps the compact form, and the state encodes it: the origin's cell (graph 0), or
  // q̂_o as a one-vertex polygon (graph 1).
  const bool previous = graph == kPreviousCells;
  const Polygon position = previous ? Polygon{} : Polygon{Vec2(visit.values[0], visit.values[1])};
  const agent::DecidedRegion region = previous ? agent::DecidedRegion{.kept = &visit.region,
                                                                      .meets = ExpandedCellMeets(visit.session, origin, visit.region, o.owned_cell)}
                                               : agent::DecidedRegion{.kept = &position, .meets = FieldOfViewMeets(position.front(), o.owned_cell)};
  KeepVisitAnswer(visit.session - 1 + graph, key, o.owned_cell, visit.region, visit.values, region.meets);
  return walk_.OnVisitInto(key, visit.from, found, region, geometry, checked, ids);
}

// walk_regions_ holds (cell, position) for walk `key`, bit for bit.
bool RobotAgent::WalkRegionIs(std::int64_t key, const Polygon& cell, std::span<const double> position) const {
  const auto it = walk_regions_->find(key);
  if (it == walk_regions_->end()) return false;
  const auto& [kept_cell, kept_position] = it->second;
  return SameBits(kept_cell, cell) && SameBits(kept_position, position);
}

void RobotAgent::KeepVisitAnswer(int cells_epoch, std::int64_t key, const Polygon& mine, const Polygon& cell, std::span<const double> position,
                                 bool meets) {
  if (!WalkRegionIs(key, cell, position)) return;
  VisitAnswers& answers = visit_answers_.mut()[cells_epoch];
  if (!SameBits(answers.mine, mine)) answers = VisitAnswers{.mine = mine, .meets = {}};
  const auto at = std::lower_bound(answers.meets.begin(), answers.meets.end(), key, [](const auto& e, std::int64_t k) { return e.first < k; });
  if (at != answers.meets.end() && at->first == key) {
    at->second = meets;
  } else {
    answers.meets.insert(at, {key, meets});
  }
}

std::optional<bool> RobotAgent::VisitAnswerOf(int cells_epoch, std::int64_t key, const Polygon& mine, const Polygon& cell,
                                              std::span<const double> position) const {
  const auto answers = visit_answers_->find(cells_epoch);
  if (answers == visit_answers_->end() || !SameBits(answers->second.mine, mine)) return std::nullopt;
  const std::vector<std::pair<std::int64_t, bool>>& meets = answers->second.meets;
  const auto at = std::lower_bound(meets.begin(), meets.end(), key, [](const auto& e, std::int64_t k) { return e.first < k; });
  if (at == meets.end() || at->first != key || !WalkRegionIs(key, cell, position)) return std::nullopt;
  return at->second;
}

const Polygon& RobotAgent::ExpandedCellOf(int epoch, std::int32_t origin, const Polygon& cell) const {
  const auto it = expanded_->find({epoch, origin});
  if (it != expanded_->end() && it->second.first == cell) return it->second.second;
  auto& entry = expanded_.mut()[{epoch, origin}];
  entry = {cell, agent::ExpandedCell(*config_.phd, cell)};
  return entry.second;
}

bool RobotAgent::ExpandedCellMeets(int epoch, std::int32_t origin, const Polygon& cell, const Polygon& mine) const {
  if (const std::optional<bool> settled = agent::ExpandedCellMeetsIfClear(*config_.phd, cell, mine)) return *settled;
  return agent::RegionMeetsCell(ExpandedCellOf(epoch, origin, cell), mine);
}

bool RobotAgent::FieldOfViewMeets(const Vec2& position, const Polygon& mine) const {
  if (const std::optional<bool> settled = agent::FieldOfViewMeetsIfClear(*config_.phd, position, mine)) return *settled;
  return agent::RegionMeetsCell(agent::FieldOfViewPolygon(*config_.phd, position), mine);
}

void RobotAgent::SendWalk(int epoch, std::int32_t origin, int graph, std::optional<agent::WalkStep> step, std::vector<std::int32_t> ids,
                          Outbox* out) {
  if (!step) return;
  ids[2] = static_cast<std::int32_t>(step->found);
  Message m = agent::MakeMessage(step->visit ? Kind::kExgVisit : Kind::kExgReturn, config_.id, step->to, epoch, std::move(ids));
  if (step->visit) {
    const auto& [cell, position] = walk_regions_->at(WalkKey(epoch, origin, graph));
    m.region = cell;
    m.values = position;
  }
  Send(out, std::move(m));
}

void RobotAgent::StartWalks(int graph, Outbox* out) {
  const Knowledge& now = *knowledge_.at(epoch_);
  const EpochOutput& o = *now.output;
  if (graph == kPreviousCells) {
    const Knowledge& before = *knowledge_.at(epoch_ - 1);
    const EpochOutput& b = *before.output;
    // A walk starts at a robot that meets S; when the robot's own old cell does not, every
    // robot it knows to meet S (from the cells it heard at t − 1) is a first visit.
    const bool meets = ExpandedCellMeets(epoch_, config_.id, o.owned_cell, b.owned_cell);
    std::vector<std::int32_t> seeds;
    if (!meets) {
      for (const auto& [j, cell] : before.cells) {
        if (ExpandedCellMeets(epoch_, config_.id, o.owned_cell, cell)) seeds.push_back(j);
      }
    }
    const agent::WalkGeometry geometry{.cell = &b.owned_cell, .neighbors = b.overlap_neighbors, .walk_own_cell = false, .skip_checked = true};
    walk_regions_.mut().insert_or_assign(WalkKey(epoch_, config_.id, graph), std::pair(o.owned_cell, std::vector<double>{}));
    const agent::DecidedRegion region{.kept = &o.owned_cell, .meets = meets};
    std::vector<std::int32_t> ids = WalkIds(config_.id, graph, 4);
    const std::optional<agent::WalkStep> step = walk_.StartInto(WalkKey(epoch_, config_.id, graph), region, geometry, seeds, &ids);
    SendWalk(epoch_, config_.id, graph, step, std::move(ids), out);
  } else {
    const Polygon kept = {tick_.estimate};
    const agent::DecidedRegion region{.kept = &kept, .meets = FieldOfViewMeets(tick_.estimate, o.owned_cell)};
    const agent::WalkGeometry geometry{.cell = &o.owned_cell, .neighbors = o.overlap_neighbors, .walk_own_cell = false, .skip_checked = true};
    walk_regions_.mut().insert_or_assign(WalkKey(epoch_, config_.id, graph), std::pair(Polygon{}, std::vector<double>{tick_.estimate.x(), tick_.estimate.y()}));
    const std::vector<double> position = {tick_.estimate.x(), tick_.estimate.y()};
    KeepVisitAnswer(epoch_, WalkKey(epoch_, config_.id, graph), o.owned_cell, Polygon{}, position, region.meets);
    std::vector<std::int32_t> ids = WalkIds(config_.id, graph, 4);
    const std::optional<agent::WalkStep> step = walk_.StartInto(WalkKey(epoch_, config_.id, graph), region, geometry, {}, &ids);
    SendWalk(epoch_, config_.id, graph, step, std::move(ids), out);
  }
}

}  // namespace cuvtrack::robot
