// Lock-step simulation, the graph's side: a node that consumes an input of the simulator
// acknowledges each message once it has processed it, so that simulated time does not run on
// while the node is behind (tbnpb_msgs/LockStepAck, tbnpb_common/lock_step_gate.h for the simulator's side).
//
//   tbnpb_common::LockStepAcker ack_(nh, "joint_states");          // in the node's constructor
//   void onJointState(const sensor_msgs::JointState::ConstPtr& m) {
//     tbnpb_common::LockStepAcker::Scope done(ack_, m->header.stamp);  // acknowledges on every return
//     ...
//   }
//
// It publishes only while /tbnpb/lock_step is true when the node starts; otherwise ack() does nothing.
#ifndef TBNPB_COMMON_LOCK_STEP_H
#define TBNPB_COMMON_LOCK_STEP_H

#include <string>
#include <utility>
#include <vector>

#include <ros/ros.h>

#include "tbnpb_msgs/LockStepAck.h"

namespace tbnpb_common {

class LockStepAcker {
 public:
  LockStepAcker() = default;
  // `node`: the name the simulator reports a late node by (a nodelet passes getName(); empty:
  // this process's node name).
  LockStepAcker(ros::NodeHandle nh, const std::string& input, const std::string& node = std::string()) {
    bool on = false;
    nh.param("/tbnpb/lock_step", on, false);
    if (!on) return;
    pub_ = nh.advertise<tbnpb_msgs::LockStepAck>("/lock_step/ack", 100);
    msg_.node = node.empty() ? ros::this_node::getName() : node;
    msg_.input = input;
  }

  bool enabled() const { return static_cast<bool>(pub_); }

  void ack(const ros::Time& stamp, std::vector<std::string> passed_on = {}) {
    if (!pub_) return;
    tbnpb_msgs::LockStepAck m = msg_;
    m.stamp = stamp;
    m.passed_on = std::move(passed_on);
    pub_.publish(m);
  }

  // Acknowledges `stamp` when it goes out of scope, on every path out of a callback; what the
  // callback passed on is added with passOn(); handOver() leaves the acknowledgement to someone
  // else (the end then acknowledges nothing).
  class Scope {
   public:
    Scope(LockStepAcker& acker, const ros::Time& stamp) : acker_(acker), stamp_(stamp) {}
    ~Scope() {
      if (!handed_over_) acker_.ack(stamp_, std::move(passed_on_));
    }
    void passOn(const std::string& input) { passed_on_.push_back(input); }
    void handOver() { handed_over_ = true; }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    LockStepAcker& acker_;
    ros::Time stamp_;
    std::vector<std::string> passed_on_;
    bool handed_over_ = false;
  };

 private:
  ros::Publisher pub_;
  tbnpb_msgs::LockStepAck msg_;
};

}  // namespace tbnpb_common

#endif  // TBNPB_COMMON_LOCK_STEP_H
