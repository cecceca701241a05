// The flight recorder on the robot's side (tb3_robot_test, also under qemu on aarch64): what a
// node writes, its parts and its bound. That the recording replays bit for bit in the virtual
// network is flight_recorder_test.cpp's (it needs the harness).
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "turtlebot3/flight_recorder.h"
#include "turtlebot3/robot_bridge.h"

namespace cuvtrack::tb3 {
namespace {

const std::string kTeamFile = std::string(CUVTRACK_TB3_TEST_DATA) + "/hardware_4x4_team.json";
constexpr std::array<double, 4> kFacingX = {0.0, 0.0, 0.0, 1.0};
constexpr std::array<double, 4> kCovariance = {0.001, 0.0, 0.0, 0.001};

std::vector<std::string> Lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// Robot 0 alone for `epochs` epochs, recorded into a fresh `directory`; returns its status line.
std::string RecordAlone(const std::string& directory, int epochs, std::int64_t part_bytes, std::int64_t max_bytes) {
  std::filesystem::remove_all(directory);
  BridgeSettings s;
  s.config = kTeamFile;
  s.record = RecordSettings{.directory = directory, .part_bytes = part_bytes, .max_bytes = max_bytes};
  const std::unique_ptr<RobotBridge> bridge = MakeRobotBridge(s);
  for (int k = 0; k < epochs; ++k) {
    const double t = 1.0 + k;
    EXPECT_TRUE(bridge->OnPose(t, 1.0, 1.0, kFacingX, kCovariance));
    static_cast<void>(bridge->OnTimer(t));
    static_cast<void>(bridge->OnTimer(t + 0.1));
  }
  return bridge->RecordStatus();
}

TEST(FlightRecorderOnTheRobot, WritesEveryEventWithTheTeamFileInEachHeader) {
  const std::string dir = (std::filesystem::temp_directory_path() / "cuvtrack_recorder_robot_parts").string();
  const std::string status = RecordAlone(dir, 30, 4096, 1 << 20);
  EXPECT_NE(status.find("truncated 0 failed 0"), std::string::npos) << status;
  const nlohmann::json team = nlohmann::json::parse(Lines(kTeamFile).at(0));
  int parts = 0;
  std::size_t events = 0;
  for (; std::filesystem::exists(RecordPartPath(dir, 0, parts)); ++parts) {
    const std::vector<std::string> lines = Lines(RecordPartPath(dir, 0, parts));
    ASSERT_GE(lines.size(), 2U) << "part " << parts;
    const nlohmann::json header = nlohmann::json::parse(lines[0]);
    EXPECT_EQ(header["cuv_trace"], 2);
    EXPECT_EQ(header["recorded_run"]["robot"], 0);
    EXPECT_EQ(header["recorded_run"]["team"], 4);
    EXPECT_EQ(header["recorded_run"]["part"], parts);
    EXPECT_EQ(header["recorded_run"]["first_index"], events);
    EXPECT_EQ(header["scenario"], team) << "a replay builds its robots from the header's team file";
    EXPECT_LE(std::filesystem::file_size(RecordPartPath(dir, 0, parts)), 4096U);
    for (std::size_t k = 1; k < lines.size(); ++k) {
      const nlohmann::json entry = nlohmann::json::parse(lines[k]);
      EXPECT_EQ(entry["index"], k - 1);
      EXPECT_TRUE(entry["bytes"].is_string() && entry["sent"].is_array());
    }
    events += lines.size() - 1;
  }
  EXPECT_GE(parts, 2) << "30 epochs do not fit one 4 KiB part";
  EXPECT_NE(status.find("events " + std::to_string(events) + " "), std::string::npos) << status;
  std::filesystem::remove_all(dir);
}

TEST(FlightRecorderOnTheRobot, StopsAtItsBoundAndSaysSo) {
  const std::string dir = (std::filesystem::temp_directory_path() / "cuvtrack_recorder_robot_bound").string();
  const std::string status = RecordAlone(dir, 60, 4096, 8192);
  EXPECT_NE(status.find("truncated 1"), std::string::npos) << status;
  std::uintmax_t total = 0;
  for (int k = 0; std::filesystem::exists(RecordPartPath(dir, 0, k)); ++k) total += std::filesystem::file_size(RecordPartPath(dir, 0, k));
  EXPECT_LE(total, 8192U);
  EXPECT_GT(total, 4096U);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cuvtrack::tb3
