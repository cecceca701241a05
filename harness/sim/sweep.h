#pragma once
/// @file
/// `cuv sweep`: the trial grid of an experiment. A scenario's "sweep" object names axes (a
/// dotted key of the scenario and its values), the number of trials per configuration, and
/// the box plots to draw:
///
/// @code{.json}
/// "sweep": {"trials": 10,
///           "axes": [{"key": "robots.count", "values": [10, 15, 20]},
///                    {"key": "robots.sigma", "values": [0, 0.05, 0.1]},
///                    {"key": "method", "values": ["cuv", "baseline"]}],
///           "plots": [{"name": "ospa", "metrics": ["ospa_mean"], "x": "robots.sigma",
///                      "series": "targets.count", "panels": ["robots.count", "method"]}]}
/// @endcode
///
/// Every configuration (the product of the axes, first axis slowest) runs `trials` trials.
/// Trial k of every configuration has the same seed, Mix64(seed + k), so configurations
/// are compared on the same random worlds (common random numbers). Each trial writes
/// DIR/trials/<name>/metrics.json when it finishes (atomically: complete or absent); a rerun
/// reuses a trial only when its file carries the same trial key, a hash of everything that
/// determines the trial (the configured scenario document, its seed, the tool version), so
/// an interrupted sweep resumes and an edited scenario never reuses stale trials.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "harness/sim/sim_scenario.h"

