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

}  // namespace
}  // namespace cuvtrack::sim
