// tool_tip_controller: the ReachToolTip action server, a thin ROS shell over ToolTipOptimizer.
//
// Subscribes  joint_states (the current command u), grasping_state (tbnpb_msgs/GraspingState: p),
//             ~target (geometry_msgs/PointStamped: streaming mode, with ~enable_streaming),
//             motors_halted (std_msgs/Bool; remap to /pr2_ethercat/motors_halted)
// Publishes   command (trajectory_msgs/JointTrajectory; remap to /r_arm_controller/command),
//             /diagnostics (diagnostic_updater: goals, inputs, model, safety; every ~diagnostic_period s)
// Action      ~reach (tbnpb_msgs/ReachToolTip)
// Services    ~enable_streaming (std_srvs/SetBool), ~reset_failures (std_srvs/Trigger)
// Safety      (tbnpb_control/safety.h) plans within the URDF's soft limits (~joint_limits), times the
//             trajectory by the joints' and the tip's speed limits, ends it at rest, holds the arm
//             where it is on preemption, timeout and abort, refuses goals on stale inputs, halted
//             motors, failures in a row, targets or plans outside the workspace or the trust region;
//             continuous joints are wrapped to the model's training range (tbnpb::JointWrap).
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
#include <std_msgs/Bool.h>
#include <std_srvs/SetBool.h>
#include <std_srvs/Trigger.h>
#include <tbnpb_common/lock_step.h>
#include <tbnpb_msgs/GraspingState.h>
#include <tbnpb_msgs/ReachToolTipAction.h>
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
#include "tbnpb_control/safety.h"
#include "tbnpb_core/model.h"
#include "tbnpb_core/tip_pairing.h"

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
  // unbounded; the soft limits where the URDF has them with ~joint_limits soft), their velocity
  // limits and which are continuous. Without a description the optimiser runs unbounded, with a
  // warning.
  void readLimits();
  // The wrap of the continuous joints and the trust region, from the loaded model's training
  // statistics (caller holds mutex_).
  void updateModelRanges();
  // Loads ~model_path when its modification time changed; false and why when it cannot.
  bool reloadModel(std::string& error);

  void onJointState(const sensor_msgs::JointState::ConstPtr& msg);
  void onGraspingState(const tbnpb_msgs::GraspingState::ConstPtr& msg);
  void onTarget(const geometry_msgs::PointStamped::ConstPtr& msg);
  void onMotorsHalted(const std_msgs::Bool::ConstPtr& msg);
  // Empty when the inputs let the arm move (fresh joint states, and p with needs_p, the motors not
  // halted with `motors`); else why not. In lock step (the goal's, or the graph's: /tbnpb/lock_step)
  // the wall-clock ages are not checked (the simulator stands while the nodes work).
  std::string inputFaultNow(bool lock_step, bool needs_p, bool motors);
  // Sends the hold: the current posture as a one-point trajectory ending at rest in
  // ~hold_duration (an empty trajectory, a PR2 controller's stop, unless posture_known), so that
  // the arm stops where it is; `why` is logged and counted. `stamp`: the trajectory's.
  void hold(const std::string& why, bool posture_known, const ros::Time& stamp = ros::Time());
  // The workspace in `frame`: the box, and the keep-out sphere about ~keep_out_frame's origin
  // through tf (waiting up to 0.5 s with `wait`); false and why when that frame is not known.
  bool workspaceIn(const std::string& frame, bool wait, Workspace& w, std::string& why);
  // The goal's optimiser settings, checked against the model's dim(u); false and why when they
  // are invalid.
  bool configure(const tbnpb_msgs::ReachToolTipGoal& g, int dim_u, OptimizerConfig& c, std::string& why) const;
  void execute(const tbnpb_msgs::ReachToolTipGoalConstPtr& goal);
  // `stamp`: the trajectory's (zero: start now; a goal's time in lock step).
  // The trajectory's timing comes from timing(); its last point ends at rest (velocities 0).
  void send(const std::vector<std::string>& names, const VectorD& u, double duration,
            const ros::Time& stamp = ros::Time());
  // The duration of a move from `from` to `u` with p (the estimated tip's path sampled along the
  // straight joint path; in the geometric mode the model's estimate too, as a bound on speed).
  Timing timing(const tbnpb::TbnpbModel& model, const VectorD& from, const VectorD& u, const VectorD& p) const;
  // Waits for the arm to reach u; false when it did not (the goal is then aborted or preempted
  // with the reason in res, and the hold sent). In lock step the test runs on each joint state and `at` is the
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
  void diagnoseSafety(diagnostic_updater::DiagnosticStatusWrapper& stat);

  ros::NodeHandle nh_, pnh_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener tf_listener_;
  diagnostic_updater::Updater diag_;  // hardware id: the node's name
  std::string model_path_;
  int64_t model_mtime_ns_ = 0;  // of the loaded file [ns]
  std::shared_ptr<const tbnpb::TbnpbModel> model_;
  OptimizerConfig defaults_;
  VectorD lower_, upper_;  // what the optimiser plans within: soft or hard limits (~joint_limits)
  VectorD hard_lower_, hard_upper_;
  std::string joint_limits_ = "soft";
  std::vector<bool> continuous_;  // per joint of u, from the URDF
  VectorD joint_speed_;           // [rad/s] the URDF's velocity limits x ~max_joint_speed_fraction
  TimingLimits timing_;
  double max_joint_speed_fraction_ = 0.5;
  double hold_duration_ = 0.25;  // [s] of the hold's one point
  static constexpr int kTipPathSegments = 8;
  tbnpb::JointWrap wrap_;  // the continuous joints about the model's training mean (guarded by mutex_)
  double trust_k_ = 2.0, trust_margin_ = 0.1;
  TrustRegion trust_;  // the loaded model's (guarded by mutex_)
  Workspace workspace_;
  std::string keep_out_frame_;
  double keep_out_radius_ = 0.25;
  InputLimits input_limits_;
  bool motors_halted_ = false, have_motors_halted_ = false;
  FailureGuard failures_;
  bool enable_streaming_ = false;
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
  ros::Subscriber js_sub_, state_sub_, target_sub_, halted_sub_;
  ros::ServiceServer streaming_srv_, reset_srv_;
  // Lock-step simulation (/tbnpb/lock_step): the joint states, the grasping state, and the goals
  // an experiment passes on (input "<action>/goal"; the result is passed on as "<action>/result").
  tbnpb_common::LockStepAcker joint_state_ack_, grasping_state_ack_, goal_ack_;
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
    // the safety's: stale inputs or halted motors (before or during the move), too many failures in
    // a row, a target or plan outside the workspace, a plan outside the trust region
    uint64_t input_fault = 0, failures_in_a_row = 0, workspace = 0, trust_region = 0;
    uint64_t refused() const {
      return nan_target + bad_settings + unknown_frame + no_input + input_fault + failures_in_a_row + workspace +
             trust_region;
    }
  } goals_, goals_reported_;
  std::string last_refusal_;
  struct InputCounts {
    uint64_t joint_states = 0, joint_states_other = 0, joint_states_nan = 0, grasping_states = 0,
             grasping_states_refused = 0, targets = 0, targets_refused = 0;
  } inputs_, inputs_reported_;
  ros::WallTime last_joint_state_wall_, last_grasping_state_wall_;  // of arrival (zero: never)
  ros::WallTime diag_last_;
  uint64_t reload_failures_ = 0, reloads_ = 0;
  uint64_t holds_ = 0, holds_reported_ = 0;  // holds sent
  std::string last_hold_;                    // why the last one
  std::string reload_error_;                 // of the last check; empty when the file on disk is the loaded one
};

}  // namespace tbnpb_control