namespace cuvtrack::sim {

/// Most trials one sweep may have (configurations × trials); every trial is held in memory
/// with its scenario while the sweep runs.
inline constexpr int kMaxSweepTrials = 100'000;

/// One axis of the grid.
struct SweepAxis {
  std::string key;                       ///< Dotted path into the scenario, e.g. "robots.count".
  std::vector<nlohmann::json> values;    ///< What it takes, in order.
};

/// One family of box plots: one figure per combination of the panel axes, groups along x,
/// one box per metric (several metrics) or per value of the series axis (one metric).
struct SweepPlot {
  std::string name;
  std::vector<std::string> metrics;
  std::string x;
  std::optional<std::string> series;
  std::vector<std::string> panels;
};

/// The "sweep" object.
struct SweepSpec {
  std::vector<SweepAxis> axes;
  int trials = 1;
  std::vector<SweepPlot> plots;
};

/// One trial of the grid.
struct SweepTrial {
  int configuration = 0;
  int trial = 0;
  /// The axis values of its configuration, parallel to SweepSpec::axes.
  std::vector<nlohmann::json> values;
  /// Directory name under DIR/trials: "<axis>=<value>__…__trial<k>", filesystem-safe (no
  /// separators, so it is also a plain CSV field).
  std::string name;
  SimScenario scenario;
  /// TrialKey of this trial: 16 hex digits, stored in its metrics.json as "trial_key".
  std::string key;
};

/// The reuse key of a trial: FNV-1a (64 bit) over the tool version, the configured scenario
/// document (the sweep's scenario with this configuration's axis values set, "sweep"
/// removed, as canonical JSON: keys sorted, no whitespace) and the trial's seed, as 16 hex
/// digits. Two trials share a key only when they would compute the same metrics.
[[nodiscard]] std::string TrialKey(const nlohmann::json& configured, std::uint64_t seed);

/// Parses the "sweep" object of `document` (a scenario). Throws network::ScenarioError
/// naming the field, e.g. "sweep.axes[1].key: unknown scenario key".
[[nodiscard]] SweepSpec ParseSweepSpec(const nlohmann::json& document);

/// The scenario document with one axis value set at a dotted key (which must exist in the
/// scenario or be one of its optional fields). Throws network::ScenarioError.
[[nodiscard]] nlohmann::json WithValue(nlohmann::json document, const std::string& key, const nlohmann::json& value);

/// Every trial of the grid, each scenario validated (a bad configuration is reported before
/// any trial runs); more than kMaxSweepTrials trials in all is a ScenarioError. `trials_override` replaces SweepSpec::trials (e.g. a reduced CI sweep).
[[nodiscard]] std::vector<SweepTrial> ExpandSweep(const nlohmann::json& document, std::optional<int> trials_override = {});

/// Which trials of the grid one run computes: trial number k of the expansion order (every
/// configuration's trials in turn, ExpandSweep) belongs to shard k mod count. Round robin
/// spreads every configuration's cost over the shards, so N shards take about equally long.
struct SweepShard {
  int index = 0;  ///< I, in [0, count).
  int count = 1;  ///< N ≥ 1; 1 is the whole grid.
  /// "I/N".
  [[nodiscard]] std::string Text() const { return std::to_string(index) + "/" + std::to_string(count); }
  /// Whether trial number k of the expansion belongs to this shard.
  [[nodiscard]] bool Holds(std::size_t k) const { return k % static_cast<std::size_t>(count) == static_cast<std::size_t>(index); }
};

/// Most shards of one sweep (as many as trials).
inline constexpr int kMaxSweepShards = kMaxSweepTrials;

/// Parses "I/N" strictly: two plain decimal integers (digits only, no sign, no leading zero
/// except "0" itself, no spaces) with 0 ≤ I < N ≤ kMaxSweepShards. Throws
/// network::ScenarioError("--shard", …) quoting the text otherwise.
[[nodiscard]] SweepShard ParseSweepShard(const std::string& text);

/// How to run a sweep.
struct SweepOptions {
  int jobs = 1;
  std::string out_dir;
  std::optional<int> trials;
  /// Runs only this shard's trials (SweepOutcome::trials holds only those).
  SweepShard shard;
  /// Called once per trial when it is done (from worker threads, one at a time).
  std::function<void(int done, int total, const SweepTrial& trial, bool reused)> progress;
};

/// A finished trial: its place in the grid and metrics.json.
struct SweepRow {
  const SweepTrial* trial = nullptr;
  nlohmann::json metrics;
};

/// What RunSweep did.
struct SweepOutcome {
  SweepSpec spec;
  std::vector<SweepTrial> trials;  ///< The grid's trials (a shard's only, when run as one).
  std::vector<nlohmann::json> metrics;  ///< Parallel to trials.
  int reused = 0;
};

/// Runs (or reuses) every trial of options.shard with `jobs` worker threads (trials are independent and
/// deterministic, so the results do not depend on jobs), writing DIR/trials/*/metrics.json.
/// Throws network::ScenarioError for a bad sweep or a trial whose input is bad (naming the
/// trial; an input error found in a worker thread stays an input error), io::OutputError
/// when a file cannot be written, std::runtime_error when a trial fails otherwise.
[[nodiscard]] SweepOutcome RunSweep(const nlohmann::json& document, const SweepOptions& options);

/// DIR/trials/<name>/metrics.json, where a sweep into DIR keeps a trial's result.
[[nodiscard]] std::filesystem::path TrialFile(const std::filesystem::path& out_dir, const SweepTrial& trial);

/// The JSON object in a trial's metrics.json; nullopt when the file is absent, unreadable or
/// not a complete JSON object.
[[nodiscard]] std::optional<nlohmann::json> ReadTrialMetrics(const std::filesystem::path& path);

/// A trial file's string field ("sweep_trial", "trial_key"); nullopt when it is absent or not a
/// string (a file edited into another type is a mismatch, not an internal error).
[[nodiscard]] std::optional<std::string> TrialField(const nlohmann::json& metrics, const char* key);

/// summary.csv: one row per trial (name, configuration, trial, seed, the axis values, then
/// every metric that any trial reported, columns sorted by name).
[[nodiscard]] std::string SummaryCsv(const SweepOutcome& outcome);

/// table.md: per configuration the mean (and min–max) of each metric over its trials.
[[nodiscard]] std::string SummaryTable(const SweepOutcome& outcome, const std::vector<std::string>& metrics);

/// A metric of one trial as a number (booleans as 0/1); nullopt when absent or null.
[[nodiscard]] std::optional<double> MetricValue(const nlohmann::json& metrics, const std::string& key);

/// A scenario field that must be a non-empty string; throws network::ScenarioError(field,
/// "not a non-empty string") otherwise.
[[nodiscard]] std::string NonEmptyString(const nlohmann::json& value, const std::string& field);

/// x rounded to 3 decimals, printed with up to 10 significant digits ("0.333", "1085", "-0.9"):
/// the numbers of table.md and comparison.md.
[[nodiscard]] std::string ShortNumber(double x);

/// Text of an axis value for names, labels and CSV: numbers as written, [a, b] as "a-b".
[[nodiscard]] std::string ValueText(const nlohmann::json& value);

}  // namespace cuvtrack::sim
