#include "tbnpb_common/lock_step_link.h"

namespace tbnpb_common {

std::unique_ptr<LockStepLink> LockStepLink::fromParams(ros::NodeHandle nh, ros::NodeHandle pnh, bool sim_time,
                                                       const std::vector<std::string>& takes) {
  bool on = false;
  nh.param("/tbnpb/lock_step", on, false);
  if (!on) return nullptr;
  if (!sim_time) {
    ROS_WARN("%s: /tbnpb/lock_step needs /use_sim_time; not in lock step", ros::this_node::getName().c_str());
    return nullptr;
  }
  double timeout = 2.0;
  bool start_paused = false;
  pnh.param("lock_step_timeout", timeout, 2.0);
  pnh.param("lock_step_start_paused", start_paused, false);
  if (!(timeout > 0)) throw std::runtime_error("'~lock_step_timeout' must be > 0 [s]");
  return std::make_unique<LockStepLink>(nh, timeout, start_paused, takes);
}

LockStepLink::LockStepLink(ros::NodeHandle nh, double timeout, bool start_paused, const std::vector<std::string>& takes)
    : gate_(timeout), name_(ros::this_node::getName()), start_paused_(start_paused) {
  for (const auto& input : takes) gate_.ack(name_, input, 0.0);  // known as their taker from the start
  sub_ = nh.subscribe("/lock_step/ack", 100, &LockStepLink::onAck, this, ros::TransportHints().tcpNoDelay());
}

void LockStepLink::onAck(const tbnpb_msgs::LockStepAck::ConstPtr& msg) {
  gate_.ack(msg->node, msg->input, msg->stamp.toSec(), msg->passed_on);
}

void LockStepLink::wait(const std::string& input) {
  const std::vector<std::string> late = gate_.wait(input);
  if (late.empty()) return;
  timeouts_ += late.size();
  std::string names;
  for (const auto& n : late) names += (names.empty() ? "" : ", ") + n;
  ROS_WARN(
      "%s: lock step: no acknowledgement from %s within %.1f s; going on without them until they acknowledge again",
      name_.c_str(), names.c_str(), gate_.timeout());
}

bool LockStepLink::republishDue() {
  const auto now = std::chrono::steady_clock::now();
  if (now - republished_ < std::chrono::milliseconds(200)) return false;
  republished_ = now;
  return true;
}

bool lockStepWarning(const LockStepLink* link, uint64_t& reported, diagnostic_updater::DiagnosticStatusWrapper& s) {
  const uint64_t timeouts = link ? link->timeouts() : 0;
  const uint64_t since = timeouts - reported;
  reported = timeouts;
  if (since == 0) return false;
  s.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "lock step: %llu nodes did not acknowledge in time",
             static_cast<unsigned long long>(since));
  return true;
}

void addLockStepValues(const LockStepLink* link, diagnostic_updater::DiagnosticStatusWrapper& s) {
  s.add("lock step", link != nullptr);
  s.add("lock-step time-outs", link ? link->timeouts() : 0);
}

}  // namespace tbnpb_common
