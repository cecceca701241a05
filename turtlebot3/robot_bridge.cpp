#include "turtlebot3/robot_bridge.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "turtlebot3/agent_port.h"
#include "turtlebot3/bridge_agent.h"
#include "turtlebot3/epoch_log.h"
#include "turtlebot3/flight_recorder.h"
#include "turtlebot3/marker_detection.h"
#include "turtlebot3/ros_mapping.h"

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
  Impl(BridgeAgent member, const BridgeSettings& settings)
      : time_step(member.time_step), confidence(member.confidence), max_speed(member.max_speed),
        deadline_fraction(settings.deadline_fraction), max_pose_age(settings.max_pose_age.value_or(member.time_step / 2.0)),
        scan_offset(settings.scan_offset_x, settings.scan_offset_y), lidar(LidarByName(settings.lidar)),
        port(std::move(member.agent), member.team_size), clock(member.time_step, settings.epoch_origin.value_or(member.time_step)) {
    if (!(deadline_fraction > 0.0 && deadline_fraction <= 1.0)) throw std::invalid_argument("deadline_fraction must lie in (0, 1]");
    if (!(max_pose_age >= 0.0)) throw std::invalid_argument("max_pose_age must be >= 0");
    if (!scan_offset.allFinite() || scan_offset.norm() > 1.0) throw std::invalid_argument("scan_offset must be finite and within 1 m");
    if (!settings.log.empty()) {
      log.open(settings.log, std::ios::trunc);
      if (!log) throw std::runtime_error("cannot write " + settings.log);
    }
    const RecordSettings& record = settings.record;
    if (!record.directory.empty()) {
      recorder = std::make_unique<FlightRecorder>(record.directory, port.base_agent().id(), port.team_size(), member.document,
                                                  RecorderLimits{.part_bytes = record.part_bytes, .max_bytes = record.max_bytes});
      port.set_observer(recorder.get());
    }
  }

  BridgeOutput Take(const AgentPort::Result& r) {
    BridgeOutput out;
    out.radio = r.radio;
    if (r.epoch_finished) out.finished = Finish();
    return out;
  }

  // The beacon timer comes early once every other robot of the team was heard: there is
  // nobody left to wait for (on a team's one network, the common case).
  void CloseCollectionIfTeamHeard(BridgeOutput* out) {
    const robot::RobotAgent* a = port.robot_agent();
    if (a == nullptr || timer_round >= 0 || !a->collecting_beacons()) return;
    if (a->beacons_heard() + 1 < static_cast<std::size_t>(port.team_size())) return;
    timer_round = 0;
    BridgeOutput more = Take(port.Timer(a->epoch(), 0));
    out->radio.insert(out->radio.end(), more.radio.begin(), more.radio.end());
    if (more.finished) out->finished = more.finished;
  }

  EpochPublication Finish() {
    const robot::RobotAgent& agent = port.agent();
    const robot::EpochOutput& o = agent.last_output();
    EpochPublication p;
    p.epoch = o.epoch;
    const Twist2 twist = TrackDisplacement(o.command.velocity * time_step, heading, time_step, UnicycleLimits{});
    p.linear = twist.linear;
    p.angular = twist.angular;
    p.tick_time = record.tick_time;
    command = twist;
    command_time = record.tick_time;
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
    const robot::RobotAgent* agent = port.robot_agent();
    std::ostringstream s;
    s << "counters robot " << port.base_agent().id() << " epochs " << (agent != nullptr ? agent->epoch() + 1 : 0) << " decode_errors "
      << port.decode_errors() << " bad_ticks " << port.bad_ticks() << " encode_errors " << port.encode_errors() << " agent_errors "
      << port.agent_errors() << " skipped_ticks " << skipped_ticks << " bad_poses " << bad_poses << " rejected_messages "
      << (agent != nullptr ? agent->rejected_messages() : 0) << " received " << port.received() << " timer_rounds "
      << (agent != nullptr ? agent->timer_rounds() : 0) << " pulls " << (agent != nullptr ? agent->pulls_sent() : 0) << " resent "
      << (agent != nullptr ? agent->resent_messages() : 0) << " deadlines " << deadlines << " degraded "
      << (agent != nullptr ? agent->degraded_epochs() : 0) << " rejoins " << (agent != nullptr ? agent->rejoins() : 0)
      << " past_epoch_messages " << port.past_epoch_messages() << " stale_poses " << stale_poses;
    return s.str();
  }

  double time_step;
  double confidence;
  double max_speed;
  double deadline_fraction;
  double max_pose_age;
  geometry::Vec2 scan_offset;
  LidarParams lidar;
  AgentPort port;
  EpochClock clock;
  std::optional<PoseReading> pose;
  ScanReading scan;
  double used_scan_stamp = -1.0;
  double heading = 0.0;  // of the pose of the current epoch
  EpochRecord record;
  int ticked_epoch = -1;   // the last epoch the clock ticked
  int skipped_epoch = -1;  // the last epoch counted in skipped_ticks
  std::int64_t skipped_ticks = 0;
  std::int64_t bad_poses = 0;
  std::int64_t stale_poses = 0;
  std::int64_t deadlines = 0;
  int timer_round = -1;  // the last timer round of the current epoch (0: the beacon timer)
  bool deadline_fired = false;
  Twist2 command;             // the last finished epoch's arc
  double command_time = -1.0; // the tick time of its epoch (−1: none yet)
  std::ofstream log;
  std::unique_ptr<FlightRecorder> recorder;  // destroyed before the port it observes
};

RobotBridge::RobotBridge(std::unique_ptr<BridgeAgent> agent, const BridgeSettings& settings) {
  if (!agent || !agent->agent) throw std::invalid_argument("RobotBridge: no agent");
  impl_ = std::make_unique<Impl>(std::move(*agent), settings);
}

