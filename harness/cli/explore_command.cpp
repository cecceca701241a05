#include "harness/cli/explore_command.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <span>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "harness/cli/explore_model.h"
#include "harness/cli/recorded_command.h"
#include "harness/io/output_file.h"
#include "harness/network/explorer.h"
#include "harness/network/protocol_model.h"
#include "harness/network/scenario.h"
#include "harness/network/trace.h"

namespace cuvtrack::cli {
namespace {

using nlohmann::ordered_json;
namespace net = cuvtrack::network;

constexpr const char* kDescription =
    "Run a scenario's protocol over the virtual network under many delivery orders (schedules) and "
    "check every property the scenario names; deadlocks are always checked. An experiment scenario (with a "
    "\"task\", as 'cuv run' takes) runs as a closed loop: the whole robot pipeline, motion included, with every "
    "in-loop property checked each epoch.";

constexpr const char* kFooter = R"(Strategies:
  lockstep    rounds; messages of round k are delivered in round k+1 in (from, to) order; one run
  random      uniformly random delivery order, seeds derived from --seed; --schedules runs
  pct         probabilistic concurrency testing (Burckhardt et al. 2010), bug depth --depth
  exhaustive  every delivery order up to commuting deliveries (sleep sets + state caching,
              or --reduction); --schedules is
              the budget; "complete": true when nothing was cut off

Reductions (exhaustive; --reduction NAME):
  none                     every delivery order (a baseline for counting)
  sleep-sets               sleep sets: deliveries to different robots commute
  sleep-sets-cache         sleep sets + visited-state matching (the default)
  source-sets              source-set DPOR + sleep sets (Abdulla et al. 2014): one complete
                           run per Mazurkiewicz trace, no state matching
  source-sets-epoch-cache  source sets + state matching at quiescent epoch boundaries only
  source-sets-cache        source sets + state matching everywhere, a matched state's subtree
                           summary racing with the new path (Yang et al. 2008)
  source-sets-commute      source sets where two deliveries to one robot commute when its
                           agent's rule says so (Agent::Commutes: a robot's beacons of one
                           epoch, and a beacon and its epoch's tick)
  source-sets-commute-cache  source-sets-commute + state matching everywhere
  persistent-cache         sleep-sets-cache where a state with a delivery that commutes with
                           every delivery to its robot that can come before it (Agent::
                           CommutesWithEveryPriorDelivery: a robot's beacon round) explores
                           that delivery alone: fewer states
--count-traces counts the Mazurkiewicz traces of the complete runs ("trace_classes").

Faults (random, pct, lockstep): --faults KEY=VALUE,... with each key at most once:
  drop=P, dup=P, delay=P   rates per delivery, drop in [0, 1], dup and delay in [0, 0.99]
                           (delay: behind its channel's other messages)
  partition=R+R+...@A-B    robots R cut off from the rest for epochs A..B, then healed
  crash=R@E                robot R crash-stops at epoch E (never acts again)
  seed=N                   the fault stream's seed (default: --seed)
A closed-loop scenario's own "faults" apply when --faults is not given. Reordering across
channels is what random and pct schedules do. Every fault is a step of the trace.

Output: a summary, or with --json one object {"strategy", "schedules_run", "distinct_traces",
"complete", "properties", "violations": [{"property", "schedule", "trace", ...}],
"deadlocks": [{"cycle", "trace", ...}], "elapsed_s"}. Failing runs are shrunk to a short
schedule (explicit choices, then lowest channel first); with --trace-out DIR each is written
as DIR/<deadlock|violation>-<k>.jsonl, replayable with 'cuv replay'.

A run recorded on the robots: --from-trace FILE... (its per-robot files or merged team trace)
instead of SCENARIO, --from-step K (default 0): the first K recorded steps, then the strategy
from there (ticks are the recorded ones, each handed out once the network is quiet and the
robot finished its epoch); deadlocks are checked; no --faults. Traces written with
--trace-out are team traces of the whole run, prefix included, replayable with 'cuv replay'.

Budget: --max-deliveries N bounds the deliveries of the whole exploration (default
20000000: about a minute of an exchange protocol, far longer for whole robots; 0 = none).
When it runs out the exploration stops, prints INCOMPLETE with the reason and exits 1: a
search that was cut short certifies nothing. --max-steps N bounds one run (default 1000000):
a run still busy after N deliveries is a violation (it does not settle). A closed loop of n
robots in radio range delivers about n² beacons an epoch, so 1000 robots need more.

Exit codes: 0 no violation and no deadlock; 1 at least one, or the delivery budget ran out;
2 bad input (one error line).)";

constexpr std::uint64_t kMaxSchedules = 10'000'000;  // ~a day of random schedules of a small scenario
// Exhaustive search's leaves (complete runs and merged paths): a closed loop of 4 robots
// merges about three paths per state it stores, and stores millions.
constexpr std::uint64_t kMaxExhaustiveLeaves = 1'000'000'000;
constexpr std::uint64_t kMaxDepth = 1000;             // PCT: d − 1 priority change points
constexpr std::uint64_t kMaxStepsPerRun = 100'000'000;  // a run's trace is kept: ~40 GB at this bound

net::ExploreOptions ToExploreOptions(const ExploreCommandOptions& options) {
  net::ExploreOptions o;
  const std::optional<net::Strategy> strategy = net::StrategyFromName(options.strategy);
  if (!strategy) throw BadInput("--strategy: unknown strategy '" + options.strategy + "' (expected lockstep, random, pct, exhaustive)");
  o.strategy = *strategy;
  o.schedules = options.schedules != 0 ? options.schedules : o.strategy == net::Strategy::kExhaustive ? 1'000'000 : 100;
  if (o.strategy != net::Strategy::kExhaustive && o.schedules > kMaxSchedules) {
    throw BadInput("--schedules: at most " + std::to_string(kMaxSchedules) + " schedules for " + options.strategy +
                   " (exhaustive: up to " + std::to_string(kMaxExhaustiveLeaves) + " leaves), got " + std::to_string(o.schedules));
  }
  o.seed = options.seed;
  o.depth = options.depth;
  o.max_deliveries = options.max_deliveries;
  o.max_steps = options.max_steps;
  o.faults = net::ParseFaultSpec(options.faults);  // the team is checked once the target is built
  if (!options.reduction.empty()) {
    const std::optional<net::Reduction> reduction = net::ReductionFromName(options.reduction);
    if (!reduction) {
      throw BadInput("--reduction: unknown reduction '" + options.reduction +
                     "' (expected none, sleep-sets, sleep-sets-cache, source-sets, source-sets-epoch-cache, source-sets-cache, "
                     "source-sets-commute, source-sets-commute-cache, persistent-cache)");
    }
    o.reduction = *reduction;
  }
  o.count_traces = options.count_traces;
  return o;
}

ordered_json FaultsJson(const net::Report& report) {
  ordered_json faults = ordered_json::array();
  for (const net::TraceEntry& e : report.faults) {
    faults.push_back({{"index", e.index}, {"action", std::string(net::ActionName(e.action))}, {"from", e.from},
                      {"to", e.to}, {"kind", std::string(messages::KindName(e.kind))}});
  }
  return faults;
}

ordered_json WaitsJson(const net::Deadlock& deadlock) {
  ordered_json waits = ordered_json::array();
  for (const net::WaitEdge& w : deadlock.waits) {
    waits.push_back({{"robot", w.waiter}, {"waits_for", w.wait.peer}, {"kind", std::string(messages::KindName(w.wait.kind))}});
  }
  return waits;
}

// A recorded run explored from a step (--from-trace).
struct RecordedStart {
  net::TraceFile team;
  std::int64_t prefix = 0;
};

// Writes one report's trace; returns its path ("" when no directory was given).
std::string WriteTrace(const std::string& directory, const std::string& name, const ExploreTarget& scenario,
                       const net::ExploreOptions& options, const net::Report& report, const std::optional<RecordedStart>& recorded) {
  if (directory.empty()) return "";
  if (recorded) {
    const std::string path = (std::filesystem::path(directory) / (name + ".jsonl")).string();
    WriteRecordedReport(path, recorded->team, recorded->prefix, report);
    return path;
  }
  nlohmann::json header;
  header["scenario"] = scenario.source;
  header["strategy"] = std::string(net::StrategyName(options.strategy));
  header["seed"] = options.seed;
  header["schedule_index"] = report.schedule_index;
  header["property"] = report.property;
  header["finding"] = report.detail;
  header["choices"] = net::FormatSchedule(report.choices);
  if (options.faults.any()) header["faults"] = net::FormatFaultSpec(options.faults);
  const std::string path = (std::filesystem::path(directory) / (name + ".jsonl")).string();
  io::WriteFileAtomically(path, net::FormatTrace(header, report.run.trace));
  return path;
}

ordered_json PathOrNull(const std::string& path) { return path.empty() ? ordered_json(nullptr) : ordered_json(path); }

void PrintReport(std::ostream& out, const char* label, const net::Report& report, const std::string& path) {
  out << label << ": " << report.detail << '\n';
  out << "  shrunk schedule (" << report.choices.size() << " choices, then lowest channel first): "
      << (report.choices.empty() ? "(none)" : net::FormatSchedule(report.choices)) << '\n';
  for (const net::TraceEntry& e : report.faults) {
    out << "  needs fault #" << e.index << ": " << net::ActionName(e.action) << ' ' << messages::KindName(e.kind) << ' '
        << e.from << ">" << e.to << '\n';
  }
  constexpr std::size_t kShown = 40;
  const std::span<const net::Step> steps(report.run.schedule);
  out << "  interleaving (" << steps.size() << " steps): " << net::FormatSchedule(steps.first(std::min(kShown, steps.size())))
      << (steps.size() > kShown ? " ..." : "") << '\n';
  if (!path.empty()) out << "  trace: " << path << '\n';
}

// What is explored: the recorded run of --from-trace, or the scenario with --faults replacing
// a closed loop's own "faults"; `explore_options` takes the faults the target runs under.
ExploreTarget LoadTarget(const ExploreCommandOptions& options, const std::optional<RecordedStart>& recorded,
                         net::ExploreOptions& explore_options) {
  ExploreTarget target = [&] {
    if (recorded) return RecordedExploreTarget(recorded->team, recorded->prefix);
    try {
      return ReadExploreTarget(options.scenario_path, options.faults.empty() ? nullptr : &explore_options.faults);
    } catch (const net::ScenarioError& e) {
      throw BadInput(e.what());
    }
  }();
  explore_options.faults = target.faults;
  if (explore_options.strategy == net::Strategy::kExhaustive && explore_options.faults.any()) {
    throw BadInput("--faults: cannot be combined with --strategy exhaustive");
  }
  return target;
}

// The reports as JSON, and the paths of their traces under --trace-out (written here).
struct WrittenReports {
  ordered_json violations = ordered_json::array();
  ordered_json deadlocks = ordered_json::array();
  std::vector<std::string> violation_paths;
  std::vector<std::string> deadlock_paths;
};

WrittenReports WriteReports(const ExploreCommandOptions& options, const ExploreTarget& scenario,
                            const net::ExploreOptions& explore_options, const net::ExploreResult& result,
                            const std::optional<RecordedStart>& recorded) {
  WrittenReports w;
  for (std::size_t k = 0; k < result.violations.size(); ++k) {
    const net::Report& r = result.violations[k];
    w.violation_paths.push_back(WriteTrace(options.trace_out, "violation-" + std::to_string(k), scenario, explore_options, r, recorded));
    w.violations.push_back({{"property", r.property}, {"schedule", net::FormatSchedule(r.choices)},
                            {"trace", PathOrNull(w.violation_paths.back())}, {"detail", r.detail},
                            {"schedule_index", r.schedule_index}, {"faults", FaultsJson(r)}});
  }
  for (std::size_t k = 0; k < result.deadlocks.size(); ++k) {
    const net::Report& r = result.deadlocks[k];
    w.deadlock_paths.push_back(WriteTrace(options.trace_out, "deadlock-" + std::to_string(k), scenario, explore_options, r, recorded));
    w.deadlocks.push_back({{"cycle", r.run.deadlock->cycle}, {"trace", PathOrNull(w.deadlock_paths.back())},
                           {"waits", WaitsJson(*r.run.deadlock)}, {"unfinished", r.run.deadlock->unfinished},
                           {"schedule", net::FormatSchedule(r.choices)}, {"schedule_index", r.schedule_index},
                           {"detail", r.detail}, {"faults", FaultsJson(r)}});
  }
  return w;
}

// What an exploration found and how it ended, for the output.
struct ExploreSummary {
  const ExploreTarget& scenario;
  const net::ExploreOptions& options;
  const net::ExploreResult& result;
  const WrittenReports& reports;
  std::string stop;  // net::DescribeStop
  double elapsed = 0.0;
  bool failed = false;
};

// {"property": {"unit": count}}, as `cuv run`'s checks.examined.
ordered_json ExaminedJson(const net::ExaminedCounts& examined) {
  ordered_json doc = ordered_json::object();
  for (const auto& [property, e] : examined) doc[property] = {{e.unit, e.count}};
  return doc;
}

// "examined: deadlock_free 30 robots, …": what the checked runs looked at, summed.
std::string DescribeExamined(const net::ExaminedCounts& examined) {
  std::string line = "examined (summed over the runs checked):";
  const char* separator = " ";
  for (const auto& [property, e] : examined) {
    line += separator + property + ' ' + std::to_string(e.count) + ' ' + e.unit + (e.count == 0 ? " (nothing)" : "");
    separator = ", ";
  }
  return line;
}

void PrintJson(std::ostream& out, const ExploreSummary& s) {
  const net::ExploreResult& result = s.result;
  ordered_json doc;
  doc["strategy"] = std::string(net::StrategyName(result.strategy));
  doc["schedules_run"] = result.schedules_run;
  doc["distinct_traces"] = result.distinct_traces;
  doc["complete"] = result.complete;
  doc["deliveries"] = result.deliveries;
  doc["budget_exceeded"] = result.budget_exceeded;
  if (!s.stop.empty()) doc["stopped"] = s.stop;
  doc["properties"] = s.scenario.properties;
  doc["examined"] = ExaminedJson(result.examined);
  doc["violations"] = s.reports.violations;
  doc["deadlocks"] = s.reports.deadlocks;
  doc["elapsed_s"] = s.elapsed;
  doc["protocol"] = s.scenario.protocol;
  doc["seed"] = s.options.seed;
  if (result.strategy == net::Strategy::kExhaustive) {
    doc["reduction"] = std::string(net::ReductionName(s.options.reduction));
    doc["states"] = result.states;
    doc["transitions"] = result.transitions;
    doc["merged"] = result.merged;
    doc["sleep_blocked"] = result.sleep_blocked;
    if (s.options.count_traces) doc["trace_classes"] = result.trace_classes;
    if (result.timer_steps > 0) doc["timer_steps"] = result.timer_steps;
  }
  out << doc.dump() << '\n';
}

void PrintSummary(std::ostream& out, const ExploreSummary& s) {
  const net::ExploreResult& result = s.result;
  out << "explore: " << s.scenario.protocol << ", strategy " << net::StrategyName(result.strategy) << ", "
      << result.schedules_run << " schedules, " << result.distinct_traces << " distinct traces, complete: "
      << (result.complete ? "yes" : "no") << ", " << s.elapsed << " s\n";
  std::string names;
  for (const std::string& p : s.scenario.properties) {
    if (!names.empty()) names += ", ";
    names += p;
  }
  out << "properties: " << names << '\n';
  if (!result.examined.empty()) out << DescribeExamined(result.examined) << '\n';
  if (!s.stop.empty()) out << (result.budget_exceeded ? "INCOMPLETE: " : "note: ") << s.stop << '\n';
  if (std::any_of(result.violations.begin(), result.violations.end(), [](const net::Report& r) { return r.run.step_limit_hit; })) {
    out << "note: a run was still busy after " << s.options.max_steps << " deliveries (--max-steps); a large team may need more\n";
  }
  for (std::size_t k = 0; k < result.deadlocks.size(); ++k) PrintReport(out, "DEADLOCK", result.deadlocks[k], s.reports.deadlock_paths[k]);
  for (std::size_t k = 0; k < result.violations.size(); ++k) {
    PrintReport(out, "VIOLATION", result.violations[k], s.reports.violation_paths[k]);
  }
  out << (s.failed ? "FAILED" : "OK: no violation, no deadlock") << '\n';
}

int Run(const ExploreCommandOptions& options, std::ostream& out) {
  const auto start = std::chrono::steady_clock::now();
  net::ExploreOptions explore_options = ToExploreOptions(options);
  if (options.from_trace.empty() == options.scenario_path.empty()) throw BadInput("give exactly one of SCENARIO and --from-trace");
  std::optional<RecordedStart> recorded;
  if (!options.from_trace.empty()) {
    if (!options.faults.empty()) throw BadInput("--faults: cannot be combined with --from-trace");
    recorded = RecordedStart{ReadRecordedRun(options.from_trace), options.from_step};
  }
  const ExploreTarget scenario = LoadTarget(options, recorded, explore_options);
  if (!options.trace_out.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(options.trace_out, ec);
    if (ec) throw BadInput("--trace-out: cannot create directory " + options.trace_out + " (" + ec.message() + ")");
  }
  const net::ExploreResult result = net::Explore(scenario.model, explore_options);
  const WrittenReports reports = WriteReports(options, scenario, explore_options, result, recorded);
  const ExploreSummary summary{.scenario = scenario,
                               .options = explore_options,
                               .result = result,
                               .reports = reports,
                               .stop = net::DescribeStop(explore_options, result),
                               .elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                               .failed = !result.violations.empty() || !result.deadlocks.empty() || result.budget_exceeded};
  if (options.json) {
    PrintJson(out, summary);
  } else {
    PrintSummary(out, summary);
  }
  out << std::flush;
  return summary.failed ? kExitFailure : kExitOk;
}

}  // namespace

int RunExplore(const ExploreCommandOptions& options, std::ostream& out, std::ostream& err) {
  return RunReportingErrors([&] { return Run(options, out); }, err);
}

void AddExploreCommand(CLI::App& app, CommandResult& result) {
  CLI::App* explore = app.add_subcommand("explore", kDescription);
  auto options = std::make_shared<ExploreCommandOptions>();
  explore->add_option("SCENARIO", options->scenario_path, "Scenario JSON file (see scenarios/README.md); or --from-trace");
  explore->add_option("--from-trace", options->from_trace, "Explore a run recorded on the robots: its files or merged team trace")
      ->type_name("FILE...");
  explore->add_option("--from-step", options->from_step, "Recorded steps replayed before exploring (default 0)")
      ->type_name("K")
      ->check(DecimalInteger(0, INT64_MAX));
  explore->add_option("--strategy", options->strategy, "lockstep, random, pct or exhaustive")
      ->required()
      ->type_name("NAME");
  explore->add_option("--schedules", options->schedules,
                      "Schedules to run (exhaustive: the budget of leaves); default 100, at most 10000000; exhaustive: default "
                      "1000000, at most 1000000000")
      ->type_name("N")
      ->check(DecimalInteger(1, kMaxExhaustiveLeaves));
  explore->add_option("--seed", options->seed, "Seed of the random and pct schedules (default 1)")
      ->type_name("S")
      ->check(DecimalInteger(0, UINT64_MAX));
  explore->add_option("--depth", options->depth, "PCT bug depth d >= 1 (default 3)")->type_name("D")->check(DecimalInteger(1, kMaxDepth));
  explore->add_option("--max-deliveries", options->max_deliveries,
                      "Delivery budget of the whole exploration (default 20000000; 0 = none)")
      ->type_name("N")
      ->check(DecimalInteger(0, UINT64_MAX));
  explore->add_option("--max-steps", options->max_steps,
                      "Deliveries of one run before it fails as not settling (default 1000000, at most 100000000)")
      ->type_name("N")
      ->check(DecimalInteger(1, kMaxStepsPerRun));
  explore->add_option("--faults", options->faults, "Faults, e.g. drop=0.05,dup=0.01,delay=0.2,partition=1+2@3-5,crash=4@2[,seed=N]")->type_name("SPEC");
  explore->add_option("--trace-out", options->trace_out, "Write the trace of every failing run into this directory")->type_name("DIR");
  explore->add_option("--reduction", options->reduction,
                      "Exhaustive: none, sleep-sets, sleep-sets-cache, source-sets, source-sets-epoch-cache, source-sets-cache, "
                      "source-sets-commute, source-sets-commute-cache or persistent-cache; default sleep-sets-cache")
      ->type_name("NAME");
  explore->add_flag("--count-traces", options->count_traces, "Exhaustive: count the Mazurkiewicz traces of the complete runs");
  explore->add_flag("--json", options->json, "Print one JSON object instead of the summary");
  explore->footer(kFooter);
  explore->callback([options, &result] { result.exit_code = RunExplore(*options, std::cout, std::cerr); });
}

}  // namespace cuvtrack::cli
