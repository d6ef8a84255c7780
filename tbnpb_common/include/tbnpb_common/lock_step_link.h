// The simulator nodes' side of lock step over ROS (pr2_sim, musashi_sim): the gate
// (tbnpb_common/lock_step_gate.h) fed by the graph's acknowledgements on /lock_step/ack, its parameters,
// and the waits, which name the nodes given up on in a warning.
//
// Parameters  /tbnpb/lock_step (bool, false), ~lock_step_timeout [s, wall] (2), ~lock_step_start_paused (false)
#pragma once

#include <diagnostic_updater/DiagnosticStatusWrapper.h>
#include <ros/ros.h>
#include <tbnpb_msgs/LockStepAck.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "tbnpb_common/lock_step_gate.h"

namespace tbnpb_common {

class LockStepLink {
 public:
  // Null unless /tbnpb/lock_step is true; also null, with a warning, without simulated time.
  // `takes`: the inputs the graph passes on to the simulator itself (it acknowledges them with
  // ack() when it has applied them: its commands, the pushes).
  static std::unique_ptr<LockStepLink> fromParams(ros::NodeHandle nh, ros::NodeHandle pnh, bool sim_time,
                                                  const std::vector<std::string>& takes);

  LockStepLink(ros::NodeHandle nh, double timeout, bool start_paused, const std::vector<std::string>& takes);

  // The simulator published `input` stamped `stamp`.
  void published(const std::string& input, const ros::Time& stamp) { gate_.published(input, stamp.toSec()); }
  // The simulator itself has applied `input` stamped `stamp`.
  void ack(const std::string& input, const ros::Time& stamp) { gate_.ack(name_, input, stamp.toSec()); }
  // Blocks until the graph has processed the last `input` (and what it passed on from it); the
  // nodes given up on after the timeout are named in a warning and counted.
  void wait(const std::string& input);
  // The simulation restarted at time 0.
  void reset() { gate_.reset(); }

  bool startPaused() const { return start_paused_; }
  double timeout() const { return gate_.timeout(); }
  uint64_t timeouts() const { return timeouts_.load(); }  // nodes given up on, so far
  // Paused: true every 0.2 s of wall time, when the state it stands at is to go out again for
  // the nodes starting up.
  bool republishDue();

 private:
  void onAck(const tbnpb_msgs::LockStepAck::ConstPtr& msg);

  LockStepGate gate_;
  std::string name_;
  bool start_paused_;
  std::atomic<uint64_t> timeouts_{0};
  std::chrono::steady_clock::time_point republished_;
  ros::Subscriber sub_;
};

// The simulation diagnostics' lock-step part (their thread only; `link` null: not in lock step):
// a WARN summary, true, when nodes were given up on since the last report (`reported`: the count
// then, updated); the values "lock step" and "lock-step time-outs".
bool lockStepWarning(const LockStepLink* link, uint64_t& reported, diagnostic_updater::DiagnosticStatusWrapper& s);
void addLockStepValues(const LockStepLink* link, diagnostic_updater::DiagnosticStatusWrapper& s);

}  // namespace tbnpb_common
