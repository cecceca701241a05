#pragma once
/// @file
/// Sweeps beyond one machine: every sweep writes DIR/sweep.json (its manifest: the scenario
/// document, the trials per configuration, the scenario's name and the tool version), so the
/// trial directories of shards run anywhere (`cuv sweep --shard I/N`, one DIR each) can be
/// merged without the scenario file. A merge is the sweep that one run would have been: the
/// same trials in the same order, so the same summary.csv, table.md and plots, byte for byte.

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "harness/sim/sweep.h"

namespace cuvtrack::sim {

/// DIR/sweep.json. Two sweeps are parts of one grid exactly when their manifests are equal.
struct SweepManifest {
  std::string name;           ///< Scenario name (plot titles, the default output directory).
  nlohmann::json document;    ///< The scenario document as parsed (its "sweep" object included).
  int trials = 1;             ///< Trials per configuration actually run (--trials or the scenario's).
  std::string tool;           ///< "cuv <version>" of the tool that wrote it.

  friend bool operator==(const SweepManifest&, const SweepManifest&) = default;
};

/// The manifest of a sweep of `document` run by this tool (tool = "cuv " CUVTRACK_VERSION).
[[nodiscard]] SweepManifest MakeManifest(std::string name, nlohmann::json document, int trials);

/// The manifest file's text: canonical JSON (keys sorted, 2-space indent) and a newline.
[[nodiscard]] std::string ManifestText(const SweepManifest& manifest);

/// Reads DIR/sweep.json. Throws network::ScenarioError naming the file and the problem
/// (absent: "not a sweep output directory"; a missing or mistyped field).
[[nodiscard]] SweepManifest ReadManifest(const std::filesystem::path& dir);

/// A merged grid: its manifest and the outcome a single run would have returned.
struct MergedSweep {
  SweepManifest manifest;
  SweepOutcome outcome;
};

/// Combines the trial directories of `dirs` (shards, partial or whole runs, any overlap)
/// into the whole grid. Throws network::ScenarioError (an input error, exit 2), naming what
/// is wrong, when
/// - a manifest differs from the first one's (another scenario, --trials or tool version),
///   or the tool version is not this tool's (the trial keys would not match);
/// - a trial's metrics.json carries another trial key (another scenario or tool version), or
///   is present but not a complete JSON object;
/// - a trial is in no directory (the first missing ones are named, with their count);
/// - two directories hold the same trial with different bytes.
[[nodiscard]] MergedSweep MergeSweeps(const std::vector<std::filesystem::path>& dirs);

}  // namespace cuvtrack::sim
