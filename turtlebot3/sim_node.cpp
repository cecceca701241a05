/// @file
/// cuvtrack_sim_node: the kinematic world of the TurtleBot3 team on ROS 1 (C++17; the world
/// itself is SimBridge, see sim_bridge.h).
///
/// It owns /clock (the nodes run with /use_sim_time). Epoch t's sensor messages are stamped
/// (t + 1) Δt: for every robot /tb3_<i>/amcl_pose, /tb3_<i>/scan and /tb3_<i>/gt_pose. It
/// publishes them just before the clock reaches (t + 1) Δt, then (~lockstep) waits until every
/// robot reported epoch t on cuvtrack/epoch and sent that epoch's cmd_vel, then integrates the
/// unicycles under those commands in ~substeps steps of the next Δt, publishing the clock at
/// each. So the team runs as fast as its protocol allows, on simulated time. It first waits
/// until every robot reported −1 (its radio reaches the team) and every topic between the
/// robots and the world is connected. Private parameters:
/// ~scenario, ~duration (s, default the scenario's), ~substeps (10), ~lidar (lds01 | lds02),
/// ~log (world records for the checker), ~epoch_timeout (wall s, 20), ~lockstep (true),
/// ~real_time_factor (0: as fast as the team goes; r > 0: at most r simulated s per wall s),
/// ~scan_offset_x, ~scan_offset_y (the LiDAR in base_footprint, m: −0.032, 0, the Burger's),
/// ~relay (false: the robots share /cuvtrack/radio; true: they send on /cuvtrack/radio_tx and
/// the simulator delivers each message to /tb3_<i>/cuvtrack/radio_rx of the robots in radio
/// range, losing each copy with probability ~loss, drawn from ~relay_seed: SimBridge::
/// RadioReceivers), ~command_timeout (simulated s, 0.5: a base stops on a cmd_vel older than this, as the
/// Burger's firmware does). In lockstep the world moves each epoch by the arc the robot sent
/// once on cuvtrack/command (stamped with its tick), which the robot's 20 Hz cmd_vel repeats;
/// on the clock (no lockstep) it moves by cmd_vel as it arrives, with the timeout.
/// Exit status 0 when every epoch finished in time.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/Twist.h>
#include <geometry_msgs/TwistStamped.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/Int32.h>
#include <std_msgs/UInt8MultiArray.h>

#include "turtlebot3/sim_bridge.h"

namespace cuvtrack::tb3 {
namespace {

geometry_msgs::Pose ToPose(double x, double y, double heading) {
  geometry_msgs::Pose pose;
  pose.position.x = x;
  pose.position.y = y;
  pose.orientation.z = std::sin(heading / 2.0);
  pose.orientation.w = std::cos(heading / 2.0);
  return pose;
}

struct Options {
  int substeps = 10;
  double epoch_timeout = 20.0;
  bool lockstep = true;
  double real_time_factor = 0.0;  // > 0: at most this many simulated seconds per wall second
  double command_timeout = 0.5;   // s of simulated time
  bool relay = false;
  double loss = 0.0;
  int relay_seed = 1;
};

class SimNode {
 public:
  SimNode(ros::NodeHandle& nh, SimBridge& world, Options options) : world_(world), options_(options) {
    const int n = world_.robots();
    clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
    command_stamp_.assign(n, -1.0);
    command_time_.assign(n, 0.0);
    reported_.assign(n, -2);
    const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
    for (int k = 0; k < n; ++k) {
      const std::string ns = "/tb3_" + std::to_string(k) + "/";
      amcl_pub_.push_back(nh.advertise<geometry_msgs::PoseWithCovarianceStamped>(ns + "amcl_pose", 10));
      scan_pub_.push_back(nh.advertise<sensor_msgs::LaserScan>(ns + "scan", 10));
      gt_pub_.push_back(nh.advertise<geometry_msgs::PoseStamped>(ns + "gt_pose", 10));
      const boost::function<void(const geometry_msgs::Twist::ConstPtr&)> on_cmd = [this, k](const geometry_msgs::Twist::ConstPtr& m) {
        if (options_.lockstep) return;
        world_.SetCommand(k, m->linear.x, m->angular.z);
        command_time_[k] = clock_;
      };
      const boost::function<void(const geometry_msgs::TwistStamped::ConstPtr&)> on_command =
          [this, k](const geometry_msgs::TwistStamped::ConstPtr& m) {
            if (!options_.lockstep) return;
            world_.SetCommand(k, m->twist.linear.x, m->twist.angular.z);
            command_stamp_[k] = std::max(command_stamp_[k], m->header.stamp.toSec());
          };
      const boost::function<void(const std_msgs::Int32::ConstPtr&)> on_epoch = [this, k](const std_msgs::Int32::ConstPtr& m) {
        reported_[k] = std::max(reported_[k], m->data);
      };
      cmd_sub_.push_back(nh.subscribe<geometry_msgs::Twist>(ns + "cmd_vel", 100, on_cmd, ros::VoidConstPtr(), hints));
      command_sub_.push_back(nh.subscribe<geometry_msgs::TwistStamped>(ns + "cuvtrack/command", 100, on_command, ros::VoidConstPtr(), hints));
      epoch_sub_.push_back(nh.subscribe<std_msgs::Int32>(ns + "cuvtrack/epoch", 10, on_epoch, ros::VoidConstPtr(), hints));
      if (options_.relay) radio_pub_.push_back(nh.advertise<std_msgs::UInt8MultiArray>(ns + "cuvtrack/radio_rx", 100000));
    }
    if (options_.relay) radio_sub_ = nh.subscribe("/cuvtrack/radio_tx", 100000, &SimNode::OnRadio, this, hints);
  }

