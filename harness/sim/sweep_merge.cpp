#include "harness/sim/sweep_merge.h"

#include <array>
#include <map>
#include <optional>

#include "harness/network/strict_json.h"

namespace cuvtrack::sim {
namespace {

using network::ScenarioError;
using nlohmann::json;
using namespace network::json_fields;  // NOLINT: the field readers are this file's vocabulary

constexpr std::array<std::string_view, 4> kManifestKeys = {"name", "scenario", "trials", "tool"};
constexpr const char* kManifestFile = "sweep.json";
// How many missing trials an error names before it only counts the rest.
constexpr std::size_t kMissingNamed = 10;

std::string ThisTool() { return std::string("cuv ") + CUVTRACK_VERSION; }

std::string ManifestString(const json& manifest, const char* key, const std::string& where) {
  const json& v = Require(manifest, key, where);
  if (!v.is_string()) throw ScenarioError(Join(where, key), "not a string");
  return v.get<std::string>();
}

// Why two manifests are not parts of one grid, in the words of the first field that differs.
std::string Difference(const SweepManifest& a, const SweepManifest& b) {
  if (a.tool != b.tool) return "written by " + b.tool + ", not " + a.tool;
  if (a.name != b.name) return "from scenario \"" + b.name + "\", not \"" + a.name + "\"";
  if (a.trials != b.trials) return std::to_string(b.trials) + " trials per configuration, not " + std::to_string(a.trials);
  return "from another version of scenario \"" + a.name + "\" (the scenario documents differ)";
}

// The first directory's copy of every trial, checked against the others' copies.
struct Found {
  json metrics;
  std::filesystem::path dir;
};

std::optional<Found> FindTrial(const std::vector<std::filesystem::path>& dirs, const SweepTrial& trial) {
  std::optional<Found> found;
  for (const std::filesystem::path& dir : dirs) {
    const std::filesystem::path file = TrialFile(dir, trial);
    std::error_code error;
    if (!std::filesystem::exists(file, error)) continue;
    std::optional<json> metrics = ReadTrialMetrics(file);
    if (!metrics) throw ScenarioError(file.string(), "not a complete metrics.json");
    if (TrialField(*metrics, "sweep_trial") != trial.name || TrialField(*metrics, "trial_key") != trial.key) {
      throw ScenarioError(file.string(), "trial key " + TrialField(*metrics, "trial_key").value_or("(none)") + " is not " + trial.key +
                                             ": computed from another scenario or tool version than the manifest's");
    }
    if (!found) {
      found = Found{std::move(*metrics), dir};
    } else if (*metrics != found->metrics) {
      throw ScenarioError("trial " + trial.name, "differs between " + found->dir.string() + " and " + dir.string() +
                                                     " (same trial key, different results)");
    }
  }
  return found;
}

}  // namespace

SweepManifest MakeManifest(std::string name, json document, int trials) {
  return SweepManifest{std::move(name), std::move(document), trials, ThisTool()};
}

std::string ManifestText(const SweepManifest& manifest) {
  const json j = {{"name", manifest.name}, {"scenario", manifest.document}, {"trials", manifest.trials}, {"tool", manifest.tool}};
  return j.dump(2) + "\n";
}

SweepManifest ReadManifest(const std::filesystem::path& dir) {
  const std::filesystem::path path = dir / kManifestFile;
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw ScenarioError(dir.string(), "not a sweep output directory (no sweep.json, which cuv sweep writes first)");
  }
  const std::string where = path.string();
  const std::string text = network::ReadTextFile(where);  // its errors name the file
  const json j = [&] {
    try {
      return network::ParseStrictJson(text);
    } catch (const ScenarioError& e) {  // a parse error names no file
      throw ScenarioError(where, e.what());
    }
  }();
  if (!j.is_object()) throw ScenarioError(where, "not an object");
  CheckKeys(j, kManifestKeys, where);
  SweepManifest manifest;
  manifest.name = ManifestString(j, "name", where);
  manifest.document = Require(j, "scenario", where);
  if (!manifest.document.is_object()) throw ScenarioError(Join(where, "scenario"), "not an object");
  manifest.trials = Integer(Require(j, "trials", where), Join(where, "trials"), 1, kMaxSweepTrials);
  manifest.tool = ManifestString(j, "tool", where);
  return manifest;
}

MergedSweep MergeSweeps(const std::vector<std::filesystem::path>& dirs) {
  if (dirs.empty()) throw ScenarioError("--merge", "no directory given");
  MergedSweep merged{ReadManifest(dirs.front()), {}};
  if (merged.manifest.tool != ThisTool()) {
    throw ScenarioError(dirs.front().string(), "written by " + merged.manifest.tool + ", this is " + ThisTool() +
                                                   " (rerun the shards with this tool)");
  }
  for (std::size_t d = 1; d < dirs.size(); ++d) {
    const SweepManifest other = ReadManifest(dirs[d]);
    if (!(other == merged.manifest)) {
      throw ScenarioError(dirs[d].string(), "not a shard of the sweep in " + dirs.front().string() + ": " + Difference(merged.manifest, other));
    }
  }
  SweepOutcome& outcome = merged.outcome;
  try {
    outcome.spec = ParseSweepSpec(merged.manifest.document);
    outcome.trials = ExpandSweep(merged.manifest.document, merged.manifest.trials);
  } catch (const ScenarioError& e) {
    throw ScenarioError((dirs.front() / kManifestFile).string(), e.what());
  }
  std::vector<std::string> missing;
  for (const SweepTrial& trial : outcome.trials) {
    std::optional<Found> found = FindTrial(dirs, trial);
    if (!found) {
      missing.push_back(trial.name);
      outcome.metrics.emplace_back();
      continue;
    }
    outcome.metrics.push_back(std::move(found->metrics));
  }
  if (!missing.empty()) {
    std::string names;
    for (std::size_t k = 0; k < std::min(missing.size(), kMissingNamed); ++k) names += (k ? ", " : "") + missing[k];
    if (missing.size() > kMissingNamed) names += " and " + std::to_string(missing.size() - kMissingNamed) + " more";
    throw ScenarioError("--merge", std::to_string(missing.size()) + " of " + std::to_string(outcome.trials.size()) +
                                       " trials are in none of the directories (a shard missing or unfinished?): " + names);
  }
  outcome.reused = static_cast<int>(outcome.trials.size());
  return merged;
}

}  // namespace cuvtrack::sim
