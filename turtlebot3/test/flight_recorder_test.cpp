#include "turtlebot3/flight_recorder.h"

#include <algorithm>
#include <deque>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include <gtest/gtest.h>

#include "core/phd/sensor_model.h"
#include "harness/cli/command.h"
#include "harness/cli/explore_command.h"
#include "harness/cli/replay_command.h"
#include "harness/network/strict_json.h"
#include "harness/sim/closed_loop.h"
#include "harness/network/trace.h"
#include "harness/sim/recorded_run.h"
#include "harness/sim/sim_scenario.h"
#include "harness/sim/world_models.h"
#include "turtlebot3/team_setup.h"

namespace cuvtrack::tb3 {
namespace {

const std::string kScenario = std::string(CUVTRACK_SOURCE_DIR) + "/scenarios/hardware_4x4.json";

std::string Slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Four recorded ports on one radio (every message reaches every other port, in order) for
// `epochs` epochs; returns the directory of the recordings.
struct RecordedTeam {
  std::string directory;
  std::vector<std::unique_ptr<FlightRecorder>> recorders;
  std::vector<AgentPort> ports;
  RecordedTeam() = default;
  RecordedTeam(RecordedTeam&& other) noexcept
      : directory(std::exchange(other.directory, {})), recorders(std::move(other.recorders)), ports(std::move(other.ports)) {}
  RecordedTeam& operator=(RecordedTeam&&) = delete;
  RecordedTeam(const RecordedTeam&) = delete;
  RecordedTeam& operator=(const RecordedTeam&) = delete;
  ~RecordedTeam() {
    recorders.clear();
    std::error_code ec;
    if (!directory.empty()) std::filesystem::remove_all(directory, ec);
  }
};

RecordedTeam Record(const std::string& name, int epochs, RecorderLimits limits) {
  const sim::SimScenario s = sim::ReadSimScenario(kScenario);
  const nlohmann::json document = network::ParseStrictJson(network::ReadTextFile(kScenario));
  RecordedTeam team;
  team.directory = (std::filesystem::temp_directory_path() / ("cuvtrack_recorder_" + name)).string();
  std::filesystem::remove_all(team.directory);
  team.ports.reserve(static_cast<std::size_t>(s.robots.count));
  for (int k = 0; k < s.robots.count; ++k) {
    team.ports.emplace_back(MakeRobotAgent(s, k), s.robots.count);
    team.recorders.push_back(std::make_unique<FlightRecorder>(team.directory, k, s.robots.count, document, limits));
    team.ports.back().set_observer(team.recorders.back().get());
  }
  sim::InitialWorld w = sim::MakeInitialWorld(s);
  sim::TargetTruth targets(s, w.target_rng);
  const phd::SensorModel sensor(s.filter.sensor, s.filter.grid.resolution);
  std::deque<std::pair<int, Bytes>> air;
  const auto take = [&air](int from, AgentPort::Result r) {
    for (Bytes& b : r.radio) air.emplace_back(from, std::move(b));
  };
  for (int epoch = 0; epoch < epochs; ++epoch) {
    for (int k = 0; k < s.robots.count; ++k) {
      robot::TickInput tick{.epoch = epoch, .estimate = sim::ClampToEnvironment(s, w.truth[k] + w.errors[k].error()), .rho = w.rho[k]};
      if (epoch > 0) tick.scan = sensor.Simulate(w.truth[k], targets.positions(), w.measurement_rng);
      take(k, team.ports[k].Tick(tick));
      // Robot k's first messages go out before the next robot ticks: an order no round imposes.
      if (!air.empty()) {
        const auto [from, bytes] = air.front();
        air.pop_front();
        for (int j = 0; j < s.robots.count; ++j) {
          if (j != from) take(j, team.ports[j].Receive(bytes));
        }
      }
    }
    const auto drain = [&] {
      while (!air.empty()) {
        const auto [from, bytes] = std::move(air.front());
        air.pop_front();
        for (int j = 0; j < s.robots.count; ++j) {
          if (j != from) take(j, team.ports[j].Receive(bytes));
        }
      }
    };
    drain();
    // Every beacon is in: the beacon timers end collection.
    for (int k = 0; k < s.robots.count; ++k) take(k, team.ports[k].Timer(epoch, 0));
    drain();
    for (int k = 0; k < s.robots.count; ++k) {
      w.truth[k] = sim::ClampToEnvironment(s, w.truth[k] + team.ports[k].agent().last_output().command.velocity * s.time_step);
      w.errors[k].Step(w.localization_rng);
    }
    targets.Step(w.target_rng);
  }
  return team;
}

std::vector<std::pair<std::string, network::TraceFile>> ReadAll(const std::string& directory) {
  std::vector<std::pair<std::string, network::TraceFile>> files;
  for (const auto& entry : std::filesystem::directory_iterator(directory)) {
    files.emplace_back(entry.path().string(), network::ParseTrace(Slurp(entry.path().string())));
  }
  return files;
}

network::TraceFile Merged(const std::string& directory) { return sim::MergeRecordings(sim::GroupRecordings(ReadAll(directory))); }

// The recording of a team replays in the virtual network bit for bit, parts rotated or not;
// the merged order keeps every robot's own order. The files are read while the recorders are
// still open: every line is on disk without a close (a killed node loses nothing written).
TEST(FlightRecorder, RecordedTeamReplaysBitForBit) {
  const RecordedTeam team = Record("replay", 3, {.part_bytes = 16 << 10, .max_bytes = 64 << 20});
  std::int64_t events = 0;
  int parts = 0;
  for (const auto& r : team.recorders) {
    events += r->events();
    parts += r->parts();
    EXPECT_FALSE(r->truncated());
    EXPECT_FALSE(r->failed());
  }
  EXPECT_GT(parts, 4) << "16 KiB parts must rotate";
  const network::TraceFile merged = Merged(team.directory);
  ASSERT_EQ(static_cast<std::int64_t>(merged.entries.size()), events);
  EXPECT_EQ(merged.header["recorded_run"]["unmerged_events"], 0);
  std::vector<int> epochs(4, -1);
  for (std::size_t k = 0; k < merged.entries.size(); ++k) {
    if (merged.recorded[k].epoch_end) epochs[merged.entries[k].to] = merged.recorded[k].epoch_end->epoch;
  }
  EXPECT_EQ(epochs, std::vector<int>(4, 2)) << "every robot recorded the end of its epoch 2";
  const sim::RecordedReplay replay = sim::ReplayRecording(merged);
  ASSERT_FALSE(replay.divergence) << replay.divergence->what << ": " << replay.divergence->recorded << " / " << replay.divergence->replayed;
  EXPECT_EQ(replay.steps, events);
  EXPECT_EQ(replay.in_flight, 0);
  EXPECT_FALSE(replay.deadlock);
  // The text form parses back to the same trace.
  const network::TraceFile again = network::ParseTrace(sim::FormatRecordedTrace(merged));
  EXPECT_EQ(again.entries, merged.entries);
  EXPECT_EQ(again.recorded, merged.recorded);
}

// One byte of a received message or of a sent one changed in the recording: the replay names
// that step and robot.
TEST(FlightRecorder, ChangedByteNamesTheStep) {
  const RecordedTeam team = Record("changed", 2, {});
  const network::TraceFile merged = Merged(team.directory);
  std::size_t received = 0;
  while (merged.entries[received].from < 0 || merged.entries[received].kind != messages::Kind::kCell) ++received;
  network::TraceFile bad = merged;
  bad.recorded[received].bytes.back() ^= 0x01;
  sim::RecordedReplay replay = sim::ReplayRecording(bad);
  ASSERT_TRUE(replay.divergence);
  EXPECT_EQ(replay.divergence->step, static_cast<std::int64_t>(received));
  EXPECT_EQ(replay.divergence->robot, merged.entries[received].to);
  EXPECT_NE(replay.divergence->what.find("received message"), std::string::npos) << replay.divergence->what;

  std::size_t sender = 0;
  while (merged.recorded[sender].sent.empty()) ++sender;
  bad = merged;
  bad.recorded[sender].sent.front()[10] ^= 0x80;
  replay = sim::ReplayRecording(bad);
  ASSERT_TRUE(replay.divergence);
  EXPECT_EQ(replay.divergence->step, static_cast<std::int64_t>(sender));
  EXPECT_EQ(replay.divergence->what, "sent messages");

  std::size_t end = 0;
  while (!merged.recorded[end].epoch_end) ++end;
  bad = merged;
  bad.recorded[end].epoch_end->velocity_x ^= 1;
  replay = sim::ReplayRecording(bad);
  ASSERT_TRUE(replay.divergence);
  EXPECT_EQ(replay.divergence->step, static_cast<std::int64_t>(end));
  EXPECT_EQ(replay.divergence->what, "motion command");
}

// max_bytes bounds the disk: recording stops, what was written still replays (a prefix).
TEST(FlightRecorder, MaxBytesStopsRecordingAndThePrefixReplays) {
  const RecordedTeam team = Record("bounded", 3, {.part_bytes = 8 << 10, .max_bytes = 24 << 10});
  for (int k = 0; k < 4; ++k) {
    EXPECT_TRUE(team.recorders[k]->truncated()) << "robot " << k;
    std::int64_t on_disk = 0;
    for (int part = 0; std::filesystem::exists(RecordPartPath(team.directory, k, part)); ++part) {
      on_disk += static_cast<std::int64_t>(std::filesystem::file_size(RecordPartPath(team.directory, k, part)));
    }
    EXPECT_EQ(on_disk, team.recorders[k]->bytes());
    EXPECT_LE(on_disk, 24 << 10);
  }
  const network::TraceFile merged = Merged(team.directory);
  EXPECT_GT(merged.header["recorded_run"]["unmerged_events"].get<int>(), 0) << "the robots stopped at different points";
  const sim::RecordedReplay replay = sim::ReplayRecording(merged);
  EXPECT_FALSE(replay.divergence);
  EXPECT_GT(replay.steps, 0);
}

// A missing part, a file of another run, or a robot without recording is bad input.
TEST(FlightRecorder, IncompleteRecordingsAreRejected) {
  const RecordedTeam team = Record("incomplete", 2, {.part_bytes = 8 << 10, .max_bytes = 64 << 20});
  std::vector<std::pair<std::string, network::TraceFile>> files = ReadAll(team.directory);
  std::vector<std::pair<std::string, network::TraceFile>> without_part;
  for (const auto& f : files) {
    if (f.first != RecordPartPath(team.directory, 2, 1)) without_part.push_back(f);
  }
  ASSERT_LT(without_part.size(), files.size());
  EXPECT_THROW((void)sim::GroupRecordings(without_part), std::invalid_argument);
  std::vector<std::pair<std::string, network::TraceFile>> without_robot;
  for (const auto& f : files) {
    if (f.second.header["recorded_run"]["robot"] != 3) without_robot.push_back(f);
  }
  EXPECT_THROW((void)sim::GroupRecordings(without_robot), std::invalid_argument);
  EXPECT_THROW(FlightRecorder(team.directory, 0, 4, {}, {.part_bytes = 100, .max_bytes = 1000}), std::invalid_argument);
}

// The printed Alg. 7 (asymmetric exchange sets) on ports: the team falls silent with robots
// waiting; `cuv replay` of the files reproduces exactly those waits; `cuv explore
// --from-trace` finds the deadlock again from a recorded step, shrinks it, and its trace
// replays.
TEST(FlightRecorder, PrintedAlg7DeadlockReplaysAndExplores) {
  const std::string scenario = std::string(CUVTRACK_SOURCE_DIR) + "/scenarios/deadlock_sequential_paper.json";
  const nlohmann::json document = network::ParseStrictJson(network::ReadTextFile(scenario));
  const std::string directory = (std::filesystem::temp_directory_path() / "cuvtrack_recorder_alg7").string();
  std::filesystem::remove_all(directory);
  std::vector<std::unique_ptr<agent::Agent>> agents = sim::MakeTeamAgents(document);
  const int n = static_cast<int>(agents.size());
  std::vector<AgentPort> ports;
  std::vector<std::unique_ptr<FlightRecorder>> recorders;
  ports.reserve(agents.size());
  for (int k = 0; k < n; ++k) {
    ports.emplace_back(std::move(agents[static_cast<std::size_t>(k)]), n);
    recorders.push_back(std::make_unique<FlightRecorder>(directory, k, n, document, RecorderLimits{}));
    ports.back().set_observer(recorders.back().get());
  }
  std::deque<std::pair<int, Bytes>> air;
  for (int k = n - 1; k >= 0; --k) {  // started in an order no harness round uses
    for (Bytes& b : ports[k].Start().radio) air.emplace_back(k, std::move(b));
  }
  while (!air.empty()) {
    const auto [from, bytes] = std::move(air.front());
    air.pop_front();
    for (int j = 0; j < n; ++j) {
      if (j == from) continue;
      for (Bytes& b : ports[j].Receive(bytes).radio) air.emplace_back(j, std::move(b));
    }
  }
  std::string waits;
  for (const AgentPort& p : ports) {
    for (const agent::Wait& w : p.base_agent().waiting_for()) {
      waits += std::to_string(p.base_agent().id()) + " waits for " + std::string(messages::KindName(w.kind)) + " from " + std::to_string(w.peer) + ", ";
    }
  }
  ASSERT_FALSE(waits.empty()) << "the printed Alg. 7 must deadlock";
  waits.resize(waits.size() - 2);
  recorders.clear();  // closes the files

  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(directory)) files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  std::ostringstream out, err;
  cli::ReplayCommandOptions replay{.trace_path = files[0], .more_paths = {files.begin() + 1, files.end()},
                                   .merge_out = directory + "/team.jsonl.out", .json = true};
  ASSERT_EQ(cli::RunReplay(replay, out, err), cli::kExitOk) << out.str() << err.str();
  const nlohmann::json doc = nlohmann::json::parse(out.str());
  EXPECT_TRUE(doc["identical"]);
  const std::string outcome = doc["outcome"];
  EXPECT_EQ(outcome.rfind("deadlock: ", 0), 0U) << outcome;
  EXPECT_NE(outcome.find("(" + waits + ")"), std::string::npos) << outcome << " vs " << waits;

