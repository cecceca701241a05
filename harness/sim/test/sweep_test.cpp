#include "harness/sim/sweep.h"

#include <filesystem>
#include <set>

#include <gtest/gtest.h>

#include "harness/network/strict_json.h"

namespace cuvtrack::sim {
namespace {

nlohmann::json Grid() {
  return nlohmann::json::parse(R"({
    "environment": {"width": 12, "height": 12}, "duration": 3, "seed": 9, "task": "tracking",
    "robots": {"count": 3, "placement": "random", "sigma": 0.1}, "targets": {"count": 2},
    "filter": {"sensor_range": 3},
    "sweep": {"trials": 2,
              "axes": [{"key": "robots.count", "values": [2, 3]},
                       {"key": "method", "values": ["cuv", "baseline"]}],
              "plots": [{"name": "ospa", "metrics": ["ospa_mean"], "x": "robots.count", "panels": ["method"]}]}})");
}

TEST(Sweep, ExpandsTheProductFirstAxisSlowestWithCommonSeeds) {
  const std::vector<SweepTrial> trials = ExpandSweep(Grid());
  ASSERT_EQ(trials.size(), 8u);
  EXPECT_EQ(trials[0].scenario.robots.count, 2);
  EXPECT_EQ(trials[0].scenario.method, Method::kCuv);
  EXPECT_EQ(trials[2].scenario.method, Method::kBaseline);
  EXPECT_EQ(trials[4].scenario.robots.count, 3);
  EXPECT_EQ(trials[1].trial, 1);
  // Trial k has one seed across configurations, and the seeds of k differ.
  EXPECT_EQ(trials[0].scenario.seed, trials[6].scenario.seed);
  EXPECT_NE(trials[0].scenario.seed, trials[1].scenario.seed);
  std::set<std::string> names;
  for (const SweepTrial& t : trials) names.insert(t.name);
  EXPECT_EQ(names.size(), trials.size());
  EXPECT_EQ(trials[0].name, "robots.count=2__method=cuv__trial0");
}

TEST(Sweep, BadAxesAndPlotsAreNamed) {
  nlohmann::json d = Grid();
  d["sweep"].erase("plots");
  d["sweep"]["axes"][0]["key"] = "robots.colour";
  try {
    static_cast<void>(ExpandSweep(d));
    FAIL();
  } catch (const network::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("robots.colour: unknown key"), std::string::npos) << e.what();
  }
  d = Grid();
  nlohmann::json many = nlohmann::json::array();
  for (int k = 0; k < 1000; ++k) many.push_back(k + 1);
  d["sweep"]["axes"] = {{{"key", "robots.count"}, {"values", many}}, {{"key", "targets.count"}, {"values", many}}};
  d["sweep"].erase("plots");
  EXPECT_THROW(static_cast<void>(ExpandSweep(d)), network::ScenarioError);  // 2·10⁶ trials
  d = Grid();
  d["sweep"]["plots"][0]["x"] = "targets.count";
  EXPECT_THROW(static_cast<void>(ParseSweepSpec(d)), network::ScenarioError);
  // A plot name is a file name inside the output directory, never a path out of it.
  d = Grid();
  d["sweep"]["plots"][0]["name"] = "../escape";
  EXPECT_THROW(static_cast<void>(ParseSweepSpec(d)), network::ScenarioError);
  // Two configurations whose values print alike would share one trial directory.
  d = Grid();
  d["sweep"].erase("plots");
  d["sweep"]["axes"] = {{{"key", "robots.sigma"}, {"values", {0.1, 0.10000000001}}}};
  EXPECT_THROW(static_cast<void>(ExpandSweep(d)), network::ScenarioError);
}

