// The reactor: construction, message dispatch, the stage machine and what it waits for.
#include "core/robot/robot_agent.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <utility>

#include "core/messages/wire.h"
#include "core/robot/internal/walk_graphs.h"

namespace cuvtrack::robot {

using agent::Outbox;
using geometry::Vec2;
using messages::Kind;
using messages::Message;
using internal::kCurrentCells;
using internal::kPreviousCells;

namespace {

// Drops the entries of an ordered map part before `key`, writing the part only when it has some.
template <class Map, class Key>
void EraseBefore(agent::internal::SharedPart<Map>& part, const Key& key) {
  if (part->empty() || !(part->begin()->first < key)) return;
  Map& map = part.mut();
  map.erase(map.begin(), map.lower_bound(key));
}

}  // namespace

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

void RobotAgent::Send(Outbox* out, Message message) {
  LogSent(message);
  Transmit(out, std::move(message));
}

void RobotAgent::Transmit(Outbox* out, Message message) {
  ++traffic_.messages;
  traffic_.bytes += static_cast<std::int64_t>(messages::EncodedSize(message));
  out->push_back(std::move(message));
}

void RobotAgent::HandToPhd(const Message& message, Outbox* out) {
  const std::size_t first = out->size();
  phd_.mut().OnMessageInto(message, out);
  for (std::size_t k = first; k < out->size(); ++k) {
    LogSent((*out)[k]);
    ++traffic_.messages;
    traffic_.bytes += static_cast<std::int64_t>(messages::EncodedSize((*out)[k]));
  }
}

void RobotAgent::SendAll(Outbox* out, Outbox messages) {
  for (Message& m : messages) Send(out, std::move(m));
}

const EpochOutput& RobotAgent::last_output() const {
  if (outputs_->empty()) throw std::logic_error("RobotAgent::last_output: no epoch completed yet");
  return outputs_->back();
}

Outbox RobotAgent::OnTick(const Message& tick) {
  agent::CheckAddressedTo(tick, config_.id);
  if (tick.kind == Kind::kStart) {
    const StartKind kind = StartKindOf(tick);
    if (kind == StartKind::kDeadline) return OnDeadline(tick.session);
    if (kind == StartKind::kTimer) return OnTimer(tick.session, tick.values[0]);
  }
  std::string error;
  const std::optional<TickInput> input = DecodeTick(tick, &error);
  if (!input) throw std::invalid_argument("robot " + std::to_string(config_.id) + ": " + error);
  if (!config_.environment->Contains(input->estimate)) {
    throw std::invalid_argument("robot " + std::to_string(config_.id) + ": estimate outside the environment");
  }
  Outbox out;
  const bool out_of_turn = input->epoch <= epoch_;
  // The next tick is the epoch's timeout when no deadline came first.
  if (!out_of_turn && epoch_ >= 0 && config_.degrade_on_deadline && !finished()) Degrade(&out);
  if (out_of_turn || (epoch_ >= 0 && stage_ != Stage::kDone)) {
    ++ignored_ticks_;
    return out;
  }
  // A robot that missed epochs (paused, restarted, cut off) rejoins at the team's epoch. Its
  // filter needs every epoch, so a tracking robot starts it again on its new cell; its
  // neighbours hear it again after a silence and re-gather with it.
  if (tracking() && phd_ && input->epoch != epoch_ + 1) {
    phd_.reset();
    ++rejoins_;
  }
  epoch_ = input->epoch;
  tick_ = *input;
  stage_ = Stage::kBeacons;
  knowledge_.erase(knowledge_.begin(), knowledge_.lower_bound(epoch_ - 1));
  received_.erase(received_.begin(), std::lower_bound(received_.begin(), received_.end(),
                                                     ReceivedKey{epoch_ - 1, std::numeric_limits<int>::min(), 0, 0}));
  walk_.ForgetResultsBefore(WalkKey(epoch_, 0, 0));
  EraseBefore(walk_regions_, WalkKey(epoch_ - 1, 0, 0));
  EraseBefore(expanded_, std::pair(epoch_ - 1, std::numeric_limits<std::int32_t>::min()));
  EraseBefore(visit_answers_, epoch_ - 1);
  sent_.clear();
  Knowledge& k = knowledge_.try_emplace(epoch_, agent::internal::SharedPart<Knowledge>(Knowledge{})).first->second.mut();
  k.self = geometry::RobotEstimate{config_.id, tick_.estimate, tick_.rho};
  k.expected = ExpectedPeers();
  // Room for the robots it waits for, or as many as it heard last epoch (it hears more than
  // it waits for), and a few more: the entries arrive one by one.
  const auto last = knowledge_.find(epoch_ - 1);
  const std::size_t room = std::max(k.expected.size(), last != knowledge_.end() ? last->second->beacons.size() : 0) + 8;
  k.beacons.reserve(room);
  k.cells.reserve(room);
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

Outbox RobotAgent::OnMessage(const Message& message) {
  Outbox out;
  OnMessageInto(message, &out);
  return out;
}

void RobotAgent::OnMessageInto(const Message& message, Outbox* out) {
  agent::CheckAddressedTo(message, config_.id);
  // No robot ever sends the same message twice (one beacon, cell, visit, return, request,
  // reply, scan, partial, normalizer per peer, walk and epoch), so a repeat is a link-layer
  // duplicate: handling it again would end a walk early with a set that misses robots.
  const ReceivedKey key{message.session, message.from, static_cast<int>(message.kind), messages::ContentHash(message)};
  const auto at = std::lower_bound(received_.begin(), received_.end(), key);
  if (at != received_.end() && *at == key) {
    ++duplicate_messages_;
    return;
  }
  received_.insert(at, key);
  if (!Handle(message, out)) Defer(message);
  Advance(out);
}

bool RobotAgent::Handle(const Message& message, Outbox* out) {
  const int epoch = message.session;
  const auto known = knowledge_.find(epoch);
  switch (message.kind) {
    case Kind::kBeacon:
    case Kind::kCell: {
      if (epoch > epoch_) return false;
      if (known == knowledge_.end() || epoch < epoch_) return true;  // stale
      Knowledge& k = known->second.mut();
      if (message.kind == Kind::kBeacon) {
        if (message.values.size() != 3 && !(message.values.size() == 4 && message.values[3] == 1.0)) {
          ++rejected_messages_;
        } else if (stage_ != Stage::kBeacons) {
          ++late_beacons_;  // collection closed: the cells are made, and a late one changes nothing
        } else {
          if (message.values.size() == 4) agent::ids::Insert(&k.unclean_peers, message.from);
          const geometry::RobotEstimate beacon{message.from, Vec2(message.values[0], message.values[1]), message.values[2]};
          if (k.beacons.insert_or_assign(message.from, beacon).second && agent::ids::Contains(k.expected, message.from)) {
            ++k.expected_beacons;
          }
        }
      } else if (k.cells.insert_or_assign(message.from, message.region).second && k.output) {
        if (agent::ids::Contains(k.output->heard, message.from)) {
          ++k.heard_cells;
        } else {
          MissedBeaconOf(k);
        }
      }
      return true;
    }
    case Kind::kExgVisit:
    case Kind::kExgReturn:
      return HandleWalk(message, out);
    case Kind::kPull:
      if (epoch > epoch_) return false;
      if (epoch < epoch_) {
        ++stale_messages_;  // its epoch is over here: what it asks for is gone
      } else {
        AnswerPull(message, out);
      }
      return true;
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
        if (epoch == epoch_ && !agent::ids::Contains(knowledge_.at(epoch)->output->holder_scans, message.from)) {
          // The sender's walk found this robot but its own geometry did not (knowledge that is
          // not certified): answer with nothing rather than let the sender wait forever.
          ++unexpected_scans_;
          Message empty = agent::MakeMessage(Kind::kPartial, config_.id, message.from, epoch);
          empty.sums.resize(message.values.size() >= 2 ? (message.values.size() - 2) / 2 : 0);
          Send(out, std::move(empty));
          return true;
        }
      }
      HandToPhd(message, out);
      return true;
    default:
      ++rejected_messages_;
      return true;
  }
}

void RobotAgent::Redispatch(Outbox* out) {
  std::vector<Message> pending = std::move(deferred_);
  deferred_.clear();
  for (const Message& m : pending) {
    if (!Handle(m, out)) Defer(m);
  }
}

void RobotAgent::Defer(const Message& message) {
  if (message.kind != Kind::kBeacon) {
    deferred_.push_back(message);
    return;
  }
  auto at = deferred_.end();
  while (at != deferred_.begin()) {
    const Message& before = *std::prev(at);
    if (before.kind != Kind::kBeacon || std::pair(before.session, before.from) < std::pair(message.session, message.from)) break;
    --at;
  }
  deferred_.insert(at, message);
}

void RobotAgent::Advance(Outbox* out) {
  while (true) {
    const Stage before = stage_;
    const Knowledge* k = epoch_ >= 0 ? &*knowledge_.at(epoch_) : nullptr;
    switch (stage_) {
      case Stage::kWaitTick:
      case Stage::kDone:
        return;
      case Stage::kBeacons:
        if (k->beacon_timer && (k->expected_beacons == k->expected.size() || config_.seeded_bug == SeededBug::kTimerClosesCollection)) {
          ComputeCells(out);
          stage_ = Stage::kCells;
        }
        break;
      case Stage::kCells:
        if (k->heard_cells == k->output->heard.size()) {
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
        if (walk_.ended(WalkKey(epoch_, config_.id, kPreviousCells)) && walk_.ended(WalkKey(epoch_, config_.id, kCurrentCells))) {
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

std::vector<agent::Wait> RobotAgent::waiting_for() const {
  std::vector<agent::Wait> waits;
  if (epoch_ >= 0) {
    const Knowledge& k = *knowledge_.at(epoch_);
    if (stage_ == Stage::kBeacons) {
      for (const std::int32_t j : k.expected) {
        if (!k.beacons.contains(j)) waits.push_back(agent::Wait{j, Kind::kBeacon});
      }
    } else if (stage_ == Stage::kCells) {
      for (const std::int32_t j : k.output->heard) {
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

}  // namespace cuvtrack::robot