  const std::int64_t steps = doc["steps"];
  cli::ExploreCommandOptions explore;
  explore.strategy = "random";
  explore.schedules = 5;
  explore.from_trace = {directory + "/team.jsonl.out"};
  explore.from_step = steps / 2;
  explore.trace_out = directory + "/found";
  explore.json = true;
  std::ostringstream found, found_err;
  ASSERT_EQ(cli::RunExplore(explore, found, found_err), cli::kExitFailure) << found.str() << found_err.str();
  const nlohmann::json report = nlohmann::json::parse(found.str());
  ASSERT_FALSE(report["deadlocks"].empty());
  const std::string trace = report["deadlocks"][0]["trace"];
  std::ostringstream again, again_err;
  EXPECT_EQ(cli::RunReplay({.trace_path = trace, .more_paths = {}, .merge_out = "", .json = false}, again, again_err), cli::kExitOk)
      << again.str() << again_err.str();
  EXPECT_NE(again.str().find("identical"), std::string::npos) << again.str();

  // Part of a team, or a scenario and a recording at once, is bad input (exit 2, one line).
  std::ostringstream part, part_err;
  EXPECT_EQ(cli::RunReplay({.trace_path = files[0], .more_paths = {files[1]}, .merge_out = "", .json = false}, part, part_err), cli::kExitBadInput);
  EXPECT_NE(part_err.str().find("no recording given"), std::string::npos) << part_err.str();
  cli::ExploreCommandOptions both = explore;
  both.scenario_path = scenario;
  std::ostringstream both_out, both_err;
  EXPECT_EQ(cli::RunExplore(both, both_out, both_err), cli::kExitBadInput);

  explore.from_step = steps + 1;
  std::ostringstream bad, bad_err;
  EXPECT_EQ(cli::RunExplore(explore, bad, bad_err), cli::kExitBadInput);
  EXPECT_NE(bad_err.str().find("--from-step"), std::string::npos) << bad_err.str();
  std::filesystem::remove_all(directory);
}

}  // namespace
}  // namespace cuvtrack::tb3
