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
//
// At rest only (setRestWindow, off by default): a camera's driver that stamps a frame on arrival
// (a Kinect's) stamps it some tens of milliseconds after its exposure, so a tip seen while the
// arm moves pairs with a later posture than the one it was seen at. With a rest window w > 0 a
// tip pairs only when every command over [stamp - w, stamp] lies within the rest tolerance of the
// paired one (each joint, the shortest angle on continuous joints where a JointWrap is given):
// the arm stood still over the window, so any latency within it pairs the right posture.
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "tbnpb_core/types.h"

namespace tbnpb {

enum class CommandSource { kJointStates, kCommand };

// Continuous joints (a real PR2's forearm and wrist rolls) are reported unwrapped, any multiple
// of 2 pi away from the angle the model was trained on. JointWrap maps each continuous joint's
// angle into [centre - pi, centre + pi), the centre the model's training mean of that joint (the
// model file's input normalisation), and gives the shortest angular difference; other joints
// pass unchanged. Which joints are continuous comes from the caller (the controller: the URDF,
// through tbnpb_kinematics; the learning node: its ~continuous_joints).
class JointWrap {
 public:
  JointWrap() = default;  // wraps nothing, of any size
  // continuous[j]: joint j is continuous, centre[j] its centre [rad]. Throws std::invalid_argument
  // when the sizes differ or a continuous joint's centre is not finite.
  JointWrap(const std::vector<bool>& continuous, const VectorD& centre);
  // The continuous joints among `names` that are in `continuous_names`, centred on the model's
  // training mean of u (the first names.size() entries of `input_mean`). Throws as above, and
  // when input_mean is shorter than names.
  static JointWrap fromNames(const std::vector<std::string>& names, const std::vector<std::string>& continuous_names,
                             const VectorD& input_mean);

  // `angle` plus a multiple of 2 pi, in [centre - pi, centre + pi).
  static double wrapTo(double angle, double centre);
  // a - b plus a multiple of 2 pi, in [-pi, pi).
  static double shortestDifference(double a, double b);

  bool empty() const { return continuous_.empty(); }
  int size() const { return static_cast<int>(continuous_.size()); }
  bool continuous(int j) const { return j >= 0 && j < size() && continuous_[static_cast<size_t>(j)]; }
  double centre(int j) const { return centre_[j]; }
  // u with its continuous joints wrapped (u unchanged when empty()); throws std::invalid_argument
  // when the size differs from size().
  VectorD wrap(const VectorD& u) const;
  // a - b per joint, the shortest angle on continuous joints.
  VectorD difference(const VectorD& a, const VectorD& b) const;

 private:
  void checkSize(const VectorD& u) const;
  std::vector<bool> continuous_;
  VectorD centre_;
};

// "joint_states" or "command"; throws std::invalid_argument with the accepted names otherwise.
CommandSource commandSourceFromName(const std::string& name);
const char* commandSourceName(CommandSource source);

class TipPairing {
 public:
  // Why a tip was refused (kNone: paired).
  enum class Refusal { kNone, kNotNewer, kStale, kUnpaired, kMoving };

  struct Result {
    Refusal refusal = Refusal::kNone;
    std::string why;  // a sentence when refused
    VectorD u;        // the paired command when not refused
    double dt = 0;    // tip stamp - command stamp [s]
    bool ok() const { return refusal == Refusal::kNone; }
  };

  // Throws std::invalid_argument unless tolerance > 0 and max_tip_age > 0 (both finite).
  TipPairing(CommandSource source, double tolerance, double max_tip_age);

  // Pairs only tips seen with the arm at rest (see above): window [s] >= 0 (0: off), tolerance
  // [rad] > 0, both finite, else std::invalid_argument. `wrap` gives the continuous joints.
  void setRestWindow(double window, double tolerance, const JointWrap& wrap = JointWrap());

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

  // The largest joint difference [rad] of any command over [stamp - window, stamp] from u, or a
  // negative value when the commands kept do not reach back over the whole window.
  double motionOver(double stamp, const VectorD& u) const;
  // The largest per-joint difference |a - b| [rad] (the shortest angle on continuous joints).
  double jointDifference(const VectorD& a, const VectorD& b) const;

  CommandSource source_;
  double tolerance_, max_tip_age_;
  double rest_window_ = 0, rest_tolerance_ = 0;
  JointWrap rest_wrap_;
  std::deque<Timed> commands_;
  VectorD last_u_;
  double last_command_stamp_ = 0;
  double last_tip_ = 0;
  bool has_tip_ = false;
};

}  // namespace tbnpb
