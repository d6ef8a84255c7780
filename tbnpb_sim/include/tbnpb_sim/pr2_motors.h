// What a PR2's pr2_ethercat offers of its run-stop, for pr2_sim's ~motors: the services
// pr2_ethercat/halt_motors and pr2_ethercat/reset_motors (std_srvs/Empty) and the latched
// pr2_ethercat/motors_halted (std_msgs/Bool, again every second). The robot's, not the
// simulator's: its calls are not counted (behind the robot interface remapped to /pr2_ethercat/).
#pragma once

#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <std_srvs/Empty.h>

#include <atomic>
#include <functional>
#include <utility>
#include <vector>

namespace tbnpb_sim {

class Pr2Motors {
 public:
  // `on_halt` stops the arm where it is (a spinner thread, once on each halt).
  Pr2Motors(ros::NodeHandle nh, std::function<void()> on_halt) : on_halt_(std::move(on_halt)) {
    halted_pub_ = nh.advertise<std_msgs::Bool>("pr2_ethercat/motors_halted", 1, true);
    srvs_.push_back(nh.advertiseService("pr2_ethercat/halt_motors", &Pr2Motors::halt, this));
    srvs_.push_back(nh.advertiseService("pr2_ethercat/reset_motors", &Pr2Motors::reset, this));
    publish();
    timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { publish(); });
  }

  // Halted: the arm takes no command until reset.
  bool halted() const { return halted_.load(); }

 private:
  void publish() {
    std_msgs::Bool b;
    b.data = halted_;
    halted_pub_.publish(b);
  }

  bool halt(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
    if (!halted_.exchange(true)) {
      on_halt_();
      ROS_WARN(
          "pr2_sim: the motors are halted: the arm holds where it is and takes no command until "
          "pr2_ethercat/reset_motors");
    }
    publish();
    return true;
  }

  bool reset(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
    if (halted_.exchange(false)) ROS_INFO("pr2_sim: the motors are reset");
    publish();
    return true;
  }

  std::function<void()> on_halt_;
  std::atomic<bool> halted_{false};
  ros::Publisher halted_pub_;
  std::vector<ros::ServiceServer> srvs_;
  ros::WallTimer timer_;
};

}  // namespace tbnpb_sim
