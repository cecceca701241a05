#include "turtlebot3/sim_bridge.h"

#include <cmath>
#include <limits>
#include <map>
#include <fstream>
#include <stdexcept>

#include "core/messages/wire.h"
#include "harness/sim/closed_loop.h"
#include "harness/sim/sim_scenario.h"
#include "harness/sim/world_models.h"
#include "turtlebot3/epoch_log.h"
#include "turtlebot3/marker_detection.h"
#include "turtlebot3/ros_mapping.h"
#include "turtlebot3/scan_render.h"

namespace cuvtrack::tb3 {

using geometry::Vec2;

struct SimBridge::Impl {
  Impl(sim::SimScenario scenario, double duration, const std::string& lidar_name, const std::string& log_path, Vec2 offset)
      : s(std::move(scenario)), scan_offset(offset), world(sim::MakeInitialWorld(s)), targets(s, world.target_rng),
        sensor(s.filter.sensor, s.filter.grid.resolution) {
    if (lidar_name != "lds01" && lidar_name != "lds02") throw std::invalid_argument("lidar must be lds01 or lds02");
    lidar = lidar_name == "lds02" ? Lds02() : Lds01();
    steps = static_cast<int>(std::llround((duration > 0.0 ? duration : s.duration) / s.time_step));
    const Vec2 centre(0.5 * s.width, 0.5 * s.height);
    for (const Vec2& q : world.truth) {
      const Vec2 to_centre = centre - q;
      poses.push_back({q, std::atan2(to_centre.y(), to_centre.x())});
    }
    commands.assign(poses.size(), Twist2{});
    if (!log_path.empty()) {
      log.open(log_path, std::ios::trunc);
      if (!log) throw std::runtime_error("cannot write " + log_path);
    }
  }

  sim::SimScenario s;
  Vec2 scan_offset;
  sim::InitialWorld world;
  sim::TargetTruth targets;
  phd::SensorModel sensor;
  LidarParams lidar;
  int steps = 0;
  std::vector<Pose2> poses;
  std::vector<Twist2> commands;
  std::ofstream log;
  std::map<std::pair<std::uint64_t, int>, std::int64_t> copies;  // (message, receiver) -> copies so far
  std::int64_t relayed = 0;
  std::int64_t lost = 0;
};

SimBridge::SimBridge(const std::string& scenario_path, double duration, const std::string& lidar, const std::string& log_path,
                     double scan_offset_x, double scan_offset_y)
    : impl_(std::make_unique<Impl>(sim::ReadSimScenario(scenario_path), duration, lidar, log_path, Vec2(scan_offset_x, scan_offset_y))) {}

SimBridge::~SimBridge() = default;

int SimBridge::robots() const { return static_cast<int>(impl_->poses.size()); }
int SimBridge::steps() const { return impl_->steps; }
double SimBridge::time_step() const { return impl_->s.time_step; }
double SimBridge::range_min() const { return impl_->lidar.range_min; }
double SimBridge::range_max() const { return impl_->lidar.range_max; }
double SimBridge::angle_increment() const { return 2.0 * std::numbers::pi / beams(); }
std::int64_t SimBridge::relayed() const { return impl_->relayed; }
std::int64_t SimBridge::lost() const { return impl_->lost; }

std::vector<int> SimBridge::RadioReceivers(const std::vector<std::uint8_t>& bytes, double loss, std::uint64_t seed) {
  Impl& m = *impl_;
  const messages::DecodeResult decoded = messages::Decode(bytes);
  std::vector<int> receivers;
  if (!decoded || decoded.message->from < 0 || decoded.message->from >= robots()) return receivers;
  const messages::Message& message = *decoded.message;
  std::uint64_t key = seed;
  for (const std::uint64_t word : {static_cast<std::uint64_t>(message.from), static_cast<std::uint64_t>(message.to),
                                   static_cast<std::uint64_t>(message.kind), static_cast<std::uint64_t>(message.session),
                                   messages::ContentHash(message)}) {
    key = messages::SplitMix64Finalize(key ^ word);
  }
  const double range = m.s.comm_range.value_or(std::numeric_limits<double>::infinity());
  const Vec2 sender = m.poses[static_cast<std::size_t>(message.from)].position;
  for (int k = 0; k < robots(); ++k) {
    if (k == message.from || (message.to != messages::kBroadcastId && message.to != k)) continue;
    if ((m.poses[static_cast<std::size_t>(k)].position - sender).norm() > range) continue;
    const std::int64_t copy = m.copies[{key, k}]++;
    const std::uint64_t draw = messages::SplitMix64Finalize(key ^ messages::SplitMix64Finalize(static_cast<std::uint64_t>(k) * 1000003ULL + copy));
    if (static_cast<double>(draw >> 11) * 0x1.0p-53 < loss) {
      ++m.lost;
      continue;
    }
    ++m.relayed;
    receivers.push_back(k);
  }
  return receivers;
}

void SimBridge::SetCommand(int k, double linear, double angular) {
  const bool finite = std::isfinite(linear) && std::isfinite(angular);
  impl_->commands.at(static_cast<std::size_t>(k)) = finite ? ClampTwist({linear, angular}, UnicycleLimits{}) : Twist2{};
}

void SimBridge::Move(double h) {
  for (std::size_t k = 0; k < impl_->poses.size(); ++k) {
    Pose2& p = impl_->poses[k];
    p = IntegrateUnicycle(p, impl_->commands[k], h);
    p.position = sim::ClampToEnvironment(impl_->s, p.position);
  }
}

void SimBridge::StepWorld() {
  impl_->targets.Step(impl_->world.target_rng);
  for (sim::LocalizationError& e : impl_->world.errors) e.Step(impl_->world.localization_rng);
}

std::vector<SimRobotSensing> SimBridge::Sense(int epoch, double time) {
  Impl& m = *impl_;
  WorldRecord record{epoch, time, {}, m.targets.positions()};
  std::vector<SimRobotSensing> out;
  for (std::size_t k = 0; k < m.poses.size(); ++k) {
    const Vec2 q = m.poses[k].position;
    record.robots.push_back(q);
    SimRobotSensing r;
    r.x = q.x();
    r.y = q.y();
    r.heading = m.poses[k].heading;
    const Vec2 estimate = sim::ClampToEnvironment(m.s, q + m.world.errors[k].error());
    r.estimate_x = estimate.x();
    r.estimate_y = estimate.y();
    const double sigma = m.world.rho[k] / m.s.robots.confidence_c;
    r.variance = sigma * sigma;
    std::vector<Vec2> blobs;
    if (epoch > 0) {
      for (const phd::Measurement& z : m.sensor.Simulate(q, m.targets.positions(), m.world.measurement_rng)) {
        blobs.push_back(q + z.range * Vec2(std::cos(z.bearing), std::sin(z.bearing)));
      }
    }
    const Vec2 sensor = q + Eigen::Rotation2Dd(r.heading) * m.scan_offset;
    RenderedScan scan = RenderScan(sensor, r.heading, m.s.width, m.s.height, blobs, m.lidar, beams());
    r.ranges = std::move(scan.ranges);
    r.intensities = std::move(scan.intensities);
    out.push_back(std::move(r));
  }
  if (m.log.is_open()) m.log << FormatWorldRecord(record) << std::endl;
  return out;
}

}  // namespace cuvtrack::tb3
