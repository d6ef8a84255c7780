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
// position (the PR2's torso) unless ~geometric_fixed_joints (name: position) holds them. The
// solver is a TipSolver (tbnpb_control/tip_solver.h) chosen once by ~mode.
// Parameters: ControllerOptions (tbnpb_control/controller_options.h), read and validated once.
// Lock step (tbnpb_common/lock_step.h): the joint states, the grasping state and the goals come
// through the layer's subscriptions and goal wrapper, the command goes out through a
// PassOnPublisher, and while a goal waits for the arm in lock step its joint states are handed
// to its arrival test (HandOff); the logic below makes no acknowledgement itself.
#pragma once

#include <actionlib/server/simple_action_server.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/PointStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Bool.h>
#include <std_srvs/SetBool.h>
#include <std_srvs/Trigger.h>
#include <tbnpb_common/input_stats.h>
#include <tbnpb_common/lock_step.h>
#include <tbnpb_msgs/GraspingState.h>
#include <tbnpb_msgs/ReachToolTipAction.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "tbnpb_control/controller_options.h"
#include "tbnpb_control/geometric_model.h"
#include "tbnpb_control/optimizer.h"
#include "tbnpb_control/safety.h"
#include "tbnpb_control/tip_solver.h"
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
  using Goal = tbnpb_msgs::ReachToolTipGoal;

  // ---- diagnostics' goal counters (guarded by mutex_) ----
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
  };

  // ---- a goal, step by step (execute) ----
  // Why a goal ends unsuccessfully: the result's code and message, and the counter it goes under.
  struct Refusal {
    int code;
    std::string why;
    uint64_t GoalCounts::*counter;
  };
  using Step = std::optional<Refusal>;  // empty: go on
  // What a goal works with, taken when it starts (the callbacks go on changing the node's state).
  struct GoalRun {
    ros::Time sent;            // the goal's time: its target's stamp
    bool time_stands = false;  // simulated time stands at `sent` until the goal is processed (lock step)
    std::shared_ptr<const tbnpb::TbnpbModel> model;
    std::unique_ptr<TipSolver> solver;
    VectorD u_cur, p;
    tbnpb::JointWrap wrap;
    OptimizerConfig config;
    Eigen::Vector3d x_ref;
    Workspace workspace;  // with the keep-out placed
    TipPlan plan;
    Timing timing;
  };

  void execute(const tbnpb_msgs::ReachToolTipGoalConstPtr& goal);
  Step checkGoal(const Goal& goal);                         // a finite target
  Step startFrom(const Goal& goal, GoalRun& run);           // the model and state now; inputs, safety, settings
  Step targetInModelFrame(const Goal& goal, GoalRun& run);  // through tf; the target in the workspace
  Step solve(GoalRun& run);                                 // the solver, with feedback and preemption
  Step checkPlan(const GoalRun& run) const;                 // trusted, and in the workspace
  bool executeMotion(GoalRun& run, Result& res);            // send, wait for the arm; false: ended (res set)
  void fillResult(const GoalRun& run, Result& res) const;
  void finishGoal(const GoalRun& run, bool executed, Result& res);  // reached, or best effort
  void abort(Result& res, const Refusal& refusal);
  void endPreempted(Result& res);
  // The solver ~mode chose, over the loaded model (caller holds mutex_).
  std::unique_ptr<TipSolver> makeSolver() const;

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
  // halted with `motors`); else why not. While simulated time stands (`time_stands`: the goal's;
  // or a lock-step graph) the wall-clock ages are not checked (the simulator stands while the
  // nodes work).
  std::string inputFaultNow(bool time_stands, bool needs_p, bool motors);
  // Sends the hold: the current posture as a one-point trajectory ending at rest in
  // ~hold_duration (an empty trajectory, a PR2 controller's stop, unless posture_known), so that
  // the arm stops where it is; `why` is logged and counted. `stamp`: the trajectory's. (Not
  // passed on in lock step: the simulator does not wait for it.)
  void hold(const std::string& why, bool posture_known, const ros::Time& stamp = ros::Time());
  // The workspace in `frame`: the box, and the keep-out sphere about ~keep_out_frame's origin
  // through tf (waiting up to 0.5 s with `wait`); false and why when that frame is not known.
  bool workspaceIn(const std::string& frame, bool wait, Workspace& w, std::string& why);
  // The goal's optimiser settings, checked against the model's dim(u); false and why when they
  // are invalid.
  bool configure(const tbnpb_msgs::ReachToolTipGoal& g, int dim_u, OptimizerConfig& c, std::string& why) const;
  // `stamp`: the trajectory's (zero: start now; a goal's time in lock step).
  // The trajectory's timing comes from trajectoryTiming(); its last point ends at rest (velocities 0).
  void send(const std::vector<std::string>& names, const VectorD& u, double duration,
            const ros::Time& stamp = ros::Time());
  // Waits for the arm to reach u; false when it did not (the goal is then aborted or preempted
  // with the reason in res, and the hold sent). While simulated time stands the test runs on each
  // joint state (handed over by onJointState) and `at` is the stamp of the one that decided it;
  // otherwise it polls at 50 Hz and `at` is the time it decided.
  bool waitArrival(const VectorD& u, Result& res, ros::Time& at);
  bool waitArrivalByJointStates(const VectorD& u, Result& res, ros::Time& at);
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
  const ControllerOptions opts_;  // the parameters, validated in the constructor
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener tf_listener_;
  diagnostic_updater::Updater diag_;  // hardware id: the node's name
  tbnpb_common::LockStep lock_step_;  // /tbnpb/lock_step
  int64_t model_mtime_ns_ = 0;        // of the loaded file [ns]
  std::shared_ptr<const tbnpb::TbnpbModel> model_;
  OptimizerConfig defaults_;
  VectorD lower_, upper_;  // what the optimiser plans within: soft or hard limits (~joint_limits)
  VectorD hard_lower_, hard_upper_;
  std::vector<bool> continuous_;  // per joint of u, from the URDF
  VectorD joint_speed_;           // [rad/s] the URDF's velocity limits x ~max_joint_speed_fraction
  TimingLimits timing_;
  static constexpr int kTipPathSegments = 8;
  tbnpb::JointWrap wrap_;  // the continuous joints about the model's training mean (guarded by mutex_)
  TrustRegion trust_;      // the loaded model's (guarded by mutex_)
  Workspace workspace_;    // the box (~workspace_min, ~workspace_max)
  InputLimits input_limits_;
  bool motors_halted_ = false, have_motors_halted_ = false;
  FailureGuard failures_;
  bool enable_streaming_ = false;
  double speed_ = -1;    // the model joints' largest speed [rad/s]; -1 when not known
  ros::Time last_sent_;  // when the last trajectory went out
  double last_duration_ = 2.0;
  std::mutex mutex_;  // guards everything the callbacks, the timers and execute() share
  VectorD u_cur_, p_;
  bool have_u_ = false, have_p_ = false, have_stream_target_ = false;
  geometry_msgs::PointStamped stream_target_;
  ros::Time stream_target_received_;
  RigidTool tool_;
  std::unique_ptr<GeometricModel> geometric_;
  tbnpb_common::PassOnPublisher command_pub_;  // "command": passed on with the goal that sends it
  ros::Subscriber js_sub_, state_sub_, target_sub_, halted_sub_;
  ros::ServiceServer streaming_srv_, reset_srv_;
  ros::Time joint_state_stamp_;          // of the last joint state of the model's joints
  bool awaiting_arrival_ = false;        // the joint states go to waitArrivalByJointStates
  tbnpb_common::HandOff arrival_tests_;  // the joint states it has yet to test
  ros::WallTimer reload_timer_, diag_timer_;
  ros::Timer stream_timer_;
  std::unique_ptr<actionlib::SimpleActionServer<tbnpb_msgs::ReachToolTipAction>> server_;

  // ---- diagnostics' counters ----
  GoalCounts goals_, goals_reported_;  // guarded by mutex_
  std::string last_refusal_;
  // what comes in (InputStats: thread-safe; the rates and ages over the used ones)
  tbnpb_common::InputStats joint_states_{"joint state", {kNaN, kOtherJoints}};
  tbnpb_common::InputStats grasping_states_{"grasping state", {kSizeOrNaN}};
  tbnpb_common::InputStats targets_{"streaming target", {kStreamingOff, kNotTracked}};
  static constexpr const char* kNaN = "NaN";
  static constexpr const char* kOtherJoints = "without the model's joints";
  static constexpr const char* kSizeOrNaN = "size or NaN";
  static constexpr const char* kStreamingOff = "streaming off";
  static constexpr const char* kNotTracked = "not tracked";
  uint64_t joint_states_nan_reported_ = 0;
  uint64_t reload_failures_ = 0, reloads_ = 0;
  uint64_t holds_ = 0, holds_reported_ = 0;  // holds sent
  std::string last_hold_;                    // why the last one
  std::string reload_error_;                 // of the last check; empty when the file on disk is the loaded one
};

}  // namespace tbnpb_control
