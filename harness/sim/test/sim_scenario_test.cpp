#include "harness/sim/sim_scenario.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/phd/sensor_model.h"
#include "harness/network/strict_json.h"

namespace cuvtrack::sim {
namespace {

nlohmann::json Minimal() {
  return nlohmann::json::parse(R"({"environment": {"width": 20, "height": 10}, "duration": 5, "task": "tracking",
                                   "robots": {"count": 3}, "targets": {"count": 2}})");
}

std::string ErrorOf(const nlohmann::json& document) {
  try {
    static_cast<void>(ParseSimScenarioJson(document));
  } catch (const network::ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(SimScenario, MinimalDocumentGetsDocumentedDefaults) {
  const SimScenario s = ParseSimScenarioJson(Minimal());
  EXPECT_EQ(s.width, 20.0);
  EXPECT_EQ(s.height, 10.0);
  EXPECT_EQ(StepCount(s), 5);
  EXPECT_EQ(s.method, Method::kCuv);
  EXPECT_EQ(s.robots.count, 3);
  EXPECT_FALSE(s.targets.dynamic);
  // Static targets: the filter's model is the static one, on the environment's grid.
  EXPECT_EQ(s.filter.target.motion, phd::MotionKind::kStatic);
  EXPECT_EQ(s.filter.grid.width, 20.0);
  EXPECT_EQ(s.filter.grid.height, 10.0);
  EXPECT_FALSE(s.b_buffer.has_value());
}

TEST(SimScenario, DynamicTargetsSetTheFilterMotionFromTheScenario) {
  nlohmann::json d = Minimal();
  d["targets"]["motion"] = "random_walk";
  d["targets"]["max_speed"] = 0.5;
  d["time_step"] = 0.5;
  d["duration"] = 5;
  const SimScenario s = ParseSimScenarioJson(d);
  EXPECT_TRUE(s.targets.dynamic);
  EXPECT_EQ(s.filter.target.motion, phd::MotionKind::kRandomWalk);
  EXPECT_EQ(s.filter.target.max_speed, 0.5);
  EXPECT_EQ(s.filter.target.time_step, 0.5);
  EXPECT_EQ(StepCount(s), 10);
}

TEST(SimScenario, ErrorsNameTheField) {
  nlohmann::json d = Minimal();
  d["robots"]["colour"] = "red";
  EXPECT_EQ(ErrorOf(d), "robots.colour: unknown key");
  d = Minimal();
  d["robots"]["sigma"] = {0.3, 0.1};
  EXPECT_EQ(ErrorOf(d), "robots.sigma: min > max");
  d = Minimal();
  d["robots"]["placement"] = "explicit";
  d["robots"]["positions"] = {{1, 1}, {30, 1}, {2, 2}};
  EXPECT_NE(ErrorOf(d).find("robots.positions[1]: outside the environment"), std::string::npos);
  d = Minimal();
  d["robots"]["placement"] = "explicit";
  d["robots"]["positions"] = {{1, 1}, {3, 2}, {1, 1}};
  EXPECT_EQ(ErrorOf(d), "robots.positions[2]: coincides with robots.positions[0]");
  d = Minimal();
  d["filter"] = {{"resolution", 3}};  // 20 m is not a multiple of 3 m
  EXPECT_NE(ErrorOf(d).find("filter: GridParams: width must be a positive integer multiple of resolution"), std::string::npos)
      << ErrorOf(d);
  d = Minimal();
  d["task"] = "goals";
  d.erase("targets");
  EXPECT_EQ(ErrorOf(d), "robots.goals: task \"goals\" needs one goal per robot");
  d = Minimal();
  d["density"] = {{"components", 3}};
  EXPECT_EQ(ErrorOf(d), "density: given, but task is not \"density\"");
  d = Minimal();
  d["metrics"] = {{"from", 5}};
  EXPECT_EQ(ErrorOf(d), "metrics.from: not before the end of the trial");
  d = Minimal();
  d["duration"] = std::nan("");
  EXPECT_EQ(ErrorOf(d), "duration: not finite");
  d = Minimal();
  d.erase("task");
  EXPECT_EQ(ErrorOf(d), "task: missing");
  d = Minimal();
  d["metrics"] = {{"extraction", "peaks"}};
  EXPECT_NE(ErrorOf(d).find("metrics.extraction"), std::string::npos) << ErrorOf(d);
  d["metrics"] = {{"extraction", 1}};
  EXPECT_NE(ErrorOf(d).find("metrics.extraction"), std::string::npos) << ErrorOf(d);
}

TEST(SimScenario, ExtractionDefaultsToLocalMaximaAndNamesMatchTheMethods) {
  EXPECT_EQ(ParseSimScenarioJson(Minimal()).metrics.extraction, phd::ExtractionMethod::kLocalMaxima);
  for (const phd::ExtractionMethod m : {phd::ExtractionMethod::kLocalMaxima, phd::ExtractionMethod::kRoundedMass}) {
    nlohmann::json d = Minimal();
    d["metrics"] = {{"extraction", std::string(phd::ExtractionMethodName(m))}};
    EXPECT_EQ(ParseSimScenarioJson(d).metrics.extraction, m);
  }
}

TEST(SimScenario, ExtractionWindowAndConstantDetectionProbabilityAreKeys) {
  nlohmann::json d = Minimal();
  const SimScenario defaults = ParseSimScenarioJson(d);
  EXPECT_EQ(ExtractionOf(defaults.metrics, phd::ExtractionMethod::kLocalMaxima).window_mass_threshold, 0.5);
  EXPECT_EQ(ExtractionOf(defaults.metrics, phd::ExtractionMethod::kLocalMaxima).window_half_width, 2);
  d["metrics"] = {{"window_mass_threshold", 0.25}, {"window_half_width", 1}};
  d["filter"] = {{"detection_probability", 0.8}};
  const SimScenario s = ParseSimScenarioJson(d);
  const phd::ExtractionParams e = ExtractionOf(s.metrics, phd::ExtractionMethod::kRoundedMass);
  EXPECT_EQ(e.method, phd::ExtractionMethod::kRoundedMass);
  EXPECT_EQ(e.window_mass_threshold, 0.25);
  EXPECT_EQ(e.window_half_width, 1);
  const phd::SensorModel sensor(s.filter.sensor, 1.0);
  for (const double r : {0.0, 1.0, 3.3, s.filter.sensor.range}) EXPECT_EQ(sensor.DetectionProbability(r), 0.8) << r;
  EXPECT_EQ(sensor.DetectionProbability(s.filter.sensor.range + 0.01), 0.0);
  d["metrics"] = {{"window_mass_threshold", 0}};
  EXPECT_NE(ErrorOf(d).find("metrics.window_mass_threshold"), std::string::npos) << ErrorOf(d);
  d["metrics"] = {{"window_half_width", -1}};
  EXPECT_NE(ErrorOf(d).find("metrics.window_half_width"), std::string::npos) << ErrorOf(d);
  d["metrics"] = nlohmann::json::object();
  d["filter"] = {{"detection_probability", 1.5}};
  EXPECT_NE(ErrorOf(d).find("filter.detection_probability"), std::string::npos) << ErrorOf(d);
}

TEST(SimScenario, ExtractionOptionsAreKeysAndOffByDefault) {
  nlohmann::json d = Minimal();
  const phd::ExtractionParams defaults = ExtractionOf(ParseSimScenarioJson(d).metrics, phd::ExtractionMethod::kLocalMaxima);
  EXPECT_FALSE(defaults.cell_weight_threshold.has_value());
  EXPECT_FALSE(defaults.hold_threshold.has_value());
  EXPECT_EQ(defaults.position, phd::PeakPosition::kWindowMean);
  EXPECT_EQ(defaults.targets_per_peak, phd::TargetsPerPeak::kOne);
  d["metrics"] = {{"cell_weight_threshold", 0.02}, {"hold_threshold", 0.001}, {"position", "log_quadratic"},
                  {"targets_per_peak", "rounded_mass"}};
  const phd::ExtractionParams e = ExtractionOf(ParseSimScenarioJson(d).metrics, phd::ExtractionMethod::kLocalMaxima);
  EXPECT_EQ(e.cell_weight_threshold, 0.02);
  EXPECT_EQ(e.hold_threshold, 0.001);
  EXPECT_EQ(e.position, phd::PeakPosition::kLogQuadratic);
  EXPECT_EQ(e.targets_per_peak, phd::TargetsPerPeak::kRoundedMass);
  d["metrics"] = {{"position", "vertex"}};
  EXPECT_NE(ErrorOf(d).find("metrics.position"), std::string::npos) << ErrorOf(d);
  d["metrics"] = {{"targets_per_peak", 2}};
  EXPECT_NE(ErrorOf(d).find("metrics.targets_per_peak"), std::string::npos) << ErrorOf(d);
  d["metrics"] = {{"cell_weight_threshold", 0.02}, {"window_mass_threshold", 0.2}};
  EXPECT_NE(ErrorOf(d).find("give one peak test"), std::string::npos) << ErrorOf(d);
  for (const char* key : {"cell_weight_threshold", "hold_threshold"}) {
    for (const nlohmann::json& bad : {nlohmann::json(0), nlohmann::json(-1), nlohmann::json("0.1")}) {
      d["metrics"] = {{key, bad}};
      EXPECT_NE(ErrorOf(d).find(std::string("metrics.") + key), std::string::npos) << ErrorOf(d);
    }
  }
}

// A σ_env the quadrature cannot resolve gave OSP and DIP of 0 with exit 0; now it is refused
// with the bound (1e-6 × diam(E)), and a σ at the bound is accepted.
TEST(SimScenario, DensityBelowTheEnvironmentsResolutionIsRefused) {
  nlohmann::json d = Minimal();
  d["task"] = "density";
  d.erase("targets");
  const double bound = 1e-6 * std::hypot(20.0, 10.0);
  d["density"] = {{"sigma", 1e-300}};
  EXPECT_EQ(ErrorOf(d), "density.sigma: below 2.24e-05 m (1e-6 x the environment's diameter): too small to integrate");
  d["density"] = {{"sigma", 0.99 * bound}};
  EXPECT_NE(ErrorOf(d), "");
  d["density"] = {{"sigma", bound}};
  EXPECT_EQ(ErrorOf(d), "");
}

TEST(SimScenario, DensityMotionIsOneOfTwoLaws) {
  nlohmann::json d = Minimal();
  d["task"] = "density";
  d.erase("targets");
  EXPECT_EQ(ParseSimScenarioJson(d).density.motion, DensityMotion::kRandomWalk);
  d["density"] = {{"motion", "heading"}, {"turn_sigma", 0.2}};
  const SimScenario s = ParseSimScenarioJson(d);
  EXPECT_EQ(s.density.motion, DensityMotion::kHeading);
  EXPECT_EQ(s.density.turn_sigma, 0.2);
  d["density"] = {{"motion", "levy"}};
  EXPECT_EQ(ErrorOf(d), "density.motion: must be \"random_walk\" or \"heading\"");
  d["density"] = {{"motion", 3}};
  EXPECT_EQ(ErrorOf(d), "density.motion: must be \"random_walk\" or \"heading\"");
  d["density"] = {{"turn_sigma", -1}};
  EXPECT_NE(ErrorOf(d), "");
}

TEST(SimScenario, SweepObjectIsKeptForTheSweepRunner) {
  nlohmann::json d = Minimal();
  d["sweep"] = {{"trials", 2}};
  const SimScenario s = ParseSimScenarioJson(d);
  EXPECT_EQ(s.sweep["trials"], 2);
}

}  // namespace
}  // namespace cuvtrack::sim
