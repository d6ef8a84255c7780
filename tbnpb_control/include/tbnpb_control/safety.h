// What keeps the tool-tip controller's commands safe on a real arm, without ROS: the trajectory's
// duration from the joints' and the tip's speed limits, the tool tip's workspace (a box and
// keep-out spheres), the trust region around the model's training postures, the count of failed
// goals in a row, and whether the inputs are fresh enough to move the arm.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "tbnpb_core/model.h"

namespace tbnpb_control {

using tbnpb::MatrixD;
using tbnpb::VectorD;

// ---- the trajectory's duration ----

struct TimingLimits {
  double min_duration = 2.0;  // [s] never shorter (~trajectory_duration)
  // [rad/s] per joint: the largest speed allowed (the URDF's velocity limit times
  // ~max_joint_speed_fraction); empty for none, an entry <= 0 or not finite: none on that joint
  VectorD joint_speed;
  double tip_speed = 0.25;  // [m/s] the estimated tool tip's largest mean speed; <= 0: none
};

struct Timing {
  double duration = 0;        // [s] the largest of the three below
  double joint_duration = 0;  // [s] what the joints' speed limits need
  double tip_duration = 0;    // [s] what the tip's speed limit needs
  double tip_travel = 0;      // [m] the estimated tip's path length it was computed from
  // "minimum", "joint speed" or "tip speed": which one set the duration
  const char* limited_by = "minimum";
};

// The duration of a move by `delta` (the joints' displacement, shortest angles for continuous
// joints) whose estimated tip travels `tip_travel` [m]. Throws std::invalid_argument when the
// sizes differ or a value is not finite.
Timing trajectoryTiming(const VectorD& delta, double tip_travel, const TimingLimits& limits);

// The estimated tip h(u, p) at `segments` + 1 evenly spaced postures along the straight joint
// path from `from` to `from + delta` (columns, 3 x (segments + 1); one batched forward pass).
MatrixD tipPath(const tbnpb::TbnpbModel& model, const VectorD& p, const VectorD& from, const VectorD& delta,
                int segments);
// The length of such a path [m] (the sum of its segments).
double pathLength(const MatrixD& path);

// ---- the tool tip's workspace ----

struct KeepOut {
  std::string name;                                  // what it protects, for messages ("head")
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // in the frame of the points checked
  double radius = 0;                                 // [m]
};

struct Workspace {
  Eigen::Vector3d min = Eigen::Vector3d::Constant(-1e9), max = Eigen::Vector3d::Constant(1e9);  // the box [m]
  std::vector<KeepOut> keep_out;

  // Empty when the box is a box (min < max on every axis, finite) and every radius >= 0; else why.
  std::string validate() const;
  // Empty when `x` is inside the box and outside every keep-out sphere; else a sentence that
  // names `what` ("the target", "the planned tip"), the point and the box or sphere it violates.
  std::string violation(const Eigen::Vector3d& x, const std::string& what) const;
};

// ---- the trust region around the training postures ----

// Per joint [mean - k std - margin, mean + k std + margin] of the model's training commands (the
// model file's input normalisation: mean and standard deviation of each joint of u).
struct TrustRegion {
  VectorD lower, upper;  // [rad]; empty: no trust region

  // Throws std::invalid_argument unless k > 0 and margin >= 0 (finite).
  static TrustRegion fromModel(const tbnpb::TbnpbModel& model, double k, double margin);
  // Empty when every joint of u is inside (or the region is empty); else which joint, by how much.
  std::string violation(const VectorD& u, const std::vector<std::string>& joint_names) const;
};

// ---- failed goals in a row ----

// Counts executed goals in a row whose arm did not do what it was told; once `max` of them
// failed it trips, and refuses goals until reset() or a success.
class FailureGuard {
 public:
  explicit FailureGuard(int max = 5);  // throws std::invalid_argument unless max >= 1
  void success() { consecutive_ = 0; }
  void failure() { ++consecutive_; }
  void reset() { consecutive_ = 0; }
  bool tripped() const { return consecutive_ >= max_; }
  int consecutive() const { return consecutive_; }
  int max() const { return max_; }

 private:
  int max_;
  int consecutive_ = 0;
};

// ---- the inputs a move needs ----

struct InputState {
  double joint_state_age = -1;     // [s, wall clock] of the last joint state; < 0: never
  double grasping_state_age = -1;  // [s, wall clock] of the last grasping state; < 0: never
  bool motors_halted = false;      // the robot's motors are halted (a run-stop)
};

struct InputLimits {
  double joint_state_timeout = 0.5;     // [s] older joint states are stale; <= 0: not checked
  double grasping_state_timeout = 0.0;  // [s] older grasping states are stale; <= 0: not checked
};

// Empty when the arm may move; else why not: motors halted, the joint states stale (or none),
// the grasping state stale (checked only when one has ever been received and `needs_p`).
std::string inputFault(const InputState& in, const InputLimits& limits, bool needs_p);

}  // namespace tbnpb_control
