#include "harness/network/search_support.h"

#include <map>

#include "core/messages/wire.h"
#include "harness/network/draws.h"

namespace cuvtrack::network::detail {

StateKey KeyOf(const World& world) {
  const Digest d = world.StateDigest();
  return StateKey{d.a, d.b};
}

std::optional<ChannelKey> EagerDelivery(const World& world, std::span<const ChannelKey> enabled) {
  std::vector<const messages::Message*> in_flight;
  for (const ChannelKey& c : enabled) {
    if (c.from == kTimerSource) return std::nullopt;  // a timer commutes with nothing
  }
  for (const ChannelKey& c : enabled) {
    in_flight.clear();
    for (const ChannelKey& other : enabled) {
      if (other.to != c.to) continue;
      for (const messages::Message& m : world.InFlight(other)) in_flight.push_back(&m);
    }
    if (world.agent(c.to).CommutesWithEveryPriorDelivery(world.Head(c), in_flight)) return c;
  }
  return std::nullopt;
}

std::uint64_t ExtendHash(std::uint64_t hash, const TraceEntry& e) {
  std::string bytes;
  messages::ByteWriter w(&bytes);
  w.I32(e.from);
  w.I32(e.to);
  w.U64(e.hash);
  return messages::Fnv1a64(bytes, hash);
}

std::string TraceClassKey(std::span<const Step> steps, std::span<const int> robots) {
  std::map<int, std::string> received;  // per robot, the senders it received from, in order
  for (const int r : robots) received[r];
  for (const Step& s : steps) {
    if (s.channel.from != kTimerSource) {
      messages::ByteWriter(&received[s.channel.to]).I32(s.channel.from);
      continue;
    }
    for (auto& entry : received) {  // a timer is ordered against every step: in every sequence
      messages::ByteWriter w(&entry.second);
      w.I32(kTimerSource);
      w.I32(s.channel.to);
    }
  }
  std::string key;
  messages::ByteWriter w(&key);
  for (const auto& [robot, sequence] : received) {
    w.I32(robot);
    w.U32(static_cast<std::uint32_t>(sequence.size()));
    key += sequence;
  }
  return key;
}

SearchLedger::SearchLedger(const Model& model, const ExploreOptions& options, ExploreResult* result)
    : model_(model), options_(options), result_(result), collector_(model, options, result) {
  for (const auto& a : model.initial.agents()) robots_.push_back(a->id());
}

void SearchLedger::CompleteRun(const World& world, bool limit, std::span<const Step> path, std::uint64_t trace_hash) {
  ++executions_;
  hashes_.insert(trace_hash);
  if (options_.count_traces) classes_.insert(TraceClassKey(path, robots_));
  RunOutcome outcome;
  if (limit) {
    outcome.step_limit_hit = true;
  } else {
    CheckEnd(model_, world, &outcome);
    AddExamined(outcome.examined, &result_->examined);
  }
  if (outcome.failed()) collector_.Consider(Replay(model_, path, /*strict=*/true, options_.max_steps), executions_ - 1);
}

bool SearchLedger::BudgetSpent() {
  if (executions_ + merged_ >= options_.schedules) return true;
  if (options_.max_deliveries != 0 && transitions_ >= options_.max_deliveries) {
    result_->budget_exceeded = true;
    return true;
  }
  return false;
}

void SearchLedger::Finish(bool complete, std::uint64_t states) {
  result_->schedules_run = executions_;
  result_->transitions = transitions_;
  result_->deliveries = transitions_;
  result_->merged = merged_;
  result_->sleep_blocked = sleep_blocked_;
  result_->timer_steps = timer_steps_;
  result_->distinct_traces = hashes_.size();
  result_->trace_classes = classes_.size();
  result_->states = states;
  result_->complete = complete;
}

}  // namespace cuvtrack::network::detail
