#include "turtlebot3/robot_bridge.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "harness/sim/sim_scenario.h"
#include "turtlebot3/agent_port.h"
#include "turtlebot3/epoch_log.h"
#include "turtlebot3/marker_detection.h"
#include "turtlebot3/ros_mapping.h"
#include "turtlebot3/team_setup.h"

namespace cuvtrack::tb3 {
namespace {

struct PoseReading {
  double stamp = 0.0;
  geometry::Vec2 position = geometry::Vec2::Zero();
  double heading = 0.0;
  double rho = 0.0;
};

struct ScanReading {
  double stamp = -1.0;
  std::vector<phd::Measurement> markers;  // sensor frame
};

LidarParams LidarByName(const std::string& name) {
  if (name == "lds01") return Lds01();
  if (name == "lds02") return Lds02();
  throw std::invalid_argument("lidar must be lds01 or lds02, not \"" + name + "\"");
}

std::vector<BridgePoint> Points(const std::vector<geometry::Vec2>& points) {
  std::vector<BridgePoint> out;
  for (const geometry::Vec2& p : points) out.push_back({p.x(), p.y()});
  return out;
}

}  // namespace

struct RobotBridge::Impl {
  Impl(const sim::SimScenario& s, int id, const std::string& lidar_name, const std::string& log_path)
      : time_step(s.time_step), confidence(s.robots.confidence_c), lidar(LidarByName(lidar_name)),
        port(MakeRobotAgent(s, id), s.robots.count), clock(s.time_step) {
    if (!log_path.empty()) {
      log.open(log_path, std::ios::trunc);
      if (!log) throw std::runtime_error("cannot write " + log_path);
    }
  }

  BridgeOutput Take(const AgentPort::Result& r) {
    BridgeOutput out;
    out.radio = r.radio;
    if (r.epoch_finished) out.finished = Finish();
    return out;
  }

  EpochPublication Finish() {
    const robot::RobotAgent& agent = port.agent();
    const robot::EpochOutput& o = agent.last_output();
    EpochPublication p;
    p.epoch = o.epoch;
    const Twist2 twist = TrackDisplacement(o.command.velocity * time_step, heading, time_step, UnicycleLimits{});
    p.linear = twist.linear;
    p.angular = twist.angular;
    p.cell = Points(o.owned_cell);
    p.targets = Points(agent.EstimatedTargets());
    p.status = "epoch " + std::to_string(o.epoch) + (o.certified ? " certified" : " NOT-certified") + " targets " +
               std::to_string(p.targets.size()) + " mode " + std::to_string(static_cast<int>(o.command.mode)) + " | " + Counters();
    if (log.is_open()) {
      record.certified = o.certified;
      record.ids.clear();
      record.weights.clear();
      if (const agent::PhdAgent* phd = agent.phd()) {
        record.ids = phd->particle_ids();
        record.weights = phd->particle_weights();
      }
      log << FormatEpochRecord(record) << '\n';
      log.flush();
    }
    return p;
  }

  [[nodiscard]] std::string Counters() const {
    std::ostringstream s;
    s << "counters robot " << port.agent().id() << " epochs " << port.agent().epoch() + 1 << " decode_errors " << port.decode_errors()
      << " bad_ticks " << port.bad_ticks() << " encode_errors " << port.encode_errors() << " agent_errors " << port.agent_errors() << " skipped_ticks " << skipped_ticks
      << " bad_poses " << bad_poses << " rejected_messages " << port.agent().rejected_messages() << " received " << port.received();
    return s.str();
  }

  double time_step;
  double confidence;
  LidarParams lidar;
  AgentPort port;
  TickClock clock;
  std::optional<PoseReading> pose;
  ScanReading scan;
  double used_scan_stamp = -1.0;
  double heading = 0.0;  // of the pose of the current epoch
  EpochRecord record;
  std::int64_t skipped_ticks = 0;
  std::int64_t bad_poses = 0;
  std::ofstream log;
};

RobotBridge::RobotBridge(const std::string& scenario_path, int id, const std::string& lidar, const std::string& log_path)
    : impl_(std::make_unique<Impl>(sim::ReadSimScenario(scenario_path), id, lidar, log_path)) {}

RobotBridge::~RobotBridge() = default;

int RobotBridge::id() const { return impl_->port.agent().id(); }
int RobotBridge::team_size() const { return impl_->port.team_size(); }
double RobotBridge::time_step() const { return impl_->time_step; }

bool RobotBridge::OnPose(double stamp, double x, double y, const std::array<double, 4>& q, const std::array<double, 4>& c) {
  const std::optional<double> rho = RhoFromCovariance(c[0], c[1], c[2], c[3], impl_->confidence);
  const double heading = YawFromQuaternion(q[0], q[1], q[2], q[3]);
  if (!rho || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(heading) || !std::isfinite(stamp)) {
    ++impl_->bad_poses;
    return false;
  }
  impl_->pose = PoseReading{stamp, geometry::Vec2(x, y), heading, *rho};
  return true;
}

void RobotBridge::OnScan(double stamp, double angle_min, double angle_increment, const std::vector<float>& ranges,
                         const std::vector<float>& intensities) {
  const ScanView view{angle_min, angle_increment, ranges, intensities};
  impl_->scan = ScanReading{stamp, DetectMarkers(view, impl_->lidar)};
}

BridgeOutput RobotBridge::OnRadio(const std::vector<std::uint8_t>& bytes) {
  const std::int64_t errors = impl_->port.decode_errors();
  BridgeOutput out = impl_->Take(impl_->port.Receive(bytes));
  out.decode_error = impl_->port.decode_errors() > errors;
  return out;
}

BridgeOutput RobotBridge::OnTimer(double now) {
  Impl& m = *impl_;
  if (!m.clock.Due(now)) return {};
  if (!m.port.ready_for_tick() || !m.pose) {
    ++m.skipped_ticks;
    return {};
  }
  const int epoch = m.port.agent().epoch() + 1;
  m.record = EpochRecord{.robot = id(), .epoch = epoch, .tick_time = now, .pose_stamp = m.pose->stamp, .scan_stamp = -1.0,
                         .estimate = m.pose->position, .rho = m.pose->rho};
  // A scan is used once, from epoch 1 on (the filter's first step).
  if (epoch >= 1 && m.scan.stamp > m.used_scan_stamp) {
    m.record.scan = ToWorldBearings(m.scan.markers, m.pose->heading);
    m.record.scan_stamp = m.scan.stamp;
    m.used_scan_stamp = m.scan.stamp;
  }
  m.heading = m.pose->heading;
  const std::int64_t bad = m.port.bad_ticks();
  BridgeOutput out = m.Take(m.port.Tick({.epoch = epoch, .estimate = m.record.estimate, .rho = m.record.rho, .scan = m.record.scan}));
  out.rejected_tick = m.port.bad_ticks() > bad;
  return out;
}

std::string RobotBridge::Counters() const { return impl_->Counters(); }
std::int64_t RobotBridge::decode_errors() const { return impl_->port.decode_errors(); }

void RobotBridge::WriteCounters() {
  if (impl_->log.is_open()) impl_->log << Counters() << std::endl;
}

}  // namespace cuvtrack::tb3
