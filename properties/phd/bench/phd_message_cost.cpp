/// @file
/// Message cost of the distributed PHD filter (Sec. 4.5's claim): messages and wire bytes per
/// robot per epoch as the team grows from 10 to 100 robots at constant density (180 m² per
/// robot, as 20 robots on the paper's 60 m × 60 m field; one target per robot; 1 m grid;
/// R = 6 m; ρ ∈ [0.1, 0.5] m; robots move up to 2 m per epoch). Lockstep schedule, 3 epochs,
/// every run checked against the centralized filter. Prints one row per team size; exit code 1
/// if any run violates a property or deadlocks.
///
/// Usage: phd_message_cost [sizes...]   (default 10 20 40 60 80 100)

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <vector>

#include "harness/network/deadlock.h"
#include "harness/network/phd_model.h"
#include "harness/network/scheduler.h"

namespace {

namespace net = cuvtrack::network;

constexpr int kEpochs = 3;
constexpr double kAreaPerRobot = 60.0 * 60.0 / 20.0;

struct Row {
  int robots = 0;
  double side = 0.0;
  double messages = 0.0;      // per robot per epoch, team mean
  double bytes = 0.0;         // per robot per epoch, team mean
  double max_messages = 0.0;  // per robot per epoch, busiest robot
  double max_bytes = 0.0;
  double seconds = 0.0;
  bool clean = false;
};

// Runs the model to quiescence under lockstep and returns the final world.
net::World RunLockstep(const net::Model& model) {
  net::World world = model.initial;
  net::LockstepPolicy lockstep;
  std::vector<net::ChannelKey> enabled;
  while (!world.Quiescent()) {
    world.Enabled(&enabled);
    (void)world.Apply(net::Step{lockstep.Choose(world, enabled), net::Action::kDeliver});
  }
  return world;
}

Row Measure(int robots) {
  net::PhdGeneratorOptions o;
  o.robots = robots;
  o.epochs = kEpochs;
  o.targets = robots;
  o.seed = 2024;
  o.width = o.height = std::round(std::sqrt(kAreaPerRobot * robots));
  o.sensor_range = 6.0;
  o.rho_min = 0.1;
  o.rho_max = 0.5;
  o.robot_step = 2.0;
  const auto start = std::chrono::steady_clock::now();
  const net::Model model = net::BuildPhdModel(net::GeneratePhdScenario(o));
  const net::World world = RunLockstep(model);
  Row row;
  row.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  row.robots = robots;
  row.side = o.width;
  row.clean = !net::FindDeadlock(world) && model.check(world).empty();
  for (const auto& a : world.agents()) {
    const auto& traffic = dynamic_cast<const cuvtrack::agent::PhdAgent&>(*a).traffic();
    const double m = static_cast<double>(traffic.messages) / kEpochs;
    const double b = static_cast<double>(traffic.bytes) / kEpochs;
    row.messages += m / robots;
    row.bytes += b / robots;
    row.max_messages = std::max(row.max_messages, m);
    row.max_bytes = std::max(row.max_bytes, b);
  }
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes = {10, 20, 40, 60, 80, 100};
  if (argc > 1) {
    sizes.clear();
    for (int k = 1; k < argc; ++k) sizes.push_back(std::atoi(argv[k]));
  }
  bool clean = true;
  std::cout << "robots  side_m  msgs/robot/epoch  max  bytes/robot/epoch  max  run_s  matches_oracle\n";
  for (const int n : sizes) {
    const Row r = Measure(n);
    clean = clean && r.clean;
    std::cout << std::fixed << std::setprecision(0) << std::setw(6) << r.robots << std::setw(8) << r.side << std::setprecision(1) << std::setw(18)
              << r.messages << std::setw(5) << r.max_messages << std::setw(19) << r.bytes << std::setw(7) << r.max_bytes
              << std::setprecision(2) << std::setw(7) << r.seconds << "  " << (r.clean ? "yes" : "NO") << '\n'
              << std::defaultfloat;
  }
  return clean ? 0 : 1;
}
