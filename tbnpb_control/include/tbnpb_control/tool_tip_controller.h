// tool_tip_controller: the ReachToolTip action server, a thin ROS shell over ToolTipOptimizer.
//
// Subscribes  joint_states (the current command u), grasping_state (tbnpb_msgs/GraspingState: p),
//             ~target (geometry_msgs/PointStamped: streaming mode)
// Publishes   command (trajectory_msgs/JointTrajectory; remap to /r_arm_controller/command),
//             /diagnostics (diagnostic_updater: goals, inputs, model; every ~diagnostic_period s)
// Action      ~reach (tbnpb_msgs/ReachToolTip)
// The model comes from ~model_path (the file the learning node uses) and is reloaded when the
// file changes (checked at each goal's start and every ~model_check_period s; point it at the
// learning node's ~adapted_model_path to follow the weight updater). The robot is whatever the model names:
// dim(u) and the joints come from the model file, the limits from robot_description; goals are
// checked against the loaded model's dim(u).
// ~mode geometric solves with the geometric baseline instead: a rigid tool of ~geometric_l_tool /
// ~geometric_phi_tool / ~geometric_psi_tool in ~tool_frame (r_gripper_tool_frame) on the URDF's
// chain from the model frame; joints of that chain that are not in u follow their measured
// position (the PR2's torso) unless ~geometric_fixed_joints (name: position) holds them.
#pragma once

#include <actionlib/server/simple_action_server.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/PointStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <tbnpb_msgs/GraspingState.h>
#include <tbnpb_msgs/ReachToolTipAction.h>
#include <tbnpb_msgs/lock_step.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "tbnpb_control/geometric_model.h"
#include "tbnpb_control/optimizer.h"
#include "tbnpb_learning/model.h"

