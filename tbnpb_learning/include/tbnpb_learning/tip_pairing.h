// How the learning node pairs a measured tool tip with the command that produced it (no ROS).
//
// Two sources of u:
//  - joint states (`~command_source: joint_states`): the joint state measured nearest in time to
//    the tip, within the tolerance on either side;
//  - commands (`~command_source: command`, trajectory_msgs/JointTrajectory): the command in
//    effect when the tip was seen, i.e. the one due last before the tip's stamp, counting
//    commands due up to the tolerance after it (the arm is almost there). A command stays in
//    effect until the next one, however old it is.
// Before pairing, a tip must be newer than the last one paired and at most `max_tip_age` old.
// Times are seconds on one clock (ROS time: simulated with /use_sim_time).
#pragma once

#include <cstdint>
#include <deque>
#include <string>

#include "tbnpb_learning/types.h"

namespace tbnpb {

enum class CommandSource { kJointStates, kCommand };

// "joint_states" or "command"; throws std::invalid_argument with the accepted names otherwise.
CommandSource commandSourceFromName(const std::string& name);
const char* commandSourceName(CommandSource source);

class TipPairing {
 public:
  // Why a tip was refused (kNone: paired).
  enum class Refusal { kNone, kNotNewer, kStale, kUnpaired };

  struct Result {
    Refusal refusal = Refusal::kNone;
    std::string why;  // a sentence when refused
    VectorD u;        // the paired command when not refused
    double dt = 0;    // tip stamp - command stamp [s]
    bool ok() const { return refusal == Refusal::kNone; }
  };

  // Throws std::invalid_argument unless tolerance > 0 and max_tip_age > 0 (both finite).
  TipPairing(CommandSource source, double tolerance, double max_tip_age);

  // A command in effect from `stamp` (a joint state measured then, or a command due then).
  // Commands are kept for 10 s after the newest (at least the last two) and at most 2000.
  void addCommand(double stamp, const VectorD& u);

  // Pairs a tip stamped `stamp`, received at `now`. Does not change the state: call accept()
  // once the tip has been used (later tips must then be newer).
  Result pair(double stamp, double now) const;
  void accept(double stamp) {
    last_tip_ = stamp;
    has_tip_ = true;
  }

  // Forgets the commands and the last tip (the counters stay).
  void clear();

  CommandSource source() const { return source_; }
  double tolerance() const { return tolerance_; }
  double maxTipAge() const { return max_tip_age_; }
  size_t commands() const { return commands_.size(); }
  bool hasCommand() const { return !commands_.empty(); }
  // The newest command added (empty before the first) and its stamp.
  const VectorD& lastCommand() const { return last_u_; }
  double lastCommandStamp() const { return last_command_stamp_; }
  bool hasTip() const { return has_tip_; }
  double lastTipStamp() const { return last_tip_; }

 private:
  struct Timed {
    double stamp;
    VectorD u;
  };

  CommandSource source_;
  double tolerance_, max_tip_age_;
  std::deque<Timed> commands_;
  VectorD last_u_;
  double last_command_stamp_ = 0;
  double last_tip_ = 0;
  bool has_tip_ = false;
};

}  // namespace tbnpb
