#pragma once
/// @file
/// The trajectory of a `cuv run`, streamed: trajectory.csv goes to disk as the run goes, and
/// the plot keeps a bounded number of points, so memory does not grow with the duration.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "harness/io/output_file.h"
#include "harness/plot/plots.h"
#include "harness/sim/trial.h"
#include "harness/sim/sim_scenario.h"

namespace cuvtrack::cli {

/// Most robot-steps the trajectory plot holds by default (16 bytes each).
inline constexpr long long kMaxPlottedRobotSteps = 2'000'000;

/// `x` with 17 significant digits, so that it reads back as the same double.
[[nodiscard]] std::string RoundTripNumber(double x);

/// Records the frames of one run (sim::TrialOptions::on_frame):
/// - trajectory.csv, one row per robot and step (t,id,x,y,x_hat,y_hat,rho,goal_x,goal_y,mode),
///   written in pieces of about 1 MiB through an io::StreamingOutputFile, complete on Commit;
/// - the true path of every robot for the plot: with F frames of n robots, every k-th frame
///   where k = ⌈F·n / max_plotted_robot_steps⌉ (every frame when it fits), and the last frame
///   always, so a path ends where its robot ended.
class TrajectoryRecorder {
 public:
  /// Opens the temporary of `csv_path`. Throws io::OutputError; std::invalid_argument for
  /// max_plotted_robot_steps < 1.
  TrajectoryRecorder(const sim::SimScenario& scenario, const std::filesystem::path& csv_path,
                     long long max_plotted_robot_steps = kMaxPlottedRobotSteps);

  /// Records the next frame. Throws io::OutputError when a piece cannot be written.
  void Add(const sim::Frame& frame);
  /// Writes the rest of trajectory.csv and renames it into place. Throws io::OutputError.
  void Commit();
  /// The paths recorded so far, with the scenario's environment, goals and last targets.
  [[nodiscard]] plot::TrajectoryPlot Plot() const;
  /// Frames between two plotted ones (k above).
  [[nodiscard]] long long stride() const { return stride_; }

 private:
  const sim::SimScenario* scenario_;
  io::StreamingOutputFile csv_;
  std::string rows_;
  long long stride_ = 1;
  long long frame_index_ = 0;
  bool last_plotted_ = true;
  std::vector<std::vector<sim::Vec2>> paths_;
  std::vector<std::pair<int, sim::Vec2>> last_truths_;
  std::vector<sim::Vec2> last_targets_;
};

}  // namespace cuvtrack::cli