TEST(Sweep, RunsWritesAndResumes) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "cuvtrack_sweep_test";
  std::filesystem::remove_all(dir);
  SweepOptions options;
  options.jobs = 2;
  options.out_dir = dir.string();
  const SweepOutcome first = RunSweep(Grid(), options);
  EXPECT_EQ(first.reused, 0);
  ASSERT_EQ(first.metrics.size(), 8u);
  for (const nlohmann::json& m : first.metrics) EXPECT_TRUE(m.contains("ospa_mean"));
  options.jobs = 1;
  const SweepOutcome second = RunSweep(Grid(), options);
  EXPECT_EQ(second.reused, 8);
  EXPECT_EQ(SummaryCsv(first), SummaryCsv(second));  // also: jobs does not change results
  const std::string csv = SummaryCsv(first);
  EXPECT_EQ(csv.substr(0, csv.find('\n')).find("name,configuration,trial,seed,robots.count,method"), 0u);
  std::filesystem::remove_all(dir);
}

// Issue 14: after an edit of the scenario (here its duration) a rerun into the same directory
// reused every old trial and summary.csv was stale. Only an unchanged trial is reused now.
TEST(Sweep, AnEditedScenarioNeverReusesOldTrials) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "cuvtrack_sweep_edit_test";
  std::filesystem::remove_all(dir);
  SweepOptions options;
  options.out_dir = dir.string();
  options.trials = 1;
  nlohmann::json d = Grid();
  d["sweep"]["axes"].erase(1);
  d["sweep"].erase("plots");
  const SweepOutcome first = RunSweep(d, options);
  ASSERT_EQ(first.trials.size(), 2u);
  d["duration"] = 4;
  const SweepOutcome edited = RunSweep(d, options);
  EXPECT_EQ(edited.reused, 0);
  EXPECT_NE(edited.metrics[0]["steps"], first.metrics[0]["steps"]);
  // Only the configuration whose scenario changed reruns.
  d["sweep"]["axes"][0]["values"] = {2, 4};
  const SweepOutcome extended = RunSweep(d, options);
  EXPECT_EQ(extended.reused, 1);
  EXPECT_EQ(RunSweep(d, options).reused, 2);
  std::filesystem::remove_all(dir);
}

TEST(Sweep, TheTrialKeyCoversScenarioAndSeedButNotFormatting) {
  const nlohmann::json a = nlohmann::json::parse(R"({"duration": 3, "robots": {"count": 2}})");
  const nlohmann::json same = nlohmann::json::parse(R"({ "robots" : {"count":2},
                                                         "duration":3 })");
  EXPECT_EQ(TrialKey(a, 1), TrialKey(same, 1));
  EXPECT_EQ(TrialKey(a, 1).size(), 16u);
  EXPECT_NE(TrialKey(a, 1), TrialKey(a, 2));
  nlohmann::json b = a;
  b["robots"]["count"] = 3;
  EXPECT_NE(TrialKey(a, 1), TrialKey(b, 1));
  const std::vector<SweepTrial> trials = ExpandSweep(Grid());
  std::set<std::string> keys;
  for (const SweepTrial& t : trials) keys.insert(t.key);
  EXPECT_EQ(keys.size(), trials.size());
}

// A grid point whose robots cannot be placed is bad input in a worker thread too (it was an
// internal error in `cuv sweep`, exit 1, and bad input in `cuv run`, exit 2).
TEST(Sweep, BadInputInAWorkerStaysBadInput) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "cuvtrack_sweep_bad_worker_test";
  std::filesystem::remove_all(dir);
  nlohmann::json d = Grid();
  d["environment"] = {{"width", 2}, {"height", 2}};
  d["robots"]["sigma"] = 0.4;
  d["sweep"]["axes"] = {{{"key", "robots.count"}, {"values", {1, 60}}}};
  d["sweep"].erase("plots");
  SweepOptions options;
  options.out_dir = dir.string();
  options.jobs = 2;
  try {
    static_cast<void>(RunSweep(d, options));
    FAIL() << "no error";
  } catch (const network::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("trial robots.count=60__trial"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cuvtrack::sim