RobotBridge::~RobotBridge() = default;

int RobotBridge::id() const { return impl_->port.base_agent().id(); }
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
  impl_->CloseCollectionIfTeamHeard(&out);
  return out;
}

BridgeOutput RobotBridge::OnTimer(double now) {
  Impl& m = *impl_;
  if (m.port.robot_agent() == nullptr) return m.Take(m.port.Start());
  const int due = m.clock.EpochAt(now);
  if (due > m.ticked_epoch) {
    // The agent ends an unfinished epoch degraded before it takes the next one.
    if (m.pose) return TickAt(now, due);
    if (due != m.skipped_epoch) ++m.skipped_ticks;
    m.skipped_epoch = due;
  }
  return DeadlineOrRetransmit(now);
}

BridgeOutput RobotBridge::DeadlineOrRetransmit(double now) {
  // As the harness's timers: round k at (k + 1) Δt / kTimerRoundsPerEpoch after the tick,
  // while the epoch lasts and before its deadline. Round 0 ends beacon collection; later
  // rounds make a stalled epoch pull again what it waits for. At the deadline the epoch ends
  // degraded with what arrived.
  Impl& m = *impl_;
  const robot::RobotAgent& a = m.port.agent();
  if (a.epoch() < 0 || a.finished()) return {};
  const double deadline = m.clock.StartOf(a.epoch()) + m.deadline_fraction * m.time_step;
  if (now >= deadline) {
    if (m.deadline_fired) return {};
    m.deadline_fired = true;
    ++m.deadlines;
    return m.Take(m.port.Deadline(a.epoch()));
  }
  const int next = m.timer_round + 1;
  if (next + 1 >= kTimerRoundsPerEpoch) return {};
  if (now < m.record.tick_time + (next + 1) * m.time_step / kTimerRoundsPerEpoch) return {};
  m.timer_round = next;
  return m.Take(m.port.Timer(a.epoch(), next));
}

BridgeOutput RobotBridge::TickAt(double now, int epoch) {
  Impl& m = *impl_;
  // The robot moved at most v_max per second since its pose, so ρ grows by that; a pose older
  // than the bound is not used (no tick: the robot holds, and its cmd_vel runs out).
  const double age = std::max(0.0, now - m.pose->stamp);
  if (age > m.max_pose_age) {
    if (epoch != m.skipped_epoch) ++m.stale_poses;
    m.skipped_epoch = epoch;
    return DeadlineOrRetransmit(now);
  }
  const double rho = m.pose->rho + m.max_speed * age;
  m.ticked_epoch = epoch;
  m.timer_round = -1;
  m.deadline_fired = false;
  m.record = EpochRecord{.robot = id(), .epoch = epoch, .tick_time = now, .pose_stamp = m.pose->stamp, .scan_stamp = -1.0,
                         .estimate = m.pose->position, .rho = rho};
  // A scan is used once, from epoch 1 on (the filter's first step).
  if (epoch >= 1 && m.scan.stamp > m.used_scan_stamp) {
    m.record.scan = ToWorldBearings(FromSensorToBase(m.scan.markers, m.scan_offset), m.pose->heading);
    m.record.scan_stamp = m.scan.stamp;
    m.used_scan_stamp = m.scan.stamp;
  }
  m.heading = m.pose->heading;
  const std::int64_t bad = m.port.bad_ticks();
  BridgeOutput out = m.Take(m.port.Tick({.epoch = epoch, .estimate = m.record.estimate, .rho = m.record.rho, .scan = m.record.scan}));
  out.rejected_tick = m.port.bad_ticks() > bad;
  m.CloseCollectionIfTeamHeard(&out);  // the peers' beacons may have come before the tick
  return out;
}

BridgeTwist RobotBridge::CommandAt(double now) const {
  const Impl& m = *impl_;
  // The arc is planned for one epoch from one pose: past its epoch, or once localization has
  // stopped (the newest pose older than an epoch plus the tick's bound), the robot stops.
  const bool current = m.command_time >= 0.0 && now >= m.command_time && now - m.command_time < m.time_step;
  const bool localized = m.pose && now - m.pose->stamp <= m.time_step + m.max_pose_age;
  if (!current || !localized) return {};
  return {m.command.linear, m.command.angular};
}

std::string RobotBridge::Counters() const { return impl_->Counters(); }
std::int64_t RobotBridge::decode_errors() const { return impl_->port.decode_errors(); }

void RobotBridge::WriteCounters() {
  if (!impl_->log.is_open()) return;
  impl_->log << Counters() << '\n';
  const std::string waits = Waits();
  if (!waits.empty()) impl_->log << waits << '\n';
  impl_->log << RecordStatus() << std::endl;
}

std::string RobotBridge::Waits() const {
  const std::vector<agent::Wait> waits = impl_->port.base_agent().waiting_for();
  if (waits.empty()) return "";
  std::string text = "waits robot " + std::to_string(id()) + ":";
  for (std::size_t k = 0; k < waits.size(); ++k) {
    text += (k == 0 ? " " : ", ") + std::string(messages::KindName(waits[k].kind)) + " from " + std::to_string(waits[k].peer);
  }
  return text;
}

std::string RobotBridge::RecordStatus() const {
  const FlightRecorder* r = impl_->recorder.get();
  if (r == nullptr) return "record off";
  return "record events " + std::to_string(r->events()) + " bytes " + std::to_string(r->bytes()) + " parts " + std::to_string(r->parts()) +
         " truncated " + std::to_string(r->truncated() ? 1 : 0) + " failed " + std::to_string(r->failed() ? 1 : 0);
}

}  // namespace cuvtrack::tb3
