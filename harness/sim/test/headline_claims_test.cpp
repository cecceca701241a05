// The paper's headline claims on reduced versions of the shipped experiment files (fewer
// configurations, shorter runs), so CI checks them on every change:
//  - Fig. 7: the antipodal swap reaches every goal without a collision;
//  - Table 2: with CUV cells and CARs no uncertainty balls overlap, the baseline's do;
//  - Fig. 9: the OSP is well above the DIP;
//  - Prop. 2 needs its buffer: b_buffer = 0 under a jumpy localization error collides often.
#include <string>

#include <gtest/gtest.h>

#include "harness/network/strict_json.h"
#include "harness/sim/sweep.h"
#include "harness/sim/trial.h"

namespace cuvtrack::sim {
namespace {

nlohmann::json Scenario(const std::string& name) {
  return network::ParseStrictJson(network::ReadTextFile(std::string(CUVTRACK_SOURCE_DIR) + "/scenarios/" + name));
}

// The scenario with some fields replaced (dotted keys, as in a sweep) and its sweep removed.
SimScenario Reduced(nlohmann::json document, const std::vector<std::pair<std::string, nlohmann::json>>& values) {
  document.erase("sweep");
  for (const auto& [key, value] : values) document = WithValue(std::move(document), key, value);
  return ParseSimScenarioJson(document);
}

TrialOptions NoFrames() {
  TrialOptions options;
  options.record_frames = false;
  return options;
}

TEST(HeadlineClaims, Fig7AntipodalSwapReachesEveryGoalWithoutCollision) {
  const SimScenario s = Reduced(Scenario("fig7_antipodal.json"), {});
  const TrialMetrics m = RunTrial(s, NoFrames()).metrics;
  EXPECT_EQ(m.reached_goals.value_or(0), s.robots.count);
  EXPECT_EQ(m.collisions.ball_overlap_events, 0);
  EXPECT_EQ(m.collisions.contact_events, 0);
}

TEST(HeadlineClaims, Table2CarAvoidsTheCollisionsOfTheBaseline) {
  for (const double sigma : {0.2, 0.4}) {
    const std::vector<std::pair<std::string, nlohmann::json>> values = {
        {"robots.count", 50}, {"robots.sigma", sigma}, {"duration", 150}, {"metrics.from", 0}};
    const TrialMetrics cuv = RunTrial(Reduced(Scenario("table2_cuv.json"), values), NoFrames()).metrics;
    const TrialMetrics baseline =
        RunTrial(Reduced(Scenario("table2_baseline.json"), values), NoFrames()).metrics;
    EXPECT_EQ(cuv.collisions.ball_overlap_events, 0) << "sigma " << sigma;
    EXPECT_GE(cuv.collisions.min_ball_gap, 0.0) << "sigma " << sigma;
    EXPECT_GT(baseline.collisions.ball_overlap_events, 0) << "sigma " << sigma;
  }
}

TEST(HeadlineClaims, Fig9OspIsAtLeastTwiceTheDip) {
  for (const char* method : {"cuv", "baseline"}) {
    const SimScenario s = Reduced(Scenario("fig9_coverage.json"),
                                  {{"method", method}, {"robots.count", 20}, {"duration", 60}, {"metrics.from", 30}});
    const TrialMetrics m = RunTrial(s, NoFrames()).metrics;
    ASSERT_TRUE(m.osp && m.dip);
    EXPECT_GT(*m.osp, 2.0 * *m.dip) << method << ": OSP " << *m.osp << ", DIP " << *m.dip;
  }
}

TEST(HeadlineClaims, CarSafetyNeedsTheBuffer) {
  const nlohmann::json document = Scenario("small_buffer.json");
  const TrialMetrics none = RunTrial(Reduced(document, {{"b_buffer", 0}, {"duration", 60}}), NoFrames()).metrics;
  const TrialMetrics enough =
      RunTrial(Reduced(document, {{"b_buffer", "auto"}, {"duration", 60}}), NoFrames()).metrics;
  // Without the buffer the CAR guarantee is void and balls overlap often; with it, what is left
  // are the rare squeezes of finding 12 (docs/findings.md) (a robot whose CAR vanished between
  // neighbours), two orders of magnitude fewer.
  EXPECT_GT(none.collisions.ball_overlap_events, 100);
  EXPECT_LE(100 * enough.collisions.ball_overlap_events, none.collisions.ball_overlap_events);
}

}  // namespace
}  // namespace cuvtrack::sim
