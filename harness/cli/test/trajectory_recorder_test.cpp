#include "harness/cli/trajectory_recorder.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace cuvtrack::cli {
namespace {

sim::SimScenario Scenario(double duration) {
  sim::SimScenario s;
  s.width = 10.0;
  s.height = 10.0;
  s.duration = duration;
  s.time_step = 1.0;
  s.robots.count = 2;
  return s;
}

sim::Frame FrameAt(int step) {
  sim::Frame f;
  f.time = step;
  for (int id = 0; id < 2; ++id) {
    sim::RobotFrame r;
    r.id = id;
    r.truth = sim::Vec2(step, id);
    r.estimate = r.truth;
    f.robots.push_back(r);
  }
  return f;
}

std::filesystem::path Fresh(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("cuvtrack_trajectory_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir / "trajectory.csv";
}

std::size_t LineCount(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::size_t lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  return lines;
}

TEST(TrajectoryRecorder, ShortRunsPlotEveryStepAndWriteEveryRow) {
  const sim::SimScenario s = Scenario(9.0);  // 10 frames of 2 robots
  const auto csv = Fresh("short");
  TrajectoryRecorder recorder(s, csv, 20);
  for (int k = 0; k <= 9; ++k) recorder.Add(FrameAt(k));
  EXPECT_FALSE(std::filesystem::exists(csv)) << "trajectory.csv appears only complete";
  recorder.Commit();
  EXPECT_EQ(recorder.stride(), 1);
  EXPECT_EQ(LineCount(csv), 1u + 20u);
  const plot::TrajectoryPlot plot = recorder.Plot();
  ASSERT_EQ(plot.robots.size(), 2u);
  EXPECT_EQ(plot.robots[1].points.size(), 10u);
}

TEST(TrajectoryRecorder, LongRunsPlotEveryKthStepAndEndWhereTheRobotEnded) {
  const sim::SimScenario s = Scenario(100.0);  // 101 frames of 2 robots, 30 plotted robot-steps at most
  const auto csv = Fresh("long");
  TrajectoryRecorder recorder(s, csv, 30);
  for (int k = 0; k <= 100; ++k) recorder.Add(FrameAt(k));
  recorder.Commit();
  EXPECT_EQ(recorder.stride(), 7);  // ⌈202 / 30⌉
  EXPECT_EQ(LineCount(csv), 1u + 202u) << "every row is written, whatever the plot keeps";
  const plot::TrajectoryPlot plot = recorder.Plot();
  const std::vector<sim::Vec2>& path = plot.robots[0].points;
  ASSERT_EQ(path.size(), 16u);  // steps 0, 7, …, 98, then 100
  EXPECT_EQ(path[1], sim::Vec2(7, 0));
  EXPECT_EQ(path.back(), sim::Vec2(100, 0));
  EXPECT_LE(static_cast<long long>(path.size() * plot.robots.size()), 30 + 2);
}

TEST(TrajectoryRecorder, AnUncommittedRunLeavesNoTrajectory) {
  const sim::SimScenario s = Scenario(9.0);
  const auto csv = Fresh("abandoned");
  {
    TrajectoryRecorder recorder(s, csv);
    recorder.Add(FrameAt(0));
  }
  EXPECT_TRUE(std::filesystem::is_empty(csv.parent_path()));
  EXPECT_THROW(TrajectoryRecorder(s, csv, 0), std::invalid_argument);
}

}  // namespace
}  // namespace cuvtrack::cli
