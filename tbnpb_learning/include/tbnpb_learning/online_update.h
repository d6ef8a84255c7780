// The online update of the grasping state p: each measured tip is paired with the joint state (or
// command) in effect when it was seen (TipPairing) and offered to the updater
// (GraspingStateUpdater); the ~update service adds samples and runs updates by request, and
// dynamic_reconfigure (~, cfg/Updater.cfg) changes the updater's settings. Inputs and refusals
// are counted in LearningState for /diagnostics. Each input method takes the lock and returns
// what it passed on, for the node's lock-step acknowledgements.
#pragma once

#include <dynamic_reconfigure/server.h>
#include <geometry_msgs/PointStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <tbnpb_learning/UpdaterConfig.h>
#include <tbnpb_msgs/UpdateGraspingState.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <boost/thread/recursive_mutex.hpp>
#include <memory>
#include <string>
#include <vector>

#include "tbnpb_core/tip_pairing.h"
#include "tbnpb_learning/learning_options.h"
#include "tbnpb_learning/learning_outputs.h"
#include "tbnpb_learning/learning_state.h"

namespace tbnpb {

class OnlineUpdate {
 public:
  // Starts the updater on state.model from p0 and publishes the grasping state, then starts the
  // reconfigure server on `pnh` from the options' updater values.
  OnlineUpdate(ros::NodeHandle pnh, const LearningOptions& options, LearningState& state, LearningOutputs& outputs,
               const VectorD& p0);

  // A joint state (~command_source joint_states): true when an estimate went out.
  bool jointState(const sensor_msgs::JointState& msg);
  // A command (~command_source command): true when an estimate went out. `lock_step`: the graph
  // runs in lock step, where the estimates are throttled by the commands' stamps (/clock may lag).
  bool command(const trajectory_msgs::JointTrajectory& msg, bool lock_step);
  // A measured tip: true when the updater collected it (the grasping state went out).
  bool tip(const geometry_msgs::PointStamped& msg);

  // ~update
  bool update(tbnpb_msgs::UpdateGraspingState::Request& req, tbnpb_msgs::UpdateGraspingState::Response& res);

  const TipPairing& pairing() const { return pairing_; }  // caller holds state.mutex

 private:
  // Why a joint state, command or sample was refused.
  enum class InputError { kNone, kSize, kMissingJoint, kNonFinite };

  // Maps named joint positions onto the model's u; false (and why, and what kind of error)
  // when a joint is missing, the sizes differ or a position is NaN.
  bool commandFromNames(const std::vector<std::string>& names, const std::vector<double>& positions, VectorD& u,
                        std::string& why, InputError* error = nullptr) const;
  // A point in the model frame (tf2 at its stamp); false and why on a tf failure.
  bool toModelFrame(const geometry_msgs::PointStamped& in, VectorD& x, std::string& why) const;
  // The command u of time `stamp` for the pairing, and its estimate (throttled at `now`).
  bool commandVector(const ros::Time& stamp, const VectorD& u, const ros::Time& now);
  void refuseCommand(InputError error, const std::string& why);
  void refuseTip(const char* reason, const std::string& why);
  void reconfigure(tbnpb_learning::UpdaterConfig& config, uint32_t level);

  const LearningOptions& options_;
  LearningState& state_;
  LearningOutputs& outputs_;
  TipPairing pairing_;  // tips with the commands or joint states (ROS time [s])
  // the wrap of ~continuous_joints to within pi of the model's training mean, applied to the joint
  // states' u (not to commands: the controller sends them wrapped; the replay does the same)
  JointWrap wrap_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<tbnpb_learning::UpdaterConfig>> reconfigure_server_;
};

}  // namespace tbnpb