namespace tbnpb_control {

class ToolTipController {
 public:
  // Reads the parameters, loads the model and starts the action server; throws
  // std::runtime_error with the reason when a parameter is missing or invalid or the model cannot
  // be loaded.
  ToolTipController(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  using Result = tbnpb_msgs::ReachToolTipResult;

  // Joint limits of the model's joints from the URDF on robot_description (continuous joints
  // unbounded). Without a description the optimiser runs unbounded, with a warning.
  void readLimits();
  // Loads ~model_path when its modification time changed; false and why when it cannot.
  bool reloadModel(std::string& error);

  void onJointState(const sensor_msgs::JointState::ConstPtr& msg);
  void onGraspingState(const tbnpb_msgs::GraspingState::ConstPtr& msg);
  void onTarget(const geometry_msgs::PointStamped::ConstPtr& msg);
  // The goal's optimiser settings, checked against the model's dim(u); false and why when they
  // are invalid.
  bool configure(const tbnpb_msgs::ReachToolTipGoal& g, int dim_u, OptimizerConfig& c, std::string& why) const;
  void execute(const tbnpb_msgs::ReachToolTipGoalConstPtr& goal);
  // `stamp`: the trajectory's (zero: start now; a goal's time in lock step).
  void send(const std::vector<std::string>& names, const VectorD& u, const VectorD& from,
            const ros::Time& stamp = ros::Time());
  // Waits for the arm to reach u; false when it did not (the goal is then aborted or preempted
  // with the reason in res). In lock step the test runs on each joint state and `at` is the
  // stamp of the one that decided it, not yet acknowledged (the caller acknowledges it, passing
  // on the result); otherwise it polls at 50 Hz and `at` is the time it decided.
  bool waitArrival(const VectorD& u, Result& res, ros::Time& at);
  bool waitArrivalInLockStep(const VectorD& u, Result& res, ros::Time& at);
  // The arm has arrived at u by `now` (caller holds mutex_).
  bool arrivedAt(const ros::Time& now, const VectorD& u) const;
  // Streaming: the latest ~target is tracked at ~stream_rate while no goal is active.
  void onStream(const ros::TimerEvent&);

  // Diagnostics (on a wall timer: the updater's own schedule is in ROS time, which stands still
  // with a stopped simulator, exactly when stale inputs must be reported).
  void diagnoseGoals(diagnostic_updater::DiagnosticStatusWrapper& stat);
  void diagnoseInputs(diagnostic_updater::DiagnosticStatusWrapper& stat);
  void diagnoseModel(diagnostic_updater::DiagnosticStatusWrapper& stat);

  ros::NodeHandle nh_, pnh_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener tf_listener_;
  diagnostic_updater::Updater diag_;  // hardware id: the node's name
  std::string model_path_;
  int64_t model_mtime_ns_ = 0;  // of the loaded file [ns]
  std::shared_ptr<const tbnpb::TbnpbModel> model_;
  OptimizerConfig defaults_;
  VectorD lower_, upper_;
  double trajectory_duration_ = 2.0, goal_tolerance_ = 0.03, arrival_tolerance_ = 0.01, arrival_timeout_ = 5.0;
  double rest_velocity_ = 0.02;  // [rad/s]
  double target_timeout_ = 1.0;  // [s] a streamed target older than this is no longer tracked
  double speed_ = -1;            // the model joints' largest speed [rad/s]; -1 when not known
  ros::Time last_sent_;          // when the last trajectory went out
  double last_duration_ = 2.0;
  std::mutex mutex_;  // guards everything the callbacks, the timers and execute() share
  VectorD u_cur_, p_;
  bool have_u_ = false, have_p_ = false, have_stream_target_ = false;
  geometry_msgs::PointStamped stream_target_;
  ros::Time stream_target_received_;
  std::string mode_ = "tbnpb", tool_frame_ = "r_gripper_tool_frame";
  RigidTool tool_;
  std::map<std::string, double> fixed_joints_;  // ~geometric_fixed_joints
  std::unique_ptr<GeometricModel> geometric_;
  ros::Publisher command_pub_;
  ros::Subscriber js_sub_, state_sub_, target_sub_;
  // Lock-step simulation (/tbnpb/lock_step): the joint states, the grasping state, and the goals
  // an experiment passes on (input "<action>/goal"; the result is passed on as "<action>/result").
  tbnpb_msgs::LockStepAcker joint_state_ack_, grasping_state_ack_, goal_ack_;
  std::string result_input_;
  std::condition_variable joint_state_cv_;
  ros::Time joint_state_stamp_;          // of the last joint state of the model's joints
  bool awaiting_arrival_ = false;        // lock step: the joint states go to waitArrivalInLockStep
  std::deque<ros::Time> arrival_tests_;  // the joint states it has yet to test and acknowledge
  ros::WallTimer reload_timer_, diag_timer_;
  ros::Timer stream_timer_;
  std::unique_ptr<actionlib::SimpleActionServer<tbnpb_msgs::ReachToolTipAction>> server_;

  // ---- diagnostics' counters (guarded by mutex_) ----
  double stale_after_ = 1.0;  // ~diagnostic_stale_after [s, wall clock]
  struct GoalCounts {
    uint64_t received = 0, succeeded = 0, nan_target = 0, bad_settings = 0, unknown_frame = 0, no_input = 0,
             unreachable = 0, preempted = 0, execution_failed = 0;
    uint64_t refused() const { return nan_target + bad_settings + unknown_frame + no_input; }
  } goals_, goals_reported_;
  std::string last_refusal_;
  struct InputCounts {
    uint64_t joint_states = 0, joint_states_other = 0, joint_states_nan = 0, grasping_states = 0,
             grasping_states_refused = 0, targets = 0, targets_refused = 0;
  } inputs_, inputs_reported_;
  ros::WallTime last_joint_state_wall_, last_grasping_state_wall_;  // of arrival (zero: never)
  ros::WallTime diag_last_;
  uint64_t reload_failures_ = 0, reloads_ = 0;
  std::string reload_error_;  // of the last check; empty when the file on disk is the loaded one
};

}  // namespace tbnpb_control
