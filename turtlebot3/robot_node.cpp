/// @file
/// cuvtrack_node: one TurtleBot3's robot::RobotAgent on ROS 1 (C++17: see robot_bridge.h). It
/// copies message fields into RobotBridge and its outputs into messages; nothing else. Built a
/// second time as cuvtrack_protocol_node (CUVTRACK_PROTOCOL_NODE), which runs a protocol
/// scenario's agent instead (protocol_bridge.h) and is the only one of the two that links the
/// harness.
///
/// In namespace <ns> (/tb3_<id>): subscribes amcl_pose (PoseWithCovarianceStamped) and scan
/// (LaserScan with intensities); publishes cmd_vel (Twist, at ~cmd_rate: RobotBridge::CommandAt,
/// zero on shutdown), cuvtrack/command (TwistStamped: each epoch's arc once, stamped with its
/// tick, for a simulator in lockstep), cuvtrack/cell (PolygonStamped, map),
/// cuvtrack/targets (PoseArray, map), cuvtrack/status (String) and cuvtrack/epoch (Int32,
/// latched: −1 once its radio reaches the whole team, then the last finished epoch). The radio is
/// ~radio_out and ~radio_in (UInt8MultiArray of wire bytes; both /cuvtrack/radio by default, one
/// topic the team shares; a relay, e.g. the simulator's, splits them). Private parameters (a YAML per robot, see
/// turtlebot3/config/): ~team (the team file, `cuv team`; cuvtrack_protocol_node: ~scenario),
/// ~robot_id, ~lidar (lds01 | lds02), ~log (file for the checker), ~cmd_rate (20 Hz), ~deadline_fraction (0.8 of
/// Δt), ~epoch_origin (t₀ in s, default Δt), ~max_pose_age (s, default Δt / 2),
/// ~scan_offset_x, ~scan_offset_y (the LiDAR in base_footprint: −0.032, 0 m, the Burger's), and the
/// flight recorder (flight_recorder.h): ~record (true), ~record_dir (the directory of the
/// parts; default $ROS_HOME/cuvtrack_records, ROS_HOME defaulting to ~/.ros),
/// ~record_part_bytes (8 MiB), ~record_max_bytes (64 MiB).

#include <csignal>
#include <cstdlib>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <geometry_msgs/PolygonStamped.h>
#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/Twist.h>
#include <geometry_msgs/TwistStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/Int32.h>
#include <std_msgs/String.h>
#include <std_msgs/UInt8MultiArray.h>

#include "turtlebot3/robot_bridge.h"
#ifdef CUVTRACK_PROTOCOL_NODE
#include "turtlebot3/protocol_bridge.h"
#endif

namespace cuvtrack::tb3 {
namespace {

constexpr int kRadioQueue = 100000;  // a dropped protocol message would stall the team

// Where the radio's bytes go and come from: one shared topic, or a relay's two.
struct RadioTopics {
  std::string out = "/cuvtrack/radio";
  std::string in = "/cuvtrack/radio";
};

class RobotNode {
 public:
  RobotNode(ros::NodeHandle& nh, RobotBridge& bridge, const RadioTopics& radio, double cmd_rate)
      : bridge_(bridge), shared_radio_(radio.out == radio.in) {
    const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
    radio_pub_ = nh.advertise<std_msgs::UInt8MultiArray>(radio.out, kRadioQueue);
    radio_sub_ = nh.subscribe(radio.in, kRadioQueue, &RobotNode::OnRadio, this, hints);
    pose_sub_ = nh.subscribe("amcl_pose", 10, &RobotNode::OnPose, this, hints);
    scan_sub_ = nh.subscribe("scan", 10, &RobotNode::OnScan, this, hints);
    cmd_pub_ = nh.advertise<geometry_msgs::Twist>("cmd_vel", 10);
    command_pub_ = nh.advertise<geometry_msgs::TwistStamped>("cuvtrack/command", 10);
    cell_pub_ = nh.advertise<geometry_msgs::PolygonStamped>("cuvtrack/cell", 10);
    targets_pub_ = nh.advertise<geometry_msgs::PoseArray>("cuvtrack/targets", 10);
    status_pub_ = nh.advertise<std_msgs::String>("cuvtrack/status", 10);
    epoch_pub_ = nh.advertise<std_msgs::Int32>("cuvtrack/epoch", 1, /*latch=*/true);
    ready_timer_ = nh.createWallTimer(ros::WallDuration(0.02), &RobotNode::OnReadyCheck, this);
    tick_timer_ = nh.createTimer(ros::Duration(bridge_.time_step() / 10.0), &RobotNode::OnTimer, this);
    cmd_timer_ = nh.createTimer(ros::Duration(1.0 / cmd_rate), &RobotNode::OnCommandTimer, this);
  }

  RobotNode(const RobotNode&) = delete;
  RobotNode& operator=(const RobotNode&) = delete;