  bool Run() {
    PublishClock(0.0);
    // Every robot is up (its radio reaches the team) and every topic between it and the world
    // is connected: a message published before its subscriber connects is lost.
    const auto connected = [this](int k) {
      return reported_[k] >= -1 && cmd_sub_[k].getNumPublishers() >= 1 && command_sub_[k].getNumPublishers() >= 1 &&
             epoch_sub_[k].getNumPublishers() >= 1 &&
             amcl_pub_[k].getNumSubscribers() >= 1 && scan_pub_[k].getNumSubscribers() >= 1 &&
             clock_pub_.getNumSubscribers() >= static_cast<std::uint32_t>(world_.robots());
    };
    if (!WaitUntil(connected, 60.0)) {
      ROS_ERROR("cuvtrack_sim_node: not every robot node came up");
      return false;
    }
    wall_start_ = ros::WallTime::now();
    const double dt = world_.time_step();
    const double h = dt / options_.substeps;
    int timeouts = 0;
    for (int epoch = 0; epoch <= world_.steps() && ros::ok(); ++epoch) {
      const double start = epoch * dt;
      for (int sub = 1; sub <= options_.substeps; ++sub) {
        if (epoch > 0) {
          if (!options_.lockstep) StopStaleCommands(start + (sub - 1) * h);
          world_.Move(h);
        }
        if (sub < options_.substeps) PublishClock(start + sub * h);
      }
      if (epoch > 0) world_.StepWorld();
      PublishSensors(epoch, start + dt);
      // Let the sensor messages arrive before their tick.
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      PublishClock(start + dt);
      if (options_.lockstep &&
          !WaitUntil([this, start, dt, epoch](int k) { return reported_[k] >= epoch && command_stamp_[k] >= start + dt - 1e-9; },
                     options_.epoch_timeout)) {
        ++timeouts;
        ROS_WARN("cuvtrack_sim_node: epoch %d did not finish within %.1f s wall", epoch, options_.epoch_timeout);
      }
    }
    ROS_INFO("cuvtrack_sim_node: %d epochs simulated, %d lockstep timeouts", world_.steps() + 1, timeouts);
    if (options_.relay) {
      ROS_INFO("cuvtrack_sim_node: relay copies delivered %lld lost %lld", static_cast<long long>(world_.relayed()),
               static_cast<long long>(world_.lost()));
    }
    return timeouts == 0 && ros::ok();
  }

 private:
  void OnRadio(const std_msgs::UInt8MultiArray& msg) {
    for (const int k : world_.RadioReceivers(msg.data, options_.loss, static_cast<std::uint64_t>(options_.relay_seed))) {
      radio_pub_[static_cast<std::size_t>(k)].publish(msg);
    }
  }

  // A base whose last cmd_vel is older than the timeout stops (a crashed or paused robot node
  // sends none).
  void StopStaleCommands(double now) {
    for (int k = 0; k < world_.robots(); ++k) {
      if (now - command_time_[k] > options_.command_timeout + 1e-9) world_.SetCommand(k, 0.0, 0.0);
    }
  }

  template <class Done>
  bool WaitUntil(Done done, double seconds) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
    while (ros::ok() && ros::WallTime::now() < end) {
      ros::spinOnce();
      bool all = true;
      for (int k = 0; k < world_.robots(); ++k) all = all && done(k);
      if (all) return true;
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    return false;
  }

