/// @file
/// `cuv explore` and `cuv replay` end to end: exit codes, the --json contract, traces that
/// replay byte for byte, and one-line errors.

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "harness/cli/test/cuv_test_util.h"

namespace cuvtrack::cli::test {
namespace {

namespace fs = std::filesystem;

TEST(ExploreIntegration, NaiveBlockingDeadlocksAndTheTraceReplays) {
  const fs::path dir = FreshDirectory("explore_naive");
  const ProcessResult r = Cuv({"explore", Scenario("deadlock_naive.json"), "--strategy", "random", "--schedules", "50",
                               "--seed", "3", "--trace-out", dir.string(), "--json"});
  ASSERT_EQ(r.exit_code, 1) << r.err;
  const nlohmann::json doc = nlohmann::json::parse(r.out);
  for (const char* key : {"strategy", "schedules_run", "distinct_traces", "complete", "properties", "violations", "deadlocks", "elapsed_s"}) {
    EXPECT_TRUE(doc.contains(key)) << key;
  }
  EXPECT_EQ(doc["strategy"], "random");
  EXPECT_EQ(doc["schedules_run"], 50);
  EXPECT_EQ(doc["complete"], false);
  ASSERT_FALSE(doc["deadlocks"].empty());
  const nlohmann::json& deadlock = doc["deadlocks"][0];
  EXPECT_EQ(deadlock["cycle"], nlohmann::json({0, 1}));
  const std::string trace = deadlock["trace"].get<std::string>();
  ASSERT_TRUE(fs::exists(trace));
  const ProcessResult replay = Cuv({"replay", trace});
  EXPECT_EQ(replay.exit_code, 0) << replay.out << replay.err;
  EXPECT_NE(replay.out.find("identical"), std::string::npos) << replay.out;
  fs::remove_all(dir);
}

TEST(ExploreIntegration, ShippedSequentialProtocolPassesCompleteExhaustiveSearch) {
  const ProcessResult r = Cuv({"explore", Scenario("deadlock_sequential.json"), "--strategy", "exhaustive", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const nlohmann::json doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["complete"], true);
  EXPECT_TRUE(doc["violations"].empty());
  EXPECT_TRUE(doc["deadlocks"].empty());
  EXPECT_EQ(doc["properties"], nlohmann::json({"deadlock_free", "exchange_complete"}));
  EXPECT_GT(doc["examined"]["exchange_complete"]["expected_receipts"].get<std::int64_t>(), 0) << doc["examined"].dump();
  EXPECT_EQ(doc["examined"]["deadlock_free"]["robots"].get<std::int64_t>() % 4, 0) << "four robots a run";
}

// --reduction selects the exhaustive search's reduction, and the JSON names it; the default is
// sleep sets with state matching, and source sets with state matching explore fewer steps.
TEST(ExploreIntegration, ReductionIsSelectableAndNamed) {
  std::map<std::string, std::uint64_t> transitions;
  for (const std::string name : {"", "sleep-sets-cache", "source-sets-cache"}) {
    std::vector<std::string> args{"explore", Scenario("deadlock_sequential.json"), "--strategy", "exhaustive", "--json"};
    if (!name.empty()) args.insert(args.end(), {"--reduction", name});
    const ProcessResult r = Cuv(args);
    ASSERT_EQ(r.exit_code, 0) << name << r.out << r.err;
    const nlohmann::json doc = nlohmann::json::parse(r.out);
    EXPECT_EQ(doc["complete"], true) << name;
    EXPECT_EQ(doc["reduction"], name.empty() ? "sleep-sets-cache" : name);
    transitions[name] = doc["transitions"].get<std::uint64_t>();
  }
  EXPECT_EQ(transitions[""], transitions["sleep-sets-cache"]);
  EXPECT_LT(transitions["source-sets-cache"], transitions["sleep-sets-cache"]);
  ExpectOneErrorLine(Cuv({"explore", Scenario("deadlock_sequential.json"), "--strategy", "exhaustive", "--reduction", "dpor"}),
                     "--reduction");
}

TEST(ExploreIntegration, PrintedAlgorithm7DeadlocksOnTheSameRobots) {
  const ProcessResult r = Cuv({"explore", Scenario("deadlock_sequential_paper.json"), "--strategy", "exhaustive", "--json"});
  ASSERT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_FALSE(nlohmann::json::parse(r.out)["deadlocks"].empty());
}

// A search cut short by its delivery budget certifies nothing: exit 1, the reason printed.
TEST(ExploreIntegration, SpentDeliveryBudgetIsAFailureWithItsReason) {
  for (const char* strategy : {"random", "exhaustive"}) {
    const ProcessResult r = Cuv({"explore", Scenario("deadlock_sequential.json"), "--strategy", strategy, "--max-deliveries", "20"});
    EXPECT_EQ(r.exit_code, 1) << strategy << ": " << r.out << r.err;
    EXPECT_NE(r.out.find("INCOMPLETE: delivery budget of 20 spent"), std::string::npos) << r.out;
    const ProcessResult json =
        Cuv({"explore", Scenario("deadlock_sequential.json"), "--strategy", strategy, "--max-deliveries", "20", "--json"});
    const nlohmann::json doc = nlohmann::json::parse(json.out);
    EXPECT_EQ(doc["budget_exceeded"], true);
    EXPECT_EQ(doc["complete"], false);
    EXPECT_GE(doc["deliveries"].get<std::uint64_t>(), 20u);
  }
}

// A run that does not settle within --max-steps deliveries is a violation that names the limit;
// the limit itself is checked like every count.
TEST(ExploreIntegration, RunStepLimitIsNamedAndChecked) {
  const ProcessResult r = Cuv({"explore", Scenario("deadlock_sequential.json"), "--strategy", "lockstep", "--max-steps", "5"});
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("still busy after 5 deliveries (--max-steps)"), std::string::npos) << r.out;
  for (const char* bad : {"0", "100000001", "-3", "1e6"}) {
    const ProcessResult b = Cuv({"explore", Scenario("deadlock_sequential.json"), "--strategy", "lockstep", "--max-steps", bad});
    EXPECT_EQ(b.exit_code, 2) << bad << ": " << b.out << b.err;
    EXPECT_NE(b.err.find("--max-steps"), std::string::npos) << b.err;
  }
}

TEST(ExploreIntegration, ExchangeSetScenarioIsExact) {
  for (const char* strategy : {"lockstep", "random", "pct"}) {
    const ProcessResult r = Cuv({"explore", Scenario("exchange_set.json"), "--strategy", strategy, "--schedules", "5", "--json"});
    EXPECT_EQ(r.exit_code, 0) << strategy << ": " << r.out << r.err;
  }
}

TEST(ExploreIntegration, SameSeedWritesByteIdenticalTraces) {
  const fs::path a = FreshDirectory("explore_a");
  const fs::path b = FreshDirectory("explore_b");
  for (const fs::path& dir : {a, b}) {
    const ProcessResult r = Cuv({"explore", Scenario("deadlock_sequential.json"), "--strategy", "random", "--schedules", "40",
                                 "--seed", "9", "--faults", "drop=0.1,dup=0.05,delay=0.2", "--trace-out", dir.string()});
    ASSERT_EQ(r.exit_code, 1) << r.out << r.err;  // faults break the protocol, and the report says which
    EXPECT_NE(r.out.find("needs fault"), std::string::npos) << r.out;
  }
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(a)) names.push_back(entry.path().filename().string());
  ASSERT_FALSE(names.empty());
  for (const std::string& name : names) {
    EXPECT_EQ(ReadFile((a / name).string()), ReadFile((b / name).string())) << name;
    EXPECT_EQ(Cuv({"replay", (a / name).string()}).exit_code, 0) << name;
  }
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(ExploreIntegration, ReplaySaysWhereATamperedTraceDiverges) {
  const fs::path dir = FreshDirectory("explore_tamper");
  ASSERT_EQ(Cuv({"explore", Scenario("deadlock_naive.json"), "--strategy", "lockstep", "--trace-out", dir.string()}).exit_code, 1);
  const std::string path = (dir / "deadlock-0.jsonl").string();
  std::string text = ReadFile(path);
  const std::size_t line2 = text.find('\n', text.find('\n') + 1) + 1;  // the second step
  const std::size_t hash = text.find("\"hash\":\"", line2) + 8;
  text[hash] = text[hash] == '0' ? '1' : '0';
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  const ProcessResult r = Cuv({"replay", path, "--json"});
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  const nlohmann::json doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["identical"], false);
  EXPECT_EQ(doc["diverges_at"], 1);
  fs::remove_all(dir);
}

TEST(ExploreIntegration, BadInputIsOneLineAndExitCode2) {
  ExpectOneErrorLine(Cuv({"explore", "/nonexistent.json", "--strategy", "random"}), "/nonexistent.json: cannot be read");
  ExpectOneErrorLine(Cuv({"explore", Scenario("deadlock_naive.json"), "--strategy", "fastest"}), "--strategy");
  ExpectOneErrorLine(Cuv({"explore", Scenario("deadlock_naive.json"), "--strategy", "random", "--faults", "drop=7"}), "drop");
  ExpectOneErrorLine(Cuv({"explore", Scenario("deadlock_naive.json"), "--strategy", "exhaustive", "--faults", "drop=0.1"}),
                     "exhaustive");
  ExpectOneErrorLine(Cuv({"explore", Scenario("deadlock_naive.json")}), "strategy");
  const fs::path dir = FreshDirectory("explore_bad");
  fs::create_directories(dir);
  const std::string bad = (dir / "bad.json").string();
  std::ofstream(bad) << R"({"environment": [[0,0],[1,0],[1,1]], "robots": [{"id": 0, "position": [0.5, 0.2], "rho": 0.1}],
                           "protocol": "sequential", "colour": "red"})";
  ExpectOneErrorLine(Cuv({"explore", bad, "--strategy", "random"}), "colour: unknown key");
  std::ofstream(bad, std::ios::trunc) << "{\"cuv_trace\": 1}\n{\"index\": 0}\n";
  ExpectOneErrorLine(Cuv({"replay", bad}), "line 2: action: missing");
  std::ofstream(bad, std::ios::trunc) << "{\"cuv_trace\": 1}\n";
  ExpectOneErrorLine(Cuv({"replay", bad}), "line 1: scenario: missing");
  ExpectOneErrorLine(Cuv({"replay", "/nonexistent.jsonl"}), "cannot be read");
  fs::remove_all(dir);
}

TEST(ExploreIntegration, HelpDescribesTheContract) {
  const ProcessResult r = Cuv({"explore", "--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("exhaustive"), std::string::npos);
  EXPECT_EQ(Cuv({"replay", "--help"}).exit_code, 0);
}

}  // namespace
}  // namespace cuvtrack::cli::test
