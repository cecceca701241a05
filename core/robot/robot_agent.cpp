#include "core/robot/robot_agent.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Geometry>

#include "core/agent/exchange_set.h"
#include "core/geometry/convex_polygon.h"
#include "core/messages/wire.h"
#include "core/phd/extraction.h"

namespace cuvtrack::robot {

using agent::Outbox;
using geometry::Polygon;
using geometry::Vec2;
using messages::Kind;
using messages::Message;

namespace {

constexpr int kPreviousCells = 0;  // walk over the owned cells of epoch t − 1 (suppliers)
constexpr int kCurrentCells = 1;   // walk over the owned cells of epoch t (scan holders)

bool AllFinite(std::span<const double> values) {
  return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
}

void WritePolygon(messages::ByteWriter& w, const Polygon& polygon) {
  w.U32(static_cast<std::uint32_t>(polygon.size()));
  for (const Vec2& p : polygon) {
    w.F64(p.x());
    w.F64(p.y());
  }
}

// The robots a cell computation uses: itself and the heard beacons, ascending by id, without
// beacons outside E or on an estimate already taken (they would make the diagram undefined).
std::vector<geometry::RobotEstimate> KnownRobots(const geometry::Environment& environment,
                                                 const geometry::RobotEstimate& self,
                                                 const std::map<std::int32_t, geometry::RobotEstimate>& beacons,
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

double FarthestVertex(const Polygon& polygon, const Vec2& from) {
  double r = 0.0;
  for (const Vec2& v : polygon) r = std::max(r, (v - from).norm());
  return r;
}

// How far from its robot a field-of-view polygon reaches (its circumscribed vertices).
double SensorReach(const agent::PhdContext& context) { return agent::FieldOfViewReach(context); }

// The polygon's bounding box grown by `grow` on every side. Sets in disjoint boxes cannot meet,
// which settles most pairs before a region is built and tested exactly.
Eigen::AlignedBox2d GrownBox(const Polygon& polygon, double grow) {
  Eigen::AlignedBox2d box;
  for (const Vec2& v : polygon) box.extend(v);
  if (!box.isEmpty()) {
    box.min().array() -= grow;
    box.max().array() += grow;
  }
  return box;
}

bool BoxesMeet(const Eigen::AlignedBox2d& a, const Eigen::AlignedBox2d& b) {
  return !a.isEmpty() && !b.isEmpty() && a.intersects(b);
}

}  // namespace

namespace {

constexpr std::array<const char*, 6> kStageNames = {"tick", "beacons", "cells", "walks", "phd", "done"};

}  // namespace

Message EncodeTick(int robot, const TickInput& tick) {
  if (tick.epoch < 0) throw std::invalid_argument("EncodeTick: epoch must be >= 0");
  Message m = agent::MakeMessage(Kind::kStart, messages::kHarnessId, robot, tick.epoch);
  m.values = {tick.estimate.x(), tick.estimate.y(), tick.rho, static_cast<double>(tick.scan.size())};
  for (const phd::Measurement& z : tick.scan) {
    m.values.push_back(z.range);
    m.values.push_back(z.bearing);
  }
  for (const Vec2& mu : tick.density_means) {
    m.values.push_back(mu.x());
    m.values.push_back(mu.y());
  }
  if (!AllFinite(m.values)) throw std::invalid_argument("EncodeTick: values must be finite");
  return m;
}

Message EncodeDeadline(int robot, int epoch) {
  if (epoch < 0) throw std::invalid_argument("EncodeDeadline: epoch must be >= 0");
  return agent::MakeMessage(Kind::kStart, messages::kHarnessId, robot, epoch);
}

std::optional<TickInput> DecodeTick(const Message& message, std::string* error) {
  const auto fail = [error](const char* what) -> std::optional<TickInput> {
    if (error != nullptr) *error = what;
    return std::nullopt;
  };
  const std::vector<double>& v = message.values;
  if (message.kind != Kind::kStart) return fail("tick: not a start message");
  if (message.session < 0) return fail("tick: negative epoch");
  if (v.size() < 4 || !AllFinite(v)) return fail("tick: need finite (x, y, rho, |Z|, ...)");
  const double count = v[3];
  if (count < 0 || count != std::floor(count) || 4 + 2 * count > static_cast<double>(v.size())) {
    return fail("tick: measurement count does not match the payload");
  }
  const auto nz = static_cast<std::size_t>(count);
  if ((v.size() - 4 - 2 * nz) % 2 != 0) return fail("tick: density means must be (x, y) pairs");
  if (v[2] < 0.0) return fail("tick: rho must be >= 0");
  TickInput tick;
  tick.epoch = message.session;
  tick.estimate = Vec2(v[0], v[1]);
  tick.rho = v[2];
  for (std::size_t k = 0; k < nz; ++k) tick.scan.push_back(phd::Measurement{v[4 + 2 * k], v[5 + 2 * k]});
  for (std::size_t k = 4 + 2 * nz; k < v.size(); k += 2) tick.density_means.emplace_back(v[k], v[k + 1]);
  return tick;
}

RobotAgent::RobotAgent(RobotConfig config) : config_(std::move(config)), walk_(config_.id) {
  if (!config_.environment) throw std::invalid_argument("RobotConfig.environment is required");
  if (config_.id < 0) throw std::invalid_argument("RobotConfig.id must be >= 0");
  if (!std::isfinite(config_.b_buffer) || config_.b_buffer < 0.0) throw std::invalid_argument("RobotConfig.b_buffer must be finite and >= 0");
  if (!(config_.comm_range > 0.0)) throw std::invalid_argument("RobotConfig.comm_range must be > 0");
  if (!std::isfinite(config_.max_rho) || config_.max_rho < 0.0) throw std::invalid_argument("RobotConfig.max_rho must be finite and >= 0");
  if (config_.stale_beacon_epochs < 0) throw std::invalid_argument("RobotConfig.stale_beacon_epochs must be >= 0");
  if (!std::isfinite(config_.density_sigma) || config_.density_sigma < 0.0) {
    throw std::invalid_argument("RobotConfig.density_sigma must be finite and >= 0");
  }
  if (!std::isfinite(config_.density_cutoff_sigmas) || !(config_.density_cutoff_sigmas > 0.0)) {
    throw std::invalid_argument("RobotConfig.density_cutoff_sigmas must be finite and > 0");
  }
  control::ValidateMotionParams(config_.motion);
}

std::int64_t RobotAgent::WalkKey(int epoch, std::int32_t origin, int graph) const {
  return (static_cast<std::int64_t>(epoch) << 33) | (static_cast<std::int64_t>(static_cast<std::uint32_t>(origin)) << 1) | graph;
}

void RobotAgent::Send(Outbox* out, Message message) {
  ++traffic_.messages;
  traffic_.bytes += static_cast<std::int64_t>(messages::EncodedSize(message));
  out->push_back(std::move(message));
}

void RobotAgent::SendAll(Outbox* out, Outbox messages) {
  for (Message& m : messages) Send(out, std::move(m));
}

const EpochOutput& RobotAgent::last_output() const {
  if (outputs_.empty()) throw std::logic_error("RobotAgent::last_output: no epoch completed yet");
  return outputs_.back();
}

Outbox RobotAgent::OnTick(const Message& tick) {
  agent::CheckAddressedTo(tick, config_.id);
  if (tick.kind == Kind::kStart && tick.values.empty()) return OnDeadline(tick.session);
  std::string error;
  const std::optional<TickInput> input = DecodeTick(tick, &error);
  if (!input) throw std::invalid_argument("robot " + std::to_string(config_.id) + ": " + error);
  if (!config_.environment->Contains(input->estimate)) {
    throw std::invalid_argument("robot " + std::to_string(config_.id) + ": estimate outside the environment");
  }
  Outbox out;
  // The PHD filter needs every epoch, so a tracking robot takes only the next one.
  const bool out_of_turn = input->epoch <= epoch_ || (tracking() && epoch_ >= 0 && input->epoch != epoch_ + 1);
  // The next tick is the epoch's timeout when no deadline came first.
  if (!out_of_turn && epoch_ >= 0 && config_.degrade_on_deadline && !finished()) Degrade(&out);
  if (out_of_turn || (epoch_ >= 0 && stage_ != Stage::kDone)) {
    ++ignored_ticks_;
    return out;
  }
  epoch_ = input->epoch;
  tick_ = *input;
  stage_ = Stage::kBeacons;
  knowledge_.erase(knowledge_.begin(), knowledge_.lower_bound(epoch_ - 1));
  received_.erase(received_.begin(), std::lower_bound(received_.begin(), received_.end(),
                                                     std::tuple<int, int, int, std::uint64_t>{epoch_ - 1, std::numeric_limits<int>::min(), 0, 0}));
  walk_.ForgetResultsBefore(WalkKey(epoch_, 0, 0));
  walk_regions_.erase(walk_regions_.begin(), walk_regions_.lower_bound(WalkKey(epoch_ - 1, 0, 0)));
  expanded_.erase(expanded_.begin(), expanded_.lower_bound({epoch_ - 1, std::numeric_limits<std::int32_t>::min()}));
  Knowledge& k = knowledge_[epoch_];
  k.self = geometry::RobotEstimate{config_.id, tick_.estimate, tick_.rho};
  Message beacon = agent::MakeMessage(Kind::kBeacon, config_.id, messages::kBroadcastId, epoch_);
  beacon.values = {tick_.estimate.x(), tick_.estimate.y(), tick_.rho};
  // Under faults a beacon says when the sender's last epoch was unclean, so that its
  // neighbours re-gather with it (without faults no epoch is, and beacons stay as they were).
  if (config_.stale_beacon_epochs > 0 && LastEpochUnclean()) beacon.values.push_back(1.0);
  Send(&out, std::move(beacon));
  Redispatch(&out);
  Advance(&out);
  return out;
}

bool RobotAgent::LastEpochUnclean() const {
  const auto before = knowledge_.find(epoch_ - 1);
  if (before == knowledge_.end() || !before->second.output) return false;
  if (before->second.unclean || before->second.output->degraded) return true;
  // Losses booked by its filter (a supplier that did not answer in full, a repeat).
  return phd_ && phd_->completed_epochs() == epoch_ - 1 && (phd_->last_record().missing != 0 || phd_->last_record().duplicates != 0);
}

Outbox RobotAgent::OnDeadline(int epoch) {
  Outbox out;
  if (!config_.degrade_on_deadline || epoch != epoch_ || finished()) {
    ++ignored_ticks_;
    return out;
  }
  Degrade(&out);
  return out;
}

void RobotAgent::Degrade(Outbox* out) {
  Knowledge& k = knowledge_.at(epoch_);
  DegradedEpoch why;
  why.stage = kStageNames.at(static_cast<std::size_t>(stage_));
  for (const agent::Wait& w : waiting_for()) agent::ids::Insert(&why.silent_peers, w.peer);
  if (!k.output) {
    // Cells from the beacons that did arrive; nobody learns them (no kCell goes out now).
    std::vector<std::int32_t> heard;
    for (const auto& entry : k.beacons) {
      if (!k.reach || agent::ids::Contains(*k.reach, entry.first)) heard.push_back(entry.first);
    }
    BuildOutput(std::move(heard));
  }
  k.output->certified = false;
  if (!k.graph_ready) LearnGraph();
  walk_.AbandonBefore(WalkKey(epoch_ + 1, 0, 0));
  if (tracking() && !phd_) {
    StartPhd(out);  // its filter starts on the cell it has: the initial weight, no step yet
  } else if (tracking()) {
    if (stage_ < Stage::kPhd && phd_->planned_epochs() < epoch_) {
      RunHeldStep(out);
      why.held_plan = true;
    }
    SendAll(out, phd_->Degrade());
    if (phd_->completed_epochs() >= epoch_) {
      const agent::PhdStepRecord& r = phd_->last_record();
      why.missing_particles = r.missing;
      why.silent_suppliers = r.silent_suppliers;
      why.skipped_scans = r.skipped_scans;
    }
  }
  ++degraded_epochs_;
  if (stage_ == Stage::kDone) {
    // Its command went out; only a walk it served or its own scan's normalization hung.
    outputs_.back().degraded = why;
    k.output->degraded = std::move(why);
  } else {
    k.output->degraded = std::move(why);
    FinishEpoch();
  }
  Redispatch(out);
  // What still waits belongs to the epoch that just ended: it can never be handled now.
  std::erase_if(deferred_, [this](const Message& m) { return m.session <= epoch_; });
}

void RobotAgent::StartPhd(Outbox* out) {
  const Knowledge& k = knowledge_.at(epoch_);
  const EpochOutput& o = *k.output;
  std::vector<Polygon> lower;
  for (const std::int32_t j : o.overlap_neighbors) {
    if (j < config_.id) lower.push_back(k.cells.at(j));
  }
  phd_.emplace(agent::PhdAgentConfig{.id = config_.id,
                                     .context = config_.phd,
                                     .variant = agent::PhdVariant::kFixed,
                                     .initial_cell = o.owned_cell,
                                     .initial_lower_overlap_cells = std::move(lower),
                                     .steps = std::make_shared<const std::vector<agent::PhdStepPlan>>(),
                                     .record_history = config_.record_history,
                                     .first_epoch = epoch_ + 1});
  SendAll(out, phd_->OnStart());
}

void RobotAgent::RunHeldStep(Outbox* out) {
  const Knowledge& now = knowledge_.at(epoch_);
  const EpochOutput& o = *now.output;
  agent::PhdStepPlan plan;
  plan.cell = o.owned_cell;
  for (const std::int32_t j : o.overlap_neighbors) {
    if (j < config_.id) plan.lower_overlap_cells.push_back(now.cells.at(j));
  }
  plan.scan = phd::SensorScan{config_.id, tick_.estimate, tick_.scan};
  phd_->AppendStep(std::move(plan));
  SendAll(out, phd_->OnStart());
}

Outbox RobotAgent::OnMessage(const Message& message) {
  agent::CheckAddressedTo(message, config_.id);
  Outbox out;
  // No robot ever sends the same message twice (one beacon, cell, visit, return, request,
  // reply, scan, partial, normalizer per peer, walk and epoch), so a repeat is a link-layer
  // duplicate: handling it again would end a walk early with a set that misses robots.
  const std::tuple<int, int, int, std::uint64_t> key{message.session, message.from, static_cast<int>(message.kind),
                                                      messages::ContentHash(message)};
  const auto at = std::lower_bound(received_.begin(), received_.end(), key);
  if (at != received_.end() && *at == key) {
    ++duplicate_messages_;
    return out;
  }
  received_.insert(at, key);
  if (!Handle(message, &out)) deferred_.push_back(message);
  Advance(&out);
  return out;
}

bool RobotAgent::Handle(const Message& message, Outbox* out) {
  const int epoch = message.session;
  const auto known = knowledge_.find(epoch);
  switch (message.kind) {
    case Kind::kReach:
    case Kind::kBeacon:
    case Kind::kCell: {
      if (epoch > epoch_) return false;
      if (known == knowledge_.end() || epoch < epoch_) return true;  // stale
      Knowledge& k = known->second;
      const auto in_reach = [&k](std::int32_t j) { return k.reach && agent::ids::Contains(*k.reach, j); };
      if (message.kind == Kind::kReach) {
        if (message.from == messages::kHarnessId && !k.reach) {
          k.reach = agent::ids::Canonical(message.ids);
          for (const std::int32_t j : *k.reach) {
            k.reach_beacons += k.beacons.contains(j) ? 1 : 0;
            k.reach_cells += k.cells.contains(j) ? 1 : 0;
          }
        }
      } else if (message.kind == Kind::kBeacon) {
        if (message.values.size() != 3 && !(message.values.size() == 4 && message.values[3] == 1.0)) {
          ++rejected_messages_;
        } else {
          if (message.values.size() == 4) agent::ids::Insert(&k.unclean_peers, message.from);
          const geometry::RobotEstimate beacon{message.from, Vec2(message.values[0], message.values[1]), message.values[2]};
          if (k.beacons.insert_or_assign(message.from, beacon).second && in_reach(message.from)) ++k.reach_beacons;
        }
      } else if (k.cells.insert_or_assign(message.from, message.region).second && in_reach(message.from)) {
        ++k.reach_cells;
      }
      return true;
    }
    case Kind::kExgVisit:
    case Kind::kExgReturn:
      return HandleWalk(message, out);
    case Kind::kRequest:
    case Kind::kReply:
    case Kind::kScan:
    case Kind::kPartial:
    case Kind::kNormalizer:
      if (!tracking()) {
        ++rejected_messages_;
        return true;
      }
      if (!phd_) return false;
      // A request for epoch t is answered from the posterior of t − 1: wait until it exists.
      if (message.kind == Kind::kRequest && phd_->completed_epochs() < epoch - 1) return false;
      if (message.kind == Kind::kScan) {
        // Whether the scan is one to apply is known once this epoch's plan is made.
        if (epoch > epoch_ || (epoch == epoch_ && stage_ < Stage::kPhd)) return false;
        if (epoch == epoch_ && !agent::ids::Contains(knowledge_.at(epoch).output->holder_scans, message.from)) {
          // The sender's walk found this robot but its own geometry did not (knowledge that is
          // not certified): answer with nothing rather than let the sender wait forever.
          ++unexpected_scans_;
          Message empty = agent::MakeMessage(Kind::kPartial, config_.id, message.from, epoch);
          empty.sums.resize(message.values.size() >= 2 ? (message.values.size() - 2) / 2 : 0);
          Send(out, std::move(empty));
          return true;
        }
      }
      SendAll(out, phd_->OnMessage(message));
      return true;
    default:
      ++rejected_messages_;
      return true;
  }
}

bool RobotAgent::HandleWalk(const Message& message, Outbox* out) {
  // ids = (origin, graph, |found|, found…, checked…).
  const std::vector<std::int32_t>& ids = message.ids;
  if (ids.size() < 3 || (ids[1] != kPreviousCells && ids[1] != kCurrentCells) || ids[2] < 0 ||
      static_cast<std::size_t>(ids[2]) > ids.size() - 3) {
    ++rejected_messages_;
    return true;
  }
  const int epoch = message.session;
  if (epoch < epoch_ || (epoch == epoch_ && knowledge_.at(epoch).output && knowledge_.at(epoch).output->degraded)) {
    ++stale_messages_;  // its walk was abandoned at a deadline (never happens without faults)
    return true;
  }
  const std::int32_t origin = ids[0];
  const int graph = ids[1];
  const auto split = ids.begin() + 3 + ids[2];
  std::vector<std::int32_t> found(ids.begin() + 3, split);
  std::vector<std::int32_t> checked(split, ids.end());
  const std::int64_t key = WalkKey(epoch, origin, graph);
  if (message.kind == Kind::kExgReturn) {
    SendWalk(epoch, origin, graph, walk_.OnReturn(key, message.from, std::move(found), std::move(checked)), out);
    return true;
  }
  const int cells_epoch = epoch - 1 + graph;
  if (cells_epoch > epoch_) return false;
  const auto known = knowledge_.find(cells_epoch);
  if (known != knowledge_.end() && !known->second.graph_ready) return false;
  // Declines to join: what the walk decides when S misses the cell.
  const auto decline = [&] {
    checked = agent::ids::Canonical(std::move(checked));
    agent::ids::Insert(&checked, config_.id);
    SendWalk(epoch, origin, graph,
             agent::WalkMessage{.visit = false, .to = message.from, .found = agent::ids::Canonical(std::move(found)), .region = {},
                                .checked = std::move(checked)},
             out);
  };
  if (known == knowledge_.end() || !known->second.output) {
    decline();  // cells too old to be kept (or never had)
    return true;
  }
  const EpochOutput& o = *known->second.output;
  const bool well_formed = tracking() && (graph == kPreviousCells ? message.region.size() >= 3 && message.values.empty()
                                                                  : message.region.empty() && message.values.size() == 2);
  if (!well_formed) {
    ++rejected_messages_;
    return true;
  }
  const Eigen::AlignedBox2d box = graph == kPreviousCells
                                      ? GrownBox(message.region, agent::ExpandedCellReach(*config_.phd))
                                      : GrownBox({Vec2(message.values[0], message.values[1])}, agent::FieldOfViewReach(*config_.phd));
  if (!BoxesMeet(box, GrownBox(o.owned_cell, 0.0)) && !agent::ids::Contains(found, config_.id)) {
    decline();  // S cannot meet the cell: settled without building S
    return true;
  }
  const Polygon region = ExpandWalkRegion(epoch, origin, graph, message.region, message.values);
  walk_regions_.try_emplace(key, message.region, message.values);
  const agent::WalkGeometry geometry{.cell = &o.owned_cell, .neighbors = o.overlap_neighbors, .walk_own_cell = false, .skip_checked = true};
  SendWalk(epoch, origin, graph, walk_.OnVisit(key, message.from, std::move(found), region, geometry, std::move(checked)), out);
  return true;
}

Polygon RobotAgent::ExpandWalkRegion(int epoch, std::int32_t origin, int graph, const Polygon& cell,
                                     std::span<const double> position) {
  if (graph == kPreviousCells) return ExpandedCellOf(epoch, origin, cell);
  return agent::FieldOfViewPolygon(*config_.phd, Vec2(position[0], position[1]));
}

const Polygon& RobotAgent::ExpandedCellOf(int epoch, std::int32_t origin, const Polygon& cell) {
  auto [it, added] = expanded_.try_emplace({epoch, origin});
  if (added || it->second.first != cell) it->second = {cell, agent::ExpandedCell(*config_.phd, cell)};
  return it->second.second;
}

void RobotAgent::SendWalk(int epoch, std::int32_t origin, int graph, std::optional<agent::WalkMessage> step, Outbox* out) {
  if (!step) return;
  std::vector<std::int32_t> ids = {origin, graph, static_cast<std::int32_t>(step->found.size())};
  ids.insert(ids.end(), step->found.begin(), step->found.end());
  ids.insert(ids.end(), step->checked.begin(), step->checked.end());
  Message m = agent::MakeMessage(step->visit ? Kind::kExgVisit : Kind::kExgReturn, config_.id, step->to, epoch, std::move(ids));
  if (step->visit) {
    const auto& [cell, position] = walk_regions_.at(WalkKey(epoch, origin, graph));
    m.region = cell;
    m.values = position;
  }
  Send(out, std::move(m));
}

void RobotAgent::Redispatch(Outbox* out) {
  std::vector<Message> pending = std::move(deferred_);
  deferred_.clear();
  for (const Message& m : pending) {
    if (!Handle(m, out)) deferred_.push_back(m);
  }
}

void RobotAgent::Advance(Outbox* out) {
  while (true) {
    const Stage before = stage_;
    Knowledge* k = epoch_ >= 0 ? &knowledge_.at(epoch_) : nullptr;
    switch (stage_) {
      case Stage::kWaitTick:
      case Stage::kDone:
        return;
      case Stage::kBeacons:
        if (k->reach && k->reach_beacons == k->reach->size()) {
          ComputeCells(out);
          stage_ = Stage::kCells;
        }
        break;
      case Stage::kCells:
        if (k->reach_cells == k->reach->size()) {
          LearnGraph();
          if (!tracking()) {
            FinishEpoch();
          } else if (epoch_ == 0 || !phd_) {
            StartPhd(out);
            FinishEpoch();
          } else {
            StartWalks(kCurrentCells, out);
            stage_ = Stage::kWalks;
          }
        }
        break;
      case Stage::kWalks:
        if (walk_.result(WalkKey(epoch_, config_.id, kPreviousCells)) && walk_.result(WalkKey(epoch_, config_.id, kCurrentCells))) {
          StartPhdStep(out);
          stage_ = Stage::kPhd;
        }
        break;
      case Stage::kPhd:
        if (phd_->completed_epochs() >= epoch_) FinishEpoch();
        break;
    }
    if (stage_ == before) return;
    Redispatch(out);
  }
}

void RobotAgent::ComputeCells(Outbox* out) {
  BuildOutput(*knowledge_.at(epoch_).reach);
  // One broadcast: it reaches the same robots as the beacon (nobody moves within an epoch).
  Send(out, agent::MakeMessage(Kind::kCell, config_.id, messages::kBroadcastId, epoch_, {}, knowledge_.at(epoch_).output->owned_cell));
  if (tracking() && epoch_ >= 1) StartWalks(kPreviousCells, out);
}

void RobotAgent::BuildOutput(std::vector<std::int32_t> heard) {
  Knowledge& k = knowledge_.at(epoch_);
  EpochOutput o;
  o.epoch = epoch_;
  o.heard = std::move(heard);
  std::map<std::int32_t, geometry::RobotEstimate> used;
  for (const std::int32_t j : o.heard) used.emplace(j, k.beacons.at(j));
  o.cells = CellsOf(used, &o.rejected);
  std::map<std::int32_t, geometry::RobotEstimate> silent;
  AddStaleBeacons(used, &silent, &o.stale);
  for (const auto& [j, obstacle] : gone_) {
    if (!used.contains(j)) silent.emplace(j, obstacle);  // no-op when already stale
  }
  if (!silent.empty()) {
    // The silent robots bound where it may move (CAR), not what it owns: their regions stay
    // held by the robots that hear no one there, so no particle is orphaned.
    std::map<std::int32_t, geometry::RobotEstimate> with_silent = used;
    with_silent.merge(silent);
    std::vector<std::int32_t> ignored;
    o.safety_cells = CellsOf(with_silent, &ignored);
  }
  if (config_.stale_beacon_epochs > 0) {
    for (const std::int32_t j : o.heard) {
      last_beacons_[j] = {epoch_, k.beacons.at(j)};
      gone_.erase(j);
    }
  }
  const bool baseline = config_.method == control::CellMethod::kBaseline;
  o.owned_cell = baseline ? o.cells.voronoi : o.cells.cuv;
  // Who must have been heard: every robot within 2R of q̂_i (it may shape the cells) and, when
  // tracking, every robot whose field of view can meet C_i (its scan updates i's particles).
  double needed = baseline ? 2.0 * FarthestVertex(o.cells.voronoi, tick_.estimate) : o.cells.discovery_radius;
  if (tracking()) needed = std::max(needed, FarthestVertex(o.owned_cell, tick_.estimate) + SensorReach(*config_.phd));
  // Estimates lie within ρ of the truth, and nobody is farther away than E is wide.
  const double diameter = config_.environment->diameter();
  o.certified = std::min(needed + tick_.rho + config_.max_rho, diameter) <= config_.comm_range && o.stale.empty();
  k.output = std::move(o);
}

geometry::RobotCells RobotAgent::CellsOf(const std::map<std::int32_t, geometry::RobotEstimate>& beacons,
                                        std::vector<std::int32_t>* rejected) const {
  std::vector<geometry::RobotEstimate> robots = KnownRobots(*config_.environment, knowledge_.at(epoch_).self, beacons, rejected);
  const bool baseline = config_.method == control::CellMethod::kBaseline;
  if (baseline) {
    for (geometry::RobotEstimate& r : robots) r.rho = 0.0;
  }
  const auto self = std::find_if(robots.begin(), robots.end(), [this](const auto& r) { return r.id == config_.id; });
  // Discovery starts from last epoch's cell when there is one: the same cells, built once.
  const auto before = knowledge_.find(epoch_ - 1);
  geometry::Polygon start;
  if (before != knowledge_.end() && before->second.output) start = before->second.output->cells.cuv;
  geometry::RobotCells cells = geometry::ComputeRobotCellsFrom(*config_.environment, robots, static_cast<std::size_t>(self - robots.begin()),
                                                               start, config_.b_buffer);
  if (baseline) cells.car.reset();
  return cells;
}

void RobotAgent::AddStaleBeacons(const std::map<std::int32_t, geometry::RobotEstimate>& used,
                                 std::map<std::int32_t, geometry::RobotEstimate>* silent, std::vector<std::int32_t>* stale) {
  // k epochs after its beacon a robot can be anywhere within k (v_max Δt + δ) of it, δ ≤ b
  // the estimate's largest change per epoch: that ball keeps stale knowledge safe.
  const double growth = config_.motion.max_speed * config_.motion.time_step + config_.b_buffer;
  for (auto it = last_beacons_.begin(); it != last_beacons_.end();) {
    const int age = epoch_ - it->second.first;
    if (age > config_.stale_beacon_epochs) {
      // Silent too long: declared gone. It no longer owns a region, but it may have crashed
      // where it stands, so it stays an obstacle. After its last beacon (estimate e₀, radius ρ)
      // a crashed robot moved at most one step (v_max Δt) and its estimate stays within ρ of
      // its true position, so every later estimate ball lies within 3ρ + v_max Δt of e₀;
      // the obstacle is at least that, and never smaller than the stale ball it replaces.
      geometry::RobotEstimate obstacle = it->second.second;
      obstacle.rho = std::max(obstacle.rho + config_.stale_beacon_epochs * growth, 3.0 * obstacle.rho + growth);
      if (it->first != config_.id) gone_[it->first] = obstacle;
      it = last_beacons_.erase(it);
      continue;
    }
    if (age > 0 && it->first != config_.id && !used.contains(it->first)) {
      geometry::RobotEstimate grown = it->second.second;
      grown.rho += age * growth;
      silent->emplace(it->first, grown);
      stale->push_back(it->first);
    }
    ++it;
  }
}

void RobotAgent::LearnGraph() {
  Knowledge& k = knowledge_.at(epoch_);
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

void RobotAgent::StartWalks(int graph, Outbox* out) {
  const Knowledge& now = knowledge_.at(epoch_);
  const EpochOutput& o = *now.output;
  if (graph == kPreviousCells) {
    const Knowledge& before = knowledge_.at(epoch_ - 1);
    const EpochOutput& b = *before.output;
    const Polygon region = ExpandedCellOf(epoch_, config_.id, o.owned_cell);
    // A walk starts at a robot that meets S; when the robot's own old cell does not, every
    // robot it knows to meet S (from the cells it heard at t − 1) is a first visit.
    std::vector<std::int32_t> seeds;
    if (!agent::RegionMeetsCell(region, b.owned_cell)) {
      for (const auto& [j, cell] : before.cells) {
        if (agent::RegionMeetsCell(region, cell)) seeds.push_back(j);
      }
    }
    const agent::WalkGeometry geometry{.cell = &b.owned_cell, .neighbors = b.overlap_neighbors, .walk_own_cell = false, .skip_checked = true};
    walk_regions_[WalkKey(epoch_, config_.id, graph)] = {o.owned_cell, {}};
    SendWalk(epoch_, config_.id, graph, walk_.Start(WalkKey(epoch_, config_.id, graph), region, geometry, seeds), out);
  } else {
    const Polygon region = agent::FieldOfViewPolygon(*config_.phd, tick_.estimate);
    const agent::WalkGeometry geometry{.cell = &o.owned_cell, .neighbors = o.overlap_neighbors, .walk_own_cell = false, .skip_checked = true};
    walk_regions_[WalkKey(epoch_, config_.id, graph)] = {{}, {tick_.estimate.x(), tick_.estimate.y()}};
    SendWalk(epoch_, config_.id, graph, walk_.Start(WalkKey(epoch_, config_.id, graph), region, geometry), out);
  }
}

void RobotAgent::StartPhdStep(Outbox* out) {
  Knowledge& now = knowledge_.at(epoch_);
  const Knowledge& before = knowledge_.at(epoch_ - 1);
  EpochOutput& o = *now.output;
  const agent::PhdContext& context = *config_.phd;
  o.suppliers = *walk_.result(WalkKey(epoch_, config_.id, kPreviousCells));
  agent::ids::Erase(&o.suppliers, config_.id);
  o.scan_holders = *walk_.result(WalkKey(epoch_, config_.id, kCurrentCells));
  o.customers.clear();
  o.holder_scans.clear();
  const Polygon& old_cell = before.output->owned_cell;
  const Eigen::AlignedBox2d old_box = GrownBox(old_cell, 0.0);
  const double expansion = agent::ExpandedCellReach(context);
  for (const auto& [j, cell] : now.cells) {
    if (!agent::ids::Contains(o.heard, j) || !BoxesMeet(GrownBox(cell, expansion), old_box)) continue;
    if (agent::RegionMeetsCell(ExpandedCellOf(epoch_, j, cell), old_cell)) o.customers.push_back(j);
  }
  std::vector<std::pair<std::int32_t, Vec2>> sensors = {{config_.id, tick_.estimate}};
  for (const std::int32_t j : o.heard) sensors.emplace_back(j, now.beacons.at(j).position);
  std::sort(sensors.begin(), sensors.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  const Eigen::AlignedBox2d cell_box = GrownBox(o.owned_cell, 0.0);
  for (const auto& [s, position] : sensors) {
    if (!BoxesMeet(GrownBox({position}, agent::FieldOfViewReach(context)), cell_box)) continue;
    if (agent::RegionMeetsCell(agent::FieldOfViewPolygon(context, position), o.owned_cell)) o.holder_scans.push_back(s);
  }
  agent::PhdStepPlan plan;
  plan.cell = o.owned_cell;
  for (const std::int32_t j : o.overlap_neighbors) {
    if (j < config_.id) plan.lower_overlap_cells.push_back(now.cells.at(j));
  }
  plan.suppliers = o.suppliers;
  plan.customers = o.customers;
  plan.scan = phd::SensorScan{config_.id, tick_.estimate, tick_.scan};
  plan.scan_holders = o.scan_holders;
  plan.holder_scans = o.holder_scans;
  if (config_.stale_beacon_epochs > 0) {
    // A robot heard again after a silence held its copies apart from ours: it counts as
    // unclean this epoch, and the next epoch's neighbours re-gather too.
    const std::vector<std::int32_t>& heard_before = before.output->heard;
    for (const std::int32_t j : o.heard) now.unclean = now.unclean || !agent::ids::Contains(heard_before, j);
    plan.regather = LastEpochUnclean() || !now.unclean_peers.empty() || now.unclean;
    o.regathered = plan.regather;
  }
  phd_->AppendStep(std::move(plan));
  SendAll(out, phd_->OnStart());
}

std::optional<Vec2> RobotAgent::WeightedCentroid(const Polygon& cell) const {
  if (phd_) {
    double mass = 0.0;
    Vec2 moment = Vec2::Zero();
    const std::vector<std::int32_t>& ids = phd_->particle_ids();
    for (std::size_t k = 0; k < ids.size(); ++k) {
      const double w = phd_->particle_weights()[k];
      mass += w;
      moment += w * config_.phd->grid.Position(ids[k]);
    }
    if (!(mass > 0.0)) return std::nullopt;
    return Vec2(moment / mass);
  }
  if (config_.density_sigma > 0.0) {
    return control::GaussianMixtureCentroid(cell, tick_.density_means, config_.density_sigma, config_.density_cutoff_sigmas);
  }
  return std::nullopt;
}

void RobotAgent::FinishEpoch() {
  EpochOutput o = *knowledge_.at(epoch_).output;
  const auto before = knowledge_.find(epoch_ - 1);
  o.recovering = before != knowledge_.end() && before->second.output && before->second.output->degraded.has_value();
  o.target = control::ChooseTarget(o.owned_cell, config_.goal, WeightedCentroid(o.owned_cell));
  if (o.degraded) {
    // Holding is safe whatever it missed: it stays where its last certified cell put it.
    o.command = control::MotionCommand{.goal = tick_.estimate, .velocity = Vec2::Zero(), .mode = control::MotionMode::kNoSafeRegion};
  } else {
    const geometry::RobotCells& safe = o.safety_cells ? *o.safety_cells : o.cells;
    o.command = control::DecideMotion(config_.method, tick_.estimate, safe.voronoi, safe.car, o.target, config_.motion);
  }
  knowledge_.at(epoch_).output = o;
  if (!config_.record_history) outputs_.clear();
  outputs_.push_back(std::move(o));
  stage_ = Stage::kDone;
}

std::vector<agent::Wait> RobotAgent::waiting_for() const {
  std::vector<agent::Wait> waits;
  if (epoch_ >= 0) {
    const Knowledge& k = knowledge_.at(epoch_);
    if (stage_ == Stage::kBeacons && k.reach) {
      for (const std::int32_t j : *k.reach) {
        if (!k.beacons.contains(j)) waits.push_back(agent::Wait{j, Kind::kBeacon});
      }
    } else if (stage_ == Stage::kCells) {
      for (const std::int32_t j : *k.reach) {
        if (!k.cells.contains(j)) waits.push_back(agent::Wait{j, Kind::kCell});
      }
    }
  }
  for (const std::int32_t j : walk_.waiting_on()) waits.push_back(agent::Wait{j, Kind::kExgReturn});
  if (phd_ && stage_ >= Stage::kPhd) {
    const std::vector<agent::Wait> phd_waits = phd_->waiting_for();
    waits.insert(waits.end(), phd_waits.begin(), phd_waits.end());
  }
  std::sort(waits.begin(), waits.end(), [](const agent::Wait& a, const agent::Wait& b) {
    return a.peer != b.peer ? a.peer < b.peer : static_cast<int>(a.kind) < static_cast<int>(b.kind);
  });
  waits.erase(std::unique(waits.begin(), waits.end()), waits.end());
  return waits;
}

bool RobotAgent::finished() const { return stage_ == Stage::kDone && walk_.idle() && (!phd_ || phd_->finished()); }

std::vector<Vec2> RobotAgent::EstimatedTargets() const {
  if (!phd_) return {};
  std::vector<double> weights(static_cast<std::size_t>(config_.phd->grid.size()), 0.0);
  for (std::size_t k = 0; k < phd_->particle_ids().size(); ++k) {
    weights[static_cast<std::size_t>(phd_->particle_ids()[k])] = phd_->particle_weights()[k];
  }
  return phd::ExtractTargetPositions(config_.phd->grid, weights);
}

void RobotAgent::AppendState(std::string* out) const {
  messages::ByteWriter w(out);
  w.I32(config_.id);
  w.I32(epoch_);
  w.U8(static_cast<std::uint8_t>(stage_));
  if (epoch_ >= 0) messages::AppendEncoded(EncodeTick(config_.id, tick_), out);
  w.U32(static_cast<std::uint32_t>(knowledge_.size()));
  for (const auto& [epoch, k] : knowledge_) {
    w.I32(epoch);
    w.U8(k.reach ? 1 : 0);
    if (k.reach) w.I32List(*k.reach);
    w.U32(static_cast<std::uint32_t>(k.beacons.size()));
    for (const auto& [id, b] : k.beacons) {
      w.I32(id);
      w.F64(b.position.x());
      w.F64(b.position.y());
      w.F64(b.rho);
    }
    w.U32(static_cast<std::uint32_t>(k.cells.size()));
    for (const auto& [id, cell] : k.cells) {
      w.I32(id);
      WritePolygon(w, cell);
    }
    w.U8(k.graph_ready ? 1 : 0);
    w.U8(k.output ? 1 : 0);
    if (k.output) {
      const EpochOutput& o = *k.output;
      WritePolygon(w, o.owned_cell);
      w.I32List(o.overlap_neighbors);
      w.F64(o.command.goal.x());
      w.F64(o.command.goal.y());
    }
  }
  w.U32(static_cast<std::uint32_t>(last_beacons_.size()));
  for (const auto& [id, last] : last_beacons_) {
    w.I32(id);
    w.I32(last.first);
    w.F64(last.second.position.x());
    w.F64(last.second.position.y());
    w.F64(last.second.rho);
  }
  walk_.AppendState(out);
  w.U32(static_cast<std::uint32_t>(walk_regions_.size()));
  for (const auto& [key, compact] : walk_regions_) {
    w.U64(static_cast<std::uint64_t>(key));
    WritePolygon(w, compact.first);
    w.U32(static_cast<std::uint32_t>(compact.second.size()));
    for (const double v : compact.second) w.F64(v);
  }
  w.U8(phd_ ? 1 : 0);
  if (phd_) phd_->AppendState(out);
  w.U32(static_cast<std::uint32_t>(deferred_.size()));
  for (const Message& m : deferred_) messages::AppendEncoded(m, out);
  w.U32(static_cast<std::uint32_t>(outputs_.size()));
  for (const EpochOutput& o : outputs_) {
    w.I32(o.epoch);
    w.F64(o.command.velocity.x());
    w.F64(o.command.velocity.y());
    w.U8(static_cast<std::uint8_t>(o.command.mode));
    w.U8(o.degraded ? 1 : 0);
  }
}

}  // namespace cuvtrack::robot