  // A base must not drive on after its node is gone: the last command is a stop.
  void Stop() {
    cmd_timer_.stop();
    tick_timer_.stop();
    cmd_pub_.publish(geometry_msgs::Twist());
  }

 private:
  void OnReadyCheck(const ros::WallTimerEvent&) {
    // One shared topic reaches the team when every robot subscribed; a relay when it listens
    // and talks to this robot.
    const bool reaches = shared_radio_ ? radio_pub_.getNumSubscribers() >= static_cast<std::uint32_t>(bridge_.team_size())
                                       : radio_pub_.getNumSubscribers() >= 1 && radio_sub_.getNumPublishers() >= 1;
    if (ready_ || !reaches) return;
    ready_ = true;
    ready_timer_.stop();
    PublishEpoch(-1);
    ROS_INFO("cuvtrack_node %d: the radio reaches the team of %d", bridge_.id(), bridge_.team_size());
  }

  void OnPose(const geometry_msgs::PoseWithCovarianceStamped& msg) {
    const auto& p = msg.pose.pose;
    const auto& c = msg.pose.covariance;
    if (!bridge_.OnPose(msg.header.stamp.toSec(), p.position.x, p.position.y, {p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w},
                        {c[0], c[1], c[6], c[7]})) {
      ROS_WARN_THROTTLE(5.0, "cuvtrack_node %d: ignored a pose with non-finite values or covariance", bridge_.id());
    }
  }

  void OnScan(const sensor_msgs::LaserScan& msg) {
    bridge_.OnScan(msg.header.stamp.toSec(), msg.angle_min, msg.angle_increment, msg.ranges, msg.intensities);
  }

  void OnRadio(const std_msgs::UInt8MultiArray& msg) {
    const BridgeOutput out = bridge_.OnRadio(msg.data);
    if (out.decode_error) {
      ROS_WARN_THROTTLE(5.0, "cuvtrack_node %d: dropped undecodable radio bytes (%lld so far)", bridge_.id(),
                        static_cast<long long>(bridge_.decode_errors()));
    }
    Publish(out);
  }

  void OnTimer(const ros::TimerEvent&) {
    if (!ready_) return;
    const BridgeOutput out = bridge_.OnTimer(ros::Time::now().toSec());
    if (out.rejected_tick) ROS_WARN("cuvtrack_node %d: the agent rejected its tick (estimate outside E?)", bridge_.id());
    Publish(out);
  }

  void OnCommandTimer(const ros::TimerEvent&) {
    if (!ready_) return;
    const BridgeTwist t = bridge_.CommandAt(ros::Time::now().toSec());
    geometry_msgs::Twist cmd;
    cmd.linear.x = t.linear;
    cmd.angular.z = t.angular;
    cmd_pub_.publish(cmd);
  }

  void Publish(const BridgeOutput& out) {
    for (const std::vector<std::uint8_t>& b : out.radio) {
      std_msgs::UInt8MultiArray msg;
      msg.data = b;
      radio_pub_.publish(msg);
    }
    if (!out.finished) return;
    const EpochPublication& e = *out.finished;
    geometry_msgs::Twist cmd;
    cmd.linear.x = e.linear;
    cmd.angular.z = e.angular;
    cmd_pub_.publish(cmd);
    geometry_msgs::TwistStamped command;
    command.header.stamp = ros::Time(e.tick_time);
    command.twist = cmd;
    command_pub_.publish(command);
    geometry_msgs::PolygonStamped cell;
    cell.header.stamp = ros::Time::now();
    cell.header.frame_id = "map";
    for (const BridgePoint& v : e.cell) {
      geometry_msgs::Point32 p;
      p.x = static_cast<float>(v.x);
      p.y = static_cast<float>(v.y);
      cell.polygon.points.push_back(p);
    }
    cell_pub_.publish(cell);
    geometry_msgs::PoseArray targets;
    targets.header = cell.header;
    for (const BridgePoint& t : e.targets) {
      geometry_msgs::Pose pose;
      pose.position.x = t.x;
      pose.position.y = t.y;
      pose.orientation.w = 1.0;
      targets.poses.push_back(pose);
    }
    targets_pub_.publish(targets);
    std_msgs::String status;
    status.data = e.status;
    status_pub_.publish(status);
    PublishEpoch(e.epoch);
  }

  void PublishEpoch(int epoch) {
    std_msgs::Int32 msg;
    msg.data = epoch;
    epoch_pub_.publish(msg);
  }

