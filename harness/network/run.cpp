#include "harness/network/run.h"

#include <stdexcept>

#include "core/messages/wire.h"

namespace cuvtrack::network {

void AddExamined(const ExaminedCounts& more, ExaminedCounts* total) {
  for (const auto& [property, e] : more) {
    auto [it, inserted] = total->try_emplace(property, e);
    if (!inserted) it->second.count += e.count;
  }
}

void CheckEnd(const Model& model, const World& world, RunOutcome* outcome) {
  outcome->deadlock = FindDeadlock(world);
  outcome->examined = {{kDeadlockFree, Examined{"robots", static_cast<std::int64_t>(world.agents().size())}}};
  if (outcome->deadlock) return;
  if (model.check) outcome->violations = model.check(world);
  if (model.examined) AddExamined(model.examined(world), &outcome->examined);
}

namespace {

void Record(World& world, const Step& step, RunOutcome* outcome) {
  outcome->trace.push_back(world.Apply(step));
  outcome->schedule.push_back(step);
}

void Finish(const Model& model, const World& world, RunOutcome* outcome) {
  if (world.Quiescent()) {
    CheckEnd(model, world, outcome);
  } else {
    outcome->step_limit_hit = true;
  }
}

}  // namespace

void DriveWithPolicy(World& world, Policy& policy, FaultInjector* faults, std::int64_t max_steps, const ApplyStep& apply) {
  std::vector<ChannelKey> enabled;
  while (!world.Quiescent() && world.steps() < max_steps) {
    if (policy.ReadsEnabled(world)) {
      world.Enabled(&enabled);
    } else {
      enabled.clear();
    }
    const ChannelKey channel = policy.Choose(world, enabled);
    const Action action = faults != nullptr ? faults->Decide(world, channel) : Action::kDeliver;
    apply(world, Step{channel, action});
  }
}

namespace {

// The world of this thread's last run, kept for its buffers (World::operator=): the next run
// copies its model's initial world into it. A run inside a run (a check that runs a model)
// gets a world of its own.
class ScratchWorld {
 public:
  explicit ScratchWorld(const World& initial) {
    if (in_use_) {
      own_.emplace(initial);
      world_ = &*own_;
      return;
    }
    in_use_ = true;
    if (kept_) {
      *kept_ = initial;
    } else {
      kept_.emplace(initial);
    }
    world_ = &*kept_;
  }
  ScratchWorld(const ScratchWorld&) = delete;
  ScratchWorld& operator=(const ScratchWorld&) = delete;
  ~ScratchWorld() {
    if (!own_) in_use_ = false;
  }
  [[nodiscard]] World& world() { return *world_; }

 private:
  static thread_local std::optional<World> kept_;
  static thread_local bool in_use_;
  std::optional<World> own_;
  World* world_ = nullptr;
};

thread_local std::optional<World> ScratchWorld::kept_;
thread_local bool ScratchWorld::in_use_ = false;

}  // namespace

RunOutcome RunWithPolicy(const Model& model, Policy& policy, FaultInjector* faults, std::int64_t max_steps) {
  ScratchWorld scratch(model.initial);
  World& world = scratch.world();
  RunOutcome outcome;
  // A protocol round takes a few hundred steps: one allocation each instead of a doubling series.
  outcome.trace.reserve(256);
  outcome.schedule.reserve(256);
  DriveWithPolicy(world, policy, faults, max_steps, [&outcome](World& w, const Step& step) { Record(w, step, &outcome); });
  Finish(model, world, &outcome);
  return outcome;
}

RunOutcome Replay(const Model& model, std::span<const Step> schedule, bool strict, std::int64_t max_steps) {
  World world = model.initial;
  RunOutcome outcome;
  for (std::size_t k = 0; k < schedule.size() && world.steps() < max_steps; ++k) {
    const Step& step = schedule[k];
    if (!world.IsEnabled(step.channel)) {
      if (strict) {
        throw std::invalid_argument("step " + std::to_string(k) + " (" + std::to_string(step.channel.from) + ">" +
                                    std::to_string(step.channel.to) + ") has nothing in flight");
      }
      continue;
    }
    Record(world, step, &outcome);
  }
  if (!strict) {
    while (!world.Quiescent() && world.steps() < max_steps) {
      Record(world, Step{world.FirstEnabled(), Action::kDeliver}, &outcome);
    }
  }
  Finish(model, world, &outcome);
  return outcome;
}

std::uint64_t TraceHash(std::span<const TraceEntry> trace) {
  std::string bytes;
  messages::ByteWriter w(&bytes);
  for (const TraceEntry& e : trace) {
    w.U8(static_cast<std::uint8_t>(e.action));
    w.I32(e.from);
    w.I32(e.to);
    w.U64(e.hash);
  }
  return messages::Fnv1a64(bytes);
}

}  // namespace cuvtrack::network
