#pragma once
/// @file
/// One run of a model under one schedule, and what it found.

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "harness/network/deadlock.h"
#include "harness/network/scheduler.h"
#include "harness/network/world.h"

namespace cuvtrack::network {

/// A property that failed at the end of a run.
struct Finding {
  std::string property;  ///< e.g. "exchange_set_exact".
  std::string detail;    ///< One line, e.g. "robot 3 found [0,3] but E_3(S) = [0,2,3]".
  [[nodiscard]] bool operator==(const Finding&) const = default;
};

/// How much a property examined in one run, and of what (e.g. 12 "robots", 4800 "particles"):
/// a check that examined nothing passes everything, so every run says how much each looked at.
struct Examined {
  std::string unit;
  std::int64_t count = 0;
  [[nodiscard]] bool operator==(const Examined&) const = default;
};

/// Examined counts by property name.
using ExaminedCounts = std::map<std::string, Examined>;

/// Adds `more` into `*total`, property by property (a property's unit is its first one seen).
void AddExamined(const ExaminedCounts& more, ExaminedCounts* total);

/// What the harness verifies: the initial world and the checks of the final state.
struct Model {
  World initial;
  std::vector<std::string> properties;  ///< Names of what `check` verifies.
  /// Checks a quiescent world in which every robot finished; returns the failures.
  std::function<std::vector<Finding>(const World&)> check;
  /// What `check` examined in that world, by property (zero counts included). Optional: without
  /// it a run reports only what deadlock_free examined.
  std::function<ExaminedCounts(const World&)> examined;
};

/// Name under which deadlocks are reported among the properties.
inline constexpr const char* kDeadlockFree = "deadlock_free";

/// How a run ended and everything needed to reproduce it.
struct RunOutcome {
  std::vector<Step> schedule;      ///< Exactly the steps applied.
  std::vector<TraceEntry> trace;   ///< One entry per step.
  std::optional<Deadlock> deadlock;
  std::vector<Finding> violations;
  bool step_limit_hit = false;     ///< Stopped after max_steps with messages still in flight.
  /// What each property examined at the end (CheckEnd): deadlock_free the robots whose state
  /// it judged, the model's properties what Model::examined says (nothing after a deadlock).
  ExaminedCounts examined;

  /// True when the run deadlocked, violated a property or hit the step limit.
  [[nodiscard]] bool failed() const { return deadlock.has_value() || !violations.empty() || step_limit_hit; }
};

/// Checks a quiescent `world`: a deadlock when some robot is unfinished, else the model's
/// properties. Fills `outcome->deadlock` / `outcome->violations` / `outcome->examined`.
void CheckEnd(const Model& model, const World& world, RunOutcome* outcome);

/// Applies one chosen step to the world: RunWithPolicy records it (trace and schedule), a
/// closed-loop trial applies it without a record (sim::RunTrial).
using ApplyStep = std::function<void(World&, const Step&)>;

/// The one policy loop: steps `world` until it is quiescent or has made `max_steps` steps,
/// asking `policy` for every channel and, when given, `faults` whether that step is a fault;
/// `apply` applies the step.
void DriveWithPolicy(World& world, Policy& policy, FaultInjector* faults, std::int64_t max_steps, const ApplyStep& apply);

/// Runs `model` to quiescence (or `max_steps`) with DriveWithPolicy, recording every step.
[[nodiscard]] RunOutcome RunWithPolicy(const Model& model, Policy& policy, FaultInjector* faults, std::int64_t max_steps);

/// Replays `schedule`. Strict: every step must be applicable (throws std::invalid_argument
/// naming the first that is not) and the run stops where the schedule ends. Lenient: steps
/// whose channel is empty are skipped, and after the schedule the run is completed with
/// FirstEnabledPolicy, which is what shrinking needs.
[[nodiscard]] RunOutcome Replay(const Model& model, std::span<const Step> schedule, bool strict, std::int64_t max_steps);

/// FNV-1a over the trace entries: equal hashes for equal interleavings.
[[nodiscard]] std::uint64_t TraceHash(std::span<const TraceEntry> trace);

}  // namespace cuvtrack::network