  RobotBridge& bridge_;
  bool shared_radio_;
  bool ready_ = false;
  ros::Publisher radio_pub_, cmd_pub_, command_pub_, cell_pub_, targets_pub_, status_pub_, epoch_pub_;
  ros::Subscriber radio_sub_, pose_sub_, scan_sub_;
  ros::WallTimer ready_timer_;
  ros::Timer tick_timer_, cmd_timer_;
};

// $ROS_HOME/cuvtrack_records, ROS_HOME defaulting to ~/.ros as for ROS's own logs.
std::string DefaultRecordDirectory() {
  if (const char* home = std::getenv("ROS_HOME")) return std::string(home) + "/cuvtrack_records";
  if (const char* home = std::getenv("HOME")) return std::string(home) + "/.ros/cuvtrack_records";
  return "cuvtrack_records";
}

RecordSettings ReadRecordSettings(ros::NodeHandle& pnh) {
  RecordSettings settings;
  bool record = true;
  int part_bytes = static_cast<int>(settings.part_bytes);
  int max_bytes = static_cast<int>(settings.max_bytes);
  pnh.param<bool>("record", record, true);
  pnh.param<std::string>("record_dir", settings.directory, DefaultRecordDirectory());
  pnh.param<int>("record_part_bytes", part_bytes, part_bytes);
  pnh.param<int>("record_max_bytes", max_bytes, max_bytes);
  settings.part_bytes = part_bytes;
  settings.max_bytes = max_bytes;
  if (!record) settings.directory.clear();
  return settings;
}

std::optional<double> OptionalDouble(ros::NodeHandle& pnh, const char* name) {
  double value = 0.0;
  if (pnh.getParam(name, value)) return value;
  return std::nullopt;
}

BridgeSettings ReadSettings(ros::NodeHandle& pnh) {
  BridgeSettings s;
#ifdef CUVTRACK_PROTOCOL_NODE
  pnh.param<std::string>("scenario", s.config, "");
#else
  pnh.param<std::string>("team", s.config, "");
#endif
  pnh.param<int>("robot_id", s.id, 0);
  pnh.param<std::string>("lidar", s.lidar, "lds01");
  pnh.param<std::string>("log", s.log, "");
  pnh.param<double>("deadline_fraction", s.deadline_fraction, s.deadline_fraction);
  s.epoch_origin = OptionalDouble(pnh, "epoch_origin");
  pnh.param<double>("scan_offset_x", s.scan_offset_x, s.scan_offset_x);
  pnh.param<double>("scan_offset_y", s.scan_offset_y, s.scan_offset_y);
  s.max_pose_age = OptionalDouble(pnh, "max_pose_age");
  s.record = ReadRecordSettings(pnh);
  return s;
}

RadioTopics ReadRadioTopics(ros::NodeHandle& pnh) {
  RadioTopics radio;
  pnh.param<std::string>("radio_out", radio.out, radio.out);
  pnh.param<std::string>("radio_in", radio.in, radio.in);
  return radio;
}

double ReadCommandRate(ros::NodeHandle& pnh) {
  double rate = 20.0;
  pnh.param<double>("cmd_rate", rate, rate);
  if (!(rate > 0.0 && rate <= 1000.0)) throw std::invalid_argument("~cmd_rate must lie in (0, 1000] Hz");
  return rate;
}

volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }

}  // namespace
}  // namespace cuvtrack::tb3

int main(int argc, char** argv) {
  // SIGINT and SIGTERM end the spin here, not in ROS, so that the stop command still goes out.
  ros::init(argc, argv, "cuvtrack_node", ros::init_options::NoSigintHandler);
  std::signal(SIGINT, cuvtrack::tb3::OnSignal);
  std::signal(SIGTERM, cuvtrack::tb3::OnSignal);
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try {
    const cuvtrack::tb3::BridgeSettings settings = cuvtrack::tb3::ReadSettings(pnh);
    const double cmd_rate = cuvtrack::tb3::ReadCommandRate(pnh);
#ifdef CUVTRACK_PROTOCOL_NODE
    const std::unique_ptr<cuvtrack::tb3::RobotBridge> bridge = cuvtrack::tb3::MakeProtocolBridge(settings);
#else
    const std::unique_ptr<cuvtrack::tb3::RobotBridge> bridge = cuvtrack::tb3::MakeRobotBridge(settings);
#endif
    {
      cuvtrack::tb3::RobotNode node(nh, *bridge, cuvtrack::tb3::ReadRadioTopics(pnh), cmd_rate);
      ros::AsyncSpinner spinner(1);  // one thread: callbacks stay serial, as with ros::spin
      spinner.start();
      while (cuvtrack::tb3::g_stop == 0 && ros::ok()) ros::WallDuration(0.01).sleep();
      spinner.stop();
      node.Stop();
      ros::WallDuration(0.1).sleep();  // let the stop reach the base
    }
    bridge->WriteCounters();
    ROS_INFO("%s", bridge->Counters().c_str());
    ROS_INFO("%s", bridge->RecordStatus().c_str());
  } catch (const std::exception& e) {
    ROS_FATAL("cuvtrack_node: %s", e.what());
    return 2;
  }
  return 0;
}