  void PublishSensors(int epoch, double time) {
    const ros::Time stamp(time);
    const std::vector<SimRobotSensing> sensed = world_.Sense(epoch, time);
    for (std::size_t k = 0; k < sensed.size(); ++k) {
      const SimRobotSensing& r = sensed[k];
      const std::string ns = "tb3_" + std::to_string(k);
      geometry_msgs::PoseStamped gt;
      gt.header.stamp = stamp;
      gt.header.frame_id = "map";
      gt.pose = ToPose(r.x, r.y, r.heading);
      gt_pub_[k].publish(gt);
      geometry_msgs::PoseWithCovarianceStamped amcl;
      amcl.header = gt.header;
      amcl.pose.pose = ToPose(r.estimate_x, r.estimate_y, r.heading);
      amcl.pose.covariance[0] = r.variance;
      amcl.pose.covariance[7] = r.variance;
      amcl.pose.covariance[35] = 0.01;
      amcl_pub_[k].publish(amcl);
      sensor_msgs::LaserScan scan;
      scan.header.stamp = stamp;
      scan.header.frame_id = ns + "/base_scan";
      scan.angle_min = 0.0f;
      scan.angle_increment = static_cast<float>(world_.angle_increment());
      scan.angle_max = static_cast<float>((world_.beams() - 1) * world_.angle_increment());
      scan.range_min = static_cast<float>(world_.range_min());
      scan.range_max = static_cast<float>(world_.range_max());
      scan.scan_time = static_cast<float>(world_.time_step());
      scan.ranges = r.ranges;
      scan.intensities = r.intensities;
      scan_pub_[k].publish(scan);
    }
  }

  void PublishClock(double time) {
    if (options_.real_time_factor > 0.0) {
      // Commands and radio messages are handled while the clock waits for the wall.
      const ros::WallTime due = wall_start_ + ros::WallDuration(time / options_.real_time_factor);
      while (ros::ok() && ros::WallTime::now() < due) {
        ros::spinOnce();
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
    }
    ros::spinOnce();
    rosgraph_msgs::Clock c;
    c.clock = ros::Time(time);
    clock_pub_.publish(c);
    clock_ = time;
  }

  SimBridge& world_;
  Options options_;
  ros::WallTime wall_start_;
  std::vector<double> command_stamp_;  // lockstep: the stamp of each robot's last epoch command
  std::vector<double> command_time_;  // the simulated time each robot's last command arrived
  double clock_ = 0.0;
  std::vector<int> reported_;
  ros::Publisher clock_pub_;
  std::vector<ros::Publisher> amcl_pub_, scan_pub_, gt_pub_;
  std::vector<ros::Subscriber> cmd_sub_, command_sub_, epoch_sub_;
  std::vector<ros::Publisher> radio_pub_;  // the relay's, one per robot
  ros::Subscriber radio_sub_;
};

}  // namespace
}  // namespace cuvtrack::tb3

int main(int argc, char** argv) {
  ros::init(argc, argv, "cuvtrack_sim_node");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  std::string scenario, lidar, log;
  double duration = 0.0, scan_offset_x = cuvtrack::tb3::kBurgerScanOffsetX, scan_offset_y = 0.0;
  cuvtrack::tb3::Options options;
  pnh.param<std::string>("scenario", scenario, "");
  pnh.param<double>("duration", duration, 0.0);
  pnh.param<int>("substeps", options.substeps, 10);
  pnh.param<std::string>("lidar", lidar, "lds01");
  pnh.param<std::string>("log", log, "");
  pnh.param<double>("epoch_timeout", options.epoch_timeout, 20.0);
  pnh.param<bool>("lockstep", options.lockstep, true);
  pnh.param<double>("real_time_factor", options.real_time_factor, 0.0);
  pnh.param<double>("command_timeout", options.command_timeout, 0.5);
  pnh.param<bool>("relay", options.relay, false);
  pnh.param<double>("scan_offset_x", scan_offset_x, scan_offset_x);
  pnh.param<double>("scan_offset_y", scan_offset_y, scan_offset_y);
  pnh.param<double>("loss", options.loss, 0.0);
  pnh.param<int>("relay_seed", options.relay_seed, 1);
  try {
    if (options.substeps < 1) throw std::invalid_argument("~substeps must be at least 1");
    if (!(options.loss >= 0.0 && options.loss <= 1.0)) throw std::invalid_argument("~loss must lie in [0, 1]");
    cuvtrack::tb3::SimBridge world(scenario, duration, lidar, log, scan_offset_x, scan_offset_y);
    cuvtrack::tb3::SimNode node(nh, world, options);
    return node.Run() ? 0 : 1;
  } catch (const std::exception& e) {
    ROS_FATAL("cuvtrack_sim_node: %s", e.what());
    return 2;
  }
}
