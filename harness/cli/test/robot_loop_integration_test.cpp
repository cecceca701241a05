/// @file
/// The whole-robot agents end to end: `cuv run --strategy` gives the same trajectories and
/// OSPA under every delivery order with every in-loop claim checked, and `cuv explore` runs
/// the closed-loop scenarios under random, PCT and exhaustive search.

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "harness/cli/test/cuv_test_util.h"

namespace cuvtrack::cli::test {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kLoopProperties = {
    "car_separation", "cells_match_centralized", "crash_coverage",      "cuv_coverage",        "deadlock_free",          "epochs_progress",
    "exchange_sets_complete", "gone_obstacle_clear", "mass_accounted", "no_double_counting", "particles_conserved", "phd_matches_centralized",
    "regather_converges", "silence_bound", "silent_bounds"};

TEST(RobotLoopIntegration, QuickstartIsByteIdenticalUnderRandomAndPctDelivery) {
  const fs::path dir = FreshDirectory("robot_loop_run");
  const ProcessResult lockstep = Cuv({"run", Scenario("quickstart.json"), "--out", (dir / "lockstep").string(), "--quiet"});
  ASSERT_EQ(lockstep.exit_code, 0) << lockstep.err;
  for (const std::vector<std::string>& order : std::vector<std::vector<std::string>>{
           {"--strategy", "random", "--seed", "1"}, {"--strategy", "random", "--schedule-seed", "9"}, {"--strategy", "pct", "--schedule-seed", "4"}}) {
    const fs::path out = dir / order[1];
    std::vector<std::string> args = {"run", Scenario("quickstart.json"), "--out", out.string(), "--quiet", "--check-oracle"};
    args.insert(args.end(), order.begin(), order.end());
    const ProcessResult r = Cuv(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(ReadFile(out / "trajectory.csv"), ReadFile(dir / "lockstep" / "trajectory.csv")) << order[1];
    EXPECT_EQ(ReadFile(out / "ospa.csv"), ReadFile(dir / "lockstep" / "ospa.csv")) << order[1];
    const nlohmann::json metrics = nlohmann::json::parse(ReadFile(out / "metrics.json"));
    EXPECT_EQ(metrics["strategy"], order[1]);
    EXPECT_EQ(metrics["checks"]["properties"], nlohmann::json(kLoopProperties));
    EXPECT_EQ(metrics["checks"]["epochs_checked"], 121);
    // What the checks examined is reported, and the CAR check looked at pairs of robots.
    EXPECT_GT(metrics["checks"]["examined"]["car_separation"]["robot_pairs"].get<std::int64_t>(), 0) << metrics["checks"].dump();
    EXPECT_TRUE(metrics["checks"]["violations"].empty());
  }
  fs::remove_all(dir);
}

nlohmann::json Explore(const std::string& scenario, const std::string& strategy, const std::string& schedules, int exit_code = 0) {
  const ProcessResult r = Cuv({"explore", Scenario(scenario), "--strategy", strategy, "--schedules", schedules, "--json"});
  EXPECT_EQ(r.exit_code, exit_code) << r.out << r.err;
  return nlohmann::json::parse(r.out);
}

// 500 schedules per strategy; 100 in the sanitizer pass, which runs the same code 10–20 times
// slower (ci/deep runs 20 000).
#if defined(CUVTRACK_SANITIZED)
constexpr int kLoopSchedules = 100;
#else
constexpr int kLoopSchedules = 500;
#endif

TEST(RobotLoopIntegration, RobotLoopPassesRandomAndPctSchedules) {
  for (const char* strategy : {"random", "pct"}) {
    const nlohmann::json doc = Explore("robot_loop.json", strategy, std::to_string(kLoopSchedules));
    EXPECT_EQ(doc["protocol"], "robot");
    EXPECT_EQ(doc["schedules_run"], kLoopSchedules);
    EXPECT_GT(doc["distinct_traces"].get<int>(), kLoopSchedules * 4 / 5) << strategy;
    EXPECT_EQ(doc["properties"], nlohmann::json(kLoopProperties));
    EXPECT_TRUE(doc["violations"].empty()) << doc.dump();
    EXPECT_TRUE(doc["deadlocks"].empty()) << doc.dump();
    // What the in-loop checks looked at, summed over the runs: the ones every lossless run
    // exercises examined something in each.
    const nlohmann::json& examined = doc["examined"];
    EXPECT_EQ(examined["deadlock_free"]["robots"], kLoopSchedules * 6) << examined.dump();
    for (const char* p : {"car_separation", "cells_match_centralized", "phd_matches_centralized", "no_double_counting"}) {
      ASSERT_TRUE(examined.contains(p)) << p;
      EXPECT_GE(examined[p].begin().value().get<std::int64_t>(), kLoopSchedules) << p << ": " << examined.dump();
    }
  }
}

// The two searches below are the slowest tests under the sanitizers (about 30 and 75 s there,
// from `cuv` under ASan): they run in the Release stage only, and the sanitizer stage covers the
// same code paths in the explorer and shrinking tests of network_test and sim_test.
#if defined(CUVTRACK_SANITIZED)
#define CUVTRACK_RELEASE_ONLY() GTEST_SKIP() << "Release stage only (CI time): the same claim runs there"
#else
#define CUVTRACK_RELEASE_ONLY() static_cast<void>(0)
#endif

TEST(RobotLoopIntegration, ThreeRobotsOverTwoEpochsPassCompleteExhaustiveSearch) {
  CUVTRACK_RELEASE_ONLY();
  const nlohmann::json doc = Explore("robot_loop_exhaustive.json", "exhaustive", "1000000");
  EXPECT_EQ(doc["complete"], true);
  EXPECT_EQ(doc["reduction"], "sleep-sets-cache");
  EXPECT_GT(doc["states"].get<int>(), 1000);
  EXPECT_TRUE(doc["violations"].empty());
  EXPECT_TRUE(doc["deadlocks"].empty());
}

// 1000 fault schedules; 250 in the sanitizer pass (67 s there for 1000).
#if defined(CUVTRACK_SANITIZED)
constexpr int kFaultSchedules = 250;
#else
constexpr int kFaultSchedules = 1000;
#endif

// The scenario's own faults (drop, dup, delay, a partition of robots 1 and 2 in epochs 2-3)
// under random schedules: every in-loop claim holds and no robot ever blocks.
TEST(RobotLoopIntegration, RobotLoopFaultsPassesRandomFaultSchedules) {
  const nlohmann::json doc = Explore("robot_loop_faults.json", "random", std::to_string(kFaultSchedules));
  EXPECT_EQ(doc["schedules_run"], kFaultSchedules);
  EXPECT_GT(doc["distinct_traces"].get<int>(), kFaultSchedules * 9 / 10);
  EXPECT_EQ(doc["properties"], nlohmann::json(kLoopProperties));
  EXPECT_TRUE(doc["violations"].empty()) << doc.dump();
  EXPECT_TRUE(doc["deadlocks"].empty()) << doc.dump();
}

// The protocol as printed (timeout "wait") under rare drops: exit 1, and every deadlock's
// shrunk schedule needs exactly one fault, the dropped message it names.
TEST(RobotLoopIntegration, ThePaperProtocolAsPrintedDeadlocksUnderOneDrop) {
  CUVTRACK_RELEASE_ONLY();
  const nlohmann::json doc = Explore("robot_loop_paper_drop.json", "random", "2", 1);
  ASSERT_FALSE(doc["deadlocks"].empty()) << doc.dump();
  for (const nlohmann::json& d : doc["deadlocks"]) {
    ASSERT_EQ(d["faults"].size(), 1u) << d.dump();
    EXPECT_EQ(d["faults"][0]["action"], "drop");
  }
}

// Timers are steps of the trace: a team that waits forever (timeout "wait") on links too lossy
// for its few retransmission rounds deadlocks, the shrunk schedule keeps the timer rounds it
// needs, and `cuv replay` reproduces it step for step.
TEST(RobotLoopIntegration, TimerRoundsAreTracedShrunkAndReplayed) {
  const fs::path dir = FreshDirectory("robot_loop_timers");
  nlohmann::json scenario = nlohmann::json::parse(ReadFile(Scenario("robot_loop_paper_drop.json")));
  scenario["faults"] = "drop=0.3";
  scenario["retransmit"] = 1;
  scenario["duration"] = 2;
  fs::create_directories(dir);
  const fs::path file = dir / "lossy_wait.json";
  std::ofstream(file) << scenario.dump(2);
  const ProcessResult r = Cuv({"explore", file.string(), "--strategy", "random", "--schedules", "1", "--json", "--trace-out", (dir / "traces").string()});
  ASSERT_EQ(r.exit_code, 1) << r.out << r.err;
  const nlohmann::json doc = nlohmann::json::parse(r.out);
  ASSERT_FALSE(doc["deadlocks"].empty()) << doc.dump();
  const std::string trace = doc["deadlocks"][0]["trace"].get<std::string>();
  // A timer is a start from the harness with one value: the trace names its round.
  const std::string text = ReadFile(trace);
  EXPECT_NE(text.find("\"kind\":\"pull\""), std::string::npos) << "the timers made the robots pull";
  const ProcessResult replay = Cuv({"replay", trace});
  EXPECT_EQ(replay.exit_code, 0) << replay.out << replay.err;
  EXPECT_NE(replay.out.find("identical"), std::string::npos) << replay.out;
  fs::remove_all(dir);
}

// Open findings 36 and 37 (docs/findings.md), kept as regression cases: the silent-peer rules are not
// safe under every partition, and the in-loop checks say so. A robot cut off for longer than
// kSilentEpochs is declared gone and frozen at its last beacon, but it is alive and moves out
// of that obstacle (silent_bounds); robots cut off from the first epoch never heard each other,
// so their CARs ignore each other (car_separation). When a fix lands, these flip.
TEST(RobotLoopIntegration, OpenFindingsLongAndEarlyPartitionsBreakTheSilentPeerBounds) {
  const fs::path dir = FreshDirectory("robot_loop_open_findings");
  for (const auto& [spec, property] : std::vector<std::pair<std::string, std::string>>{{"partition=1+2@1-4", "silent_bounds"},
                                                                                        {"partition=1+2@0-3", "car_separation"}}) {
    const ProcessResult r = Cuv({"run", Scenario("robot_loop_faults.json"), "--faults", spec, "--check-oracle", "--quiet", "--out", dir.string()});
    EXPECT_EQ(r.exit_code, 1) << spec << r.err;
    const nlohmann::json metrics = nlohmann::json::parse(ReadFile(dir / "metrics.json"));
    bool found = false;
    for (const nlohmann::json& v : metrics["checks"]["violations"]) found = found || v["property"] == property;
    EXPECT_TRUE(found) << spec << ": " << metrics["checks"]["violations"].dump();
  }
  fs::remove_all(dir);
}

// A crash and a partition each degrade some epochs; the robots then re-gather and the team is
// bitwise the centralized filter again (every claim checked, every episode closed).
TEST(RobotLoopIntegration, AfterACrashOrAPartitionTheFilterReconverges) {
  const fs::path dir = FreshDirectory("robot_loop_faults_run");
  for (const char* spec : {"crash=3@20", "partition=0+1@10-12"}) {
    const ProcessResult r = Cuv({"run", Scenario("quickstart.json"), "--faults", spec, "--check-oracle", "--quiet", "--out", dir.string()});
    ASSERT_EQ(r.exit_code, 0) << spec << r.err;
    const nlohmann::json metrics = nlohmann::json::parse(ReadFile(dir / "metrics.json"));
    const nlohmann::json& faults = metrics["faults"];
    EXPECT_GT(faults["degraded_epochs"].get<int>(), 0) << spec;
    EXPECT_FALSE(faults["reconvergence_epochs"].empty()) << spec;
    EXPECT_EQ(faults["unconverged_episodes"], 0) << spec;
    EXPECT_EQ(metrics["collisions"], 0) << spec;
    EXPECT_TRUE(metrics["checks"]["violations"].empty()) << spec << metrics.dump();
  }
  fs::remove_all(dir);
}

// Regression (finding 22, docs/findings.md): with seed 10905525725756348110 robot 4 drove into crashed
// robot 3 once robot 3 was declared gone (car_separation at epochs 25-27, 4 collisions). A robot
// declared gone now stays a frozen obstacle for the CAR.
TEST(RobotLoopIntegration, SurvivorsKeepClearOfACrashedRobot) {
  const fs::path dir = FreshDirectory("robot_loop_crash_run");
  const ProcessResult r = Cuv({"run", Scenario("quickstart.json"), "--seed", "10905525725756348110", "--faults", "crash=3@20",
                               "--check-oracle", "--quiet", "--out", dir.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json metrics = nlohmann::json::parse(ReadFile(dir / "metrics.json"));
  EXPECT_EQ(metrics["collisions"], 0);
  EXPECT_GT(metrics["min_ball_gap"].get<double>(), 0.0);
  EXPECT_TRUE(metrics["checks"]["violations"].empty()) << metrics.dump();
  fs::remove_all(dir);
}

TEST(RobotLoopIntegration, BadFaultSpecsAreOneLineAndExitTwo) {
  ExpectOneErrorLine(Cuv({"explore", Scenario("robot_loop.json"), "--strategy", "random", "--faults", "drop=0.1,drop=0.2"}),
                     "given twice");
  ExpectOneErrorLine(Cuv({"explore", Scenario("robot_loop.json"), "--strategy", "random", "--faults", "partition=1+2@4-3"}),
                     "ends before it starts");
  ExpectOneErrorLine(Cuv({"run", Scenario("quickstart.json"), "--faults", "crash=99@1", "--quiet"}), "robot 99 does not exist");
  ExpectOneErrorLine(Cuv({"run", Scenario("quickstart.json"), "--faults", "drop=1.5", "--quiet"}), "[0, 1]");
  ExpectOneErrorLine(Cuv({"run", Scenario("quickstart.json"), "--faults", "link=1>1:0.2", "--quiet"}), "link '1>1' leads from a robot to itself");
  ExpectOneErrorLine(Cuv({"explore", Scenario("robot_loop.json"), "--strategy", "random", "--faults", "burst=0.1"}),
                     "burst '0.1' is not PGB:PBG");
  ExpectOneErrorLine(Cuv({"run", Scenario("quickstart.json"), "--faults", "late=0.1@0", "--quiet"}), "must wait at least 1 epoch");
  ExpectOneErrorLine(Cuv({"run", Scenario("quickstart.json"), "--faults", "link=0>99:0.5", "--quiet"}), "robot 99 does not exist");
  ExpectOneErrorLine(Cuv({"explore", Scenario("robot_loop.json"), "--strategy", "random", "--faults", "link=99>0:0.5"}),
                     "robot 99 does not exist");
  ExpectOneErrorLine(Cuv({"explore", Scenario("robot_loop_faults.json"), "--strategy", "exhaustive"}), "exhaustive");
}

TEST(RobotLoopIntegration, AClosedLoopScenarioWithABadFieldIsOneLineAndExitTwo) {
  const fs::path dir = FreshDirectory("robot_loop_bad");
  fs::create_directories(dir);
  const fs::path file = dir / "bad.json";
  nlohmann::json d = nlohmann::json::parse(ReadFile(Scenario("robot_loop.json")));
  d["comm_range"] = -1;
  std::ofstream(file) << d.dump();
  ExpectOneErrorLine(Cuv({"explore", file.string(), "--strategy", "random"}), "comm_range");
  ExpectOneErrorLine(Cuv({"run", Scenario("quickstart.json"), "--strategy", "exhaustive", "--quiet"}), "--strategy");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cuvtrack::cli::test
