#include "harness/cli/trajectory_recorder.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "core/control/coverage_control.h"
#include "harness/sim/world_models.h"

namespace cuvtrack::cli {
namespace {

// trajectory.csv goes to disk in pieces of about this many bytes.
constexpr std::size_t kCsvPieceBytes = 1 << 20;

}  // namespace

std::string RoundTripNumber(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

TrajectoryRecorder::TrajectoryRecorder(const sim::SimScenario& scenario, const std::filesystem::path& csv_path,
                                       long long max_plotted_robot_steps)
    : scenario_(&scenario), csv_(csv_path) {
  if (max_plotted_robot_steps < 1) throw std::invalid_argument("TrajectoryRecorder: max_plotted_robot_steps < 1");
  const long long robot_steps = (sim::StepCount(scenario) + 1LL) * scenario.robots.count;
  stride_ = std::max(1LL, (robot_steps + max_plotted_robot_steps - 1) / max_plotted_robot_steps);
  paths_.resize(static_cast<std::size_t>(scenario.robots.count));
  rows_ = "t,id,x,y,x_hat,y_hat,rho,goal_x,goal_y,mode\n";
}

void TrajectoryRecorder::Add(const sim::Frame& frame) {
  const std::string time = RoundTripNumber(frame.time);
  for (const sim::RobotFrame& robot : frame.robots) {
    rows_ += time + ',' + std::to_string(robot.id) + ',' + RoundTripNumber(robot.truth.x()) + ',' +
             RoundTripNumber(robot.truth.y()) + ',' + RoundTripNumber(robot.estimate.x()) + ',' +
             RoundTripNumber(robot.estimate.y()) + ',' + RoundTripNumber(robot.rho) + ',' + RoundTripNumber(robot.goal.x()) +
             ',' + RoundTripNumber(robot.goal.y()) + ',' + std::string(control::MotionModeName(robot.mode)) + '\n';
  }
  if (rows_.size() >= kCsvPieceBytes) {
    csv_.Write(rows_);
    rows_.clear();
  }
  last_plotted_ = frame_index_ % stride_ == 0;
  last_truths_.clear();
  for (const sim::RobotFrame& robot : frame.robots) {
    if (last_plotted_) paths_.at(static_cast<std::size_t>(robot.id)).push_back(robot.truth);
    last_truths_.emplace_back(robot.id, robot.truth);
  }
  last_targets_ = frame.targets;
  ++frame_index_;
}

void TrajectoryRecorder::Commit() {
  csv_.Write(rows_);
  rows_.clear();
  csv_.Commit();
}

plot::TrajectoryPlot TrajectoryRecorder::Plot() const {
  const sim::SimScenario& s = *scenario_;
  plot::TrajectoryPlot p;
  p.title = (s.name.empty() ? std::string("trial") : s.name) + ": true robot paths (" + std::string(sim::MethodName(s.method)) + ")";
  p.environment = sim::EnvironmentPolygon(s);
  p.robots.resize(paths_.size());
  for (std::size_t k = 0; k < paths_.size(); ++k) {
    p.robots[k].id = static_cast<int>(k);
    if (s.task == sim::Task::kGoals) p.robots[k].goal = s.robots.goals[k];
    p.robots[k].points = paths_[k];
  }
  if (!last_plotted_) {  // a path always ends where its robot ended
    for (const auto& [id, truth] : last_truths_) p.robots[static_cast<std::size_t>(id)].points.push_back(truth);
  }
  // Static targets as single points; moving ones are drawn as their final positions only,
  // since births and departures break the identity of a track.
  if (s.task == sim::Task::kTracking) {
    for (std::size_t k = 0; k < last_targets_.size(); ++k) {
      p.targets.push_back(plot::Track{static_cast<int>(k), {last_targets_[k]}, std::nullopt});
    }
  }
  return p;
}

}  // namespace cuvtrack::cli
