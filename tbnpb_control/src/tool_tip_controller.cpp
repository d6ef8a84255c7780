#include "tbnpb_control/tool_tip_controller.h"

#include <sys/stat.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "tbnpb_core/model_io.h"
#include "tbnpb_kinematics/tree_kinematics.h"

namespace tbnpb_control {
namespace {

using diagnostic_msgs::DiagnosticStatus;

// Seconds since `t` on the wall clock; -1 when `t` is zero (never).
double wallAge(const ros::WallTime& t) { return t.isZero() ? -1.0 : (ros::WallTime::now() - t).toSec(); }

// A 3-vector parameter [m]; `fallback` when it is not set; throws when it is not 3 finite numbers.
Eigen::Vector3d vector3Param(const ros::NodeHandle& pnh, const std::string& name, const Eigen::Vector3d& fallback) {
  std::vector<double> v;
  if (!pnh.hasParam(name)) return fallback;
  if (!pnh.getParam(name, v) || v.size() != 3 || !Eigen::Vector3d(v[0], v[1], v[2]).allFinite()) {
    throw std::runtime_error("'~" + name + "' must be a list of 3 finite numbers [m]");
  }
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

// A modification time [ns since the epoch] as seconds before now.
double fileAge(int64_t mtime_ns) {
  const int64_t now =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  return 1e-9 * static_cast<double>(now - mtime_ns);
}

}  // namespace

ToolTipController::ToolTipController(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh), pnh_(pnh), tf_listener_(tf_), diag_(nh, pnh, ros::this_node::getName()) {
  if (!pnh_.getParam("model_path", model_path_) || model_path_.empty()) {
    throw std::runtime_error("need a '~model_path' parameter (the model file of the learning node)");
  }
  pnh_.param("trajectory_duration", trajectory_duration_, 2.0);
  pnh_.param("goal_tolerance", goal_tolerance_, 0.03);
  pnh_.param("arrival_tolerance", arrival_tolerance_, 0.01);
  pnh_.param("arrival_timeout", arrival_timeout_, 5.0);
  pnh_.param("rest_velocity", rest_velocity_, 0.02);
  pnh_.param("iterations", defaults_.iterations, defaults_.iterations);
  pnh_.param("line_search_size", defaults_.line_search, defaults_.line_search);
  pnh_.param("gamma_max", defaults_.gamma_max, defaults_.gamma_max);
  pnh_.param("alpha", defaults_.alpha, 0.0);
  pnh_.param("refine", defaults_.refine, false);
  std::string direction;
  pnh_.param<std::string>("direction", direction, "gradient");
  pnh_.param("damping", defaults_.damping, defaults_.damping);
  try {
    defaults_.direction = directionFromName(direction);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("'~direction': ") + e.what());
  }
  pnh_.param<std::string>("mode", mode_, "tbnpb");
  pnh_.param<std::string>("tool_frame", tool_frame_, "r_gripper_tool_frame");
  pnh_.param("geometric_l_tool", tool_.l_tool, 0.5);
  pnh_.param("geometric_phi_tool", tool_.phi_tool, 0.0);
  pnh_.param("geometric_psi_tool", tool_.psi_tool, 0.0);
  if (mode_ != "tbnpb" && mode_ != "geometric") throw std::runtime_error("'~mode' must be tbnpb or geometric");
  double stream_rate = 5.0;
  pnh_.param("stream_rate", stream_rate, 5.0);
  pnh_.param("target_timeout", target_timeout_, 1.0);
  if (!(trajectory_duration_ > 0 && goal_tolerance_ > 0 && arrival_tolerance_ > 0 && arrival_timeout_ > 0 &&
        stream_rate > 0 && rest_velocity_ >= 0 && std::isfinite(rest_velocity_) && target_timeout_ > 0)) {
    throw std::runtime_error(
        "durations, tolerances, ~stream_rate and ~target_timeout must be > 0, ~rest_velocity >= 0");
  }
  if (!pnh_.getParam("geometric_fixed_joints", fixed_joints_) && pnh_.hasParam("geometric_fixed_joints")) {
    throw std::runtime_error("'~geometric_fixed_joints' must map joint names to positions [rad]");
  }
  // ---- safety ----
  pnh_.param<std::string>("joint_limits", joint_limits_, "soft");
  if (joint_limits_ != "soft" && joint_limits_ != "hard")
    throw std::runtime_error("'~joint_limits' must be soft or hard");
  pnh_.param("max_joint_speed_fraction", max_joint_speed_fraction_, 0.5);
  pnh_.param("max_tip_speed", timing_.tip_speed, 0.25);
  pnh_.param("hold_duration", hold_duration_, 0.25);
  if (!(max_joint_speed_fraction_ > 0 && max_joint_speed_fraction_ <= 1) || !(timing_.tip_speed > 0) ||
      !std::isfinite(timing_.tip_speed) || !(hold_duration_ > 0) || !std::isfinite(hold_duration_)) {
    throw std::runtime_error(
        "'~max_joint_speed_fraction' must be in (0, 1], '~max_tip_speed' [m/s] and "
        "'~hold_duration' [s] > 0");
  }
  timing_.min_duration = trajectory_duration_;
  pnh_.param("joint_state_timeout", input_limits_.joint_state_timeout, 0.5);
  // (0 by default: the learning node publishes p when a sample changes it, latched, so its age is
  // the time since the last sample, not a sign of a dead node)
  pnh_.param("grasping_state_timeout", input_limits_.grasping_state_timeout, 0.0);
  if (!(input_limits_.joint_state_timeout > 0) || !(input_limits_.grasping_state_timeout >= 0) ||
      !std::isfinite(input_limits_.joint_state_timeout) || !std::isfinite(input_limits_.grasping_state_timeout)) {
    throw std::runtime_error(
        "'~joint_state_timeout' must be > 0 and '~grasping_state_timeout' >= 0 (0: not checked) [s, wall clock]");
  }
  int max_failures = 5;
  pnh_.param("max_consecutive_failures", max_failures, 5);
  if (max_failures < 1) throw std::runtime_error("'~max_consecutive_failures' must be >= 1");
  failures_ = FailureGuard(max_failures);
  pnh_.param("enable_streaming", enable_streaming_, false);
  // the tool tip's box in the model's frame, a keep-out sphere about a frame (the head's camera)
  workspace_.min = vector3Param(pnh_, "workspace_min", Eigen::Vector3d(0.3, -0.6, 0.9));
  workspace_.max = vector3Param(pnh_, "workspace_max", Eigen::Vector3d(1.3, 0.6, 2.0));
  pnh_.param<std::string>("keep_out_frame", keep_out_frame_, "head_mount_kinect_rgb_link");
  pnh_.param("keep_out_radius", keep_out_radius_, 0.25);
  {
    Workspace w = workspace_;
    w.keep_out.push_back({keep_out_frame_, Eigen::Vector3d::Zero(), keep_out_radius_});
    const std::string why = w.validate();
    if (!why.empty()) throw std::runtime_error("'~workspace_min', '~workspace_max', '~keep_out_radius': " + why);
  }
  pnh_.param("trust_region_k", trust_k_, 2.0);
  pnh_.param("trust_region", trust_margin_, 0.1);
  if (!(trust_k_ > 0) || !std::isfinite(trust_k_) || !(trust_margin_ >= 0) || !std::isfinite(trust_margin_)) {
    throw std::runtime_error("'~trust_region_k' must be > 0 and '~trust_region' [rad] >= 0");
  }
  pnh_.param("diagnostic_stale_after", stale_after_, 1.0);
  if (!(diag_.getPeriod() > 0) || !(stale_after_ > 0)) {
    throw std::runtime_error("'~diagnostic_period' and '~diagnostic_stale_after' must be > 0 [s]");
  }
  std::string error;
  if (!reloadModel(error)) throw std::runtime_error(error);
  // The optimiser's settings against the model's dim(u); goals bring their own reference.
  const std::string why = defaults_.validate(model_->dimU());
  if (!why.empty() && why.find("reference") == std::string::npos) throw std::runtime_error(why);
  readLimits();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    updateModelRanges();
  }

  command_pub_ = nh_.advertise<trajectory_msgs::JointTrajectory>("command", 1);
  joint_state_ack_ = tbnpb_common::LockStepAcker(nh_, "joint_states");
  grasping_state_ack_ = tbnpb_common::LockStepAcker(nh_, "grasping_state");
  goal_ack_ = tbnpb_common::LockStepAcker(nh_, pnh_.resolveName("reach") + "/goal");
  result_input_ = pnh_.resolveName("reach") + "/result";
  // no Nagle delay: in lock step the simulator waits for each joint state to be processed
  js_sub_ =
      nh_.subscribe("joint_states", 10, &ToolTipController::onJointState, this, ros::TransportHints().tcpNoDelay());
  state_sub_ = nh_.subscribe("grasping_state", 1, &ToolTipController::onGraspingState, this);
  target_sub_ = pnh_.subscribe("target", 1, &ToolTipController::onTarget, this);
  // latched on a real PR2 (/pr2_ethercat/motors_halted)
  halted_sub_ = nh_.subscribe("motors_halted", 1, &ToolTipController::onMotorsHalted, this);
  streaming_srv_ = pnh_.advertiseService<std_srvs::SetBool::Request, std_srvs::SetBool::Response>(
      "enable_streaming", [this](std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
        std::lock_guard<std::mutex> lock(mutex_);
        enable_streaming_ = req.data;
        have_stream_target_ = false;  // a target streamed before does not move the arm once enabled
        res.success = true;
        res.message = enable_streaming_ ? "streaming enabled" : "streaming disabled";
        ROS_INFO("tool_tip_controller: %s", res.message.c_str());
        return true;
      });
  reset_srv_ = pnh_.advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
      "reset_failures", [this](std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
        std::lock_guard<std::mutex> lock(mutex_);
        res.message = "failures in a row reset (were " + std::to_string(failures_.consecutive()) + ")";
        failures_.reset();
        res.success = true;
        ROS_INFO("tool_tip_controller: %s", res.message.c_str());
        return true;
      });
  double check_period = 1.0;
  pnh_.param("model_check_period", check_period, 1.0);
  if (!(check_period > 0)) throw std::runtime_error("'~model_check_period' must be > 0 [s]");
  reload_timer_ = nh_.createWallTimer(ros::WallDuration(check_period), [this](const ros::WallTimerEvent&) {
    std::string e;
    if (!reloadModel(e)) ROS_WARN_THROTTLE(10.0, "tool_tip_controller: keeping the current model: %s", e.c_str());
  });
  stream_timer_ = nh_.createTimer(ros::Duration(1.0 / stream_rate), &ToolTipController::onStream, this);

  diag_.setHardwareID(ros::this_node::getName());
  diag_.add("goals", this, &ToolTipController::diagnoseGoals);
  diag_.add("inputs", this, &ToolTipController::diagnoseInputs);
  diag_.add("model", this, &ToolTipController::diagnoseModel);
  diag_.add("safety", this, &ToolTipController::diagnoseSafety);
  diag_last_ = ros::WallTime::now();
  diag_timer_ = nh_.createWallTimer(ros::WallDuration(diag_.getPeriod()),
                                    [this](const ros::WallTimerEvent&) { diag_.force_update(); });

  server_ = std::make_unique<actionlib::SimpleActionServer<tbnpb_msgs::ReachToolTipAction>>(
      pnh_, "reach", [this](const tbnpb_msgs::ReachToolTipGoalConstPtr& g) { execute(g); }, false);
  server_->start();
  ROS_INFO("tool_tip_controller: model %s, %zu joints, frame %s, mode %s%s", model_path_.c_str(),
           model_->joint_names.size(), model_->frame_id.c_str(), mode_.c_str(),
           geometric_ ? (", tool frame " + tool_frame_).c_str() : "");
}

void ToolTipController::readLimits() {
  std::string xml;
  if (!nh_.getParam("robot_description", xml)) {
    if (mode_ == "geometric") throw std::runtime_error("the geometric mode needs robot_description");
    ROS_WARN("tool_tip_controller: no robot_description: commands are not bounded by joint limits");
    return;
  }
  if (mode_ == "geometric") {
    geometric_ = std::make_unique<GeometricModel>(xml, model_->frame_id, tool_frame_, model_->joint_names);
    for (const auto& [name, position] : fixed_joints_) {
      if (!std::isfinite(position) || !geometric_->setHeldJoint(name, position)) {
        throw std::runtime_error("'~geometric_fixed_joints': " + name + " is not a joint of the chain " +
                                 model_->frame_id + " -> " + tool_frame_ + " outside u, or its position is not finite");
      }
    }
  } else if (!fixed_joints_.empty()) {
    ROS_WARN("tool_tip_controller: '~geometric_fixed_joints' is ignored outside the geometric mode");
  }
  // the limits from the shared URDF kinematics (continuous joints: unbounded)
  const tbnpb_kinematics::TreeKinematics tree(xml);
  const auto& names = model_->joint_names;
  const Eigen::Index n = static_cast<Eigen::Index>(names.size());
  lower_.resize(n);
  upper_.resize(n);
  hard_lower_.resize(n);
  hard_upper_.resize(n);
  joint_speed_.resize(n);
  continuous_.assign(names.size(), false);
  const bool soft = joint_limits_ == "soft";
  for (size_t j = 0; j < names.size(); ++j) {
    const int k = tree.jointIndex(names[j]);
    if (k < 0)
      throw std::runtime_error("the model's joint " + names[j] + " is not a movable joint of robot_description");
    const auto& joint = tree.joints()[static_cast<size_t>(k)];
    const Eigen::Index i = static_cast<Eigen::Index>(j);
    hard_lower_[i] = joint.lower;
    hard_upper_[i] = joint.upper;
    lower_[i] = soft ? joint.soft_lower : joint.lower;
    upper_[i] = soft ? joint.soft_upper : joint.upper;
    // no velocity limit in the URDF: the 1 rad/s the controller always kept to
    joint_speed_[i] = max_joint_speed_fraction_ * (joint.velocity > 0 ? joint.velocity : 1.0);
    continuous_[j] = joint.continuous();
  }
  timing_.joint_speed = joint_speed_;
  if (geometric_) geometric_->setLimits(lower_, upper_);
}

void ToolTipController::updateModelRanges() {
  // the continuous joints about the model's training mean; the trust region from its statistics
  const auto& mean = model_->normalization().input_mean;
  if (continuous_.size() == model_->joint_names.size() && mean.size() >= model_->dimU()) {
    wrap_ = tbnpb::JointWrap(continuous_, mean.head(model_->dimU()));
  }
  try {
    trust_ = TrustRegion::fromModel(*model_, trust_k_, trust_margin_);
  } catch (const std::invalid_argument& e) {
    trust_ = TrustRegion();
    ROS_WARN("tool_tip_controller: no trust region: %s", e.what());
  }
}

bool ToolTipController::reloadModel(std::string& error) {
  auto failed = [&](const std::string& why) {
    error = why;
    std::lock_guard<std::mutex> lock(mutex_);
    if (why != reload_error_) ++reload_failures_;  // counted once per new problem, not per check
    reload_error_ = why;
    return false;
  };
  struct stat st {};
  if (stat(model_path_.c_str(), &st) != 0) return failed("cannot read " + model_path_);
  const int64_t mtime = int64_t(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (model_ && mtime == model_mtime_ns_) {
      reload_error_.clear();
      return true;
    }
  }
  try {
    auto m = std::make_shared<const tbnpb::TbnpbModel>(tbnpb::loadModel(model_path_));
    if (m->joint_names.empty()) return failed("model " + model_path_ + " has no joint names");
    std::lock_guard<std::mutex> lock(mutex_);
    // The limits, the geometric chain and the commands were set up for the first model's
    // joints and frame: a model of another robot needs a restart.
    if (model_ && (m->joint_names != model_->joint_names || m->frame_id != model_->frame_id)) {
      const std::string why = "model " + model_path_ + " names other joints or another frame than the loaded one";
      if (why != reload_error_) ++reload_failures_;
      reload_error_ = error = why;
      return false;
    }
    if (model_) {
      ROS_INFO_THROTTLE(10.0, "tool_tip_controller: reloaded %s", model_path_.c_str());
      ++reloads_;
    }
    model_ = m;
    model_mtime_ns_ = mtime;
    reload_error_.clear();
    updateModelRanges();
    return true;
  } catch (const std::exception& e) {
    return failed(e.what());
  }
}

void ToolTipController::onJointState(const sensor_msgs::JointState::ConstPtr& msg) {
  // acknowledged on return; in lock step, while a goal waits for the arm, by its arrival test
  tbnpb_common::LockStepAcker::Scope processed(joint_state_ack_, msg->header.stamp);
  std::lock_guard<std::mutex> lock(mutex_);
  const auto& names = model_->joint_names;
  VectorD u(static_cast<Eigen::Index>(names.size()));
  // the joints' largest speed, for arrival at rest (-1 when the joint states carry no velocities)
  const bool with_velocity = msg->velocity.size() == msg->name.size();
  double speed = with_velocity ? 0.0 : -1.0;
  for (size_t j = 0; j < names.size(); ++j) {
    const auto it = std::find(msg->name.begin(), msg->name.end(), names[j]);
    if (it == msg->name.end() || msg->position.size() != msg->name.size()) {  // another joint group
      ++inputs_.joint_states_other;
      return;
    }
    const size_t k = static_cast<size_t>(it - msg->name.begin());
    u[static_cast<Eigen::Index>(j)] = msg->position[k];
    if (with_velocity) speed = std::max(speed, std::abs(msg->velocity[k]));
  }
  if (!u.allFinite()) {
    ++inputs_.joint_states_nan;
    ROS_WARN_THROTTLE(5.0, "tool_tip_controller: NaN in the joint states; ignored");
    return;
  }
  ++inputs_.joint_states;
  last_joint_state_wall_ = ros::WallTime::now();
  // a real PR2 reports its continuous joints unwrapped: u as the model was trained on it
  u_cur_ = wrap_.empty() ? u : wrap_.wrap(u);
  have_u_ = true;
  speed_ = speed;
  joint_state_stamp_ = msg->header.stamp;
  if (awaiting_arrival_) {
    arrival_tests_.push_back(msg->header.stamp);
    processed.handOver();
  }
  joint_state_cv_.notify_all();
  if (geometric_) {
    for (const auto& held : geometric_->heldJoints()) {
      if (fixed_joints_.count(held)) continue;  // held where ~geometric_fixed_joints says
      const auto it = std::find(msg->name.begin(), msg->name.end(), held);
      if (it != msg->name.end())
        geometric_->setHeldJoint(held, msg->position[static_cast<size_t>(it - msg->name.begin())]);
    }
  }
}

void ToolTipController::onGraspingState(const tbnpb_msgs::GraspingState::ConstPtr& msg) {
  tbnpb_common::LockStepAcker::Scope processed(grasping_state_ack_, msg->header.stamp);
  std::lock_guard<std::mutex> lock(mutex_);
  VectorD p = Eigen::Map<const VectorD>(msg->p.data(), static_cast<Eigen::Index>(msg->p.size()));
  if (p.size() != model_->dimP() || !p.allFinite()) {
    ++inputs_.grasping_states_refused;
    ROS_WARN_THROTTLE(5.0, "tool_tip_controller: a grasping state with %zu values (the model takes %d); ignored",
                      msg->p.size(), model_->dimP());
    return;
  }
  ++inputs_.grasping_states;
  last_grasping_state_wall_ = ros::WallTime::now();
  p_ = p;
  have_p_ = true;
}

void ToolTipController::onMotorsHalted(const std_msgs::Bool::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (msg->data && !motors_halted_) ROS_WARN("tool_tip_controller: the motors are halted: goals are refused");
  if (!msg->data && motors_halted_) ROS_INFO("tool_tip_controller: the motors run again");
  motors_halted_ = msg->data;
  have_motors_halted_ = true;
}

std::string ToolTipController::inputFaultNow(bool lock_step, bool needs_p, bool motors) {
  std::lock_guard<std::mutex> lock(mutex_);
  InputState in;
  in.motors_halted = motors && motors_halted_;
  InputLimits limits = input_limits_;
  // In a lock-step graph (/tbnpb/lock_step) the simulator stands while the nodes work (a goal
  // stamped or not): a wall-clock age says nothing there.
  if (lock_step || joint_state_ack_.enabled()) {
    limits.joint_state_timeout = limits.grasping_state_timeout = 0;
  } else {
    in.joint_state_age = wallAge(last_joint_state_wall_);
    in.grasping_state_age = have_p_ ? wallAge(last_grasping_state_wall_) : -1.0;
  }
  return inputFault(in, limits, needs_p);
}

void ToolTipController::onTarget(const geometry_msgs::PointStamped::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++inputs_.targets;
  if (!enable_streaming_) {
    ++inputs_.targets_refused;
    ROS_WARN_THROTTLE(10.0, "tool_tip_controller: a streamed target ignored: streaming is off (~enable_streaming)");
    return;
  }
  stream_target_ = *msg;
  stream_target_received_ = ros::Time::now();
  have_stream_target_ = true;
}

bool ToolTipController::configure(const tbnpb_msgs::ReachToolTipGoal& g, int dim_u, OptimizerConfig& c,
                                  std::string& why) const {
  c = defaults_;
  try {
    c.constraint = constraintFromName(g.constraint);
  } catch (const std::invalid_argument& e) {
    why = e.what();
    return false;
  }
  // the goal's vectors against the loaded model's dim(u)
  const size_t n = static_cast<size_t>(dim_u);
  if (c.constraint == Constraint::kNearReference && g.reference_command.size() != n) {
    why = "near_reference needs a reference_command of dim(u) = " + std::to_string(dim_u) +
          " values (the model's joints), not " + std::to_string(g.reference_command.size());
    return false;
  }
  if (c.constraint == Constraint::kFixedJoints && !g.joint_weights.empty() && g.joint_weights.size() != n) {
    why = "joint_weights needs dim(u) = " + std::to_string(dim_u) + " values >= 0 (or none), not " +
          std::to_string(g.joint_weights.size());
    return false;
  }
  if (g.alpha >= 0) c.alpha = g.alpha;
  if (g.gamma_max > 0) c.gamma_max = g.gamma_max;
  if (g.line_search_size > 0) c.line_search = static_cast<int>(g.line_search_size);
  if (g.iterations > 0) c.iterations = static_cast<int>(g.iterations);
  c.reference =
      Eigen::Map<const VectorD>(g.reference_command.data(), static_cast<Eigen::Index>(g.reference_command.size()));
  c.joint_weights =
      Eigen::Map<const VectorD>(g.joint_weights.data(), static_cast<Eigen::Index>(g.joint_weights.size()));
  c.lower = lower_;
  c.upper = upper_;
  if (c.lower.size() != dim_u) c.lower = c.upper = VectorD();
  why = c.validate(dim_u);
  return why.empty();
}

void ToolTipController::execute(const tbnpb_msgs::ReachToolTipGoalConstPtr& goal) {
  Result res;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++goals_.received;
  }
  // Lock step: an experiment that takes part stamps the target with the time it sent the goal
  // and passes the goal on; simulated time stands until it is acknowledged: once its command is
  // out (passed on to the simulator), or with its result when it ends without moving the arm.
  const ros::Time sent = goal->target.header.stamp;
  const bool lock_step = goal_ack_.enabled() && !sent.isZero();
  tbnpb_common::LockStepAcker::Scope goal_ack(goal_ack_, sent);
  goal_ack.passOn(result_input_);  // a goal that ends without moving the arm: with its result
  if (!lock_step) goal_ack.handOver();
  // (the joint states up to its time are in: the simulator sent them, and waited for them to be
  // processed, before the ground truth the experiment decided on)
  res.estimated_tip.header.stamp = lock_step ? sent : ros::Time::now();
  // aborted with `why`, counted under `counter` of the diagnostics
  auto fail = [&](int code, const std::string& why, uint64_t GoalCounts::*counter) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++(goals_.*counter);
      last_refusal_ = why;
    }
    res.success = false;
    res.error_code = code;
    res.message = why;
    ROS_WARN("tool_tip_controller: goal aborted: %s", why.c_str());
    server_->setAborted(res, why);
  };
  const auto& t = goal->target;
  if (!std::isfinite(t.point.x) || !std::isfinite(t.point.y) || !std::isfinite(t.point.z)) {
    return fail(Result::INVALID_GOAL, "the target contains NaN or Inf", &GoalCounts::nan_target);
  }
  // The model file as it is when the goal starts, not as the wall-clock check last saw it: in
  // lock step every sample before the goal's time has been processed (and a weight update
  // written) before the goal was sent, so the run does not depend on when the timer fired.
  {
    std::string e;
    if (!reloadModel(e)) ROS_WARN_THROTTLE(10.0, "tool_tip_controller: keeping the current model: %s", e.c_str());
  }
  std::shared_ptr<const tbnpb::TbnpbModel> model;
  std::unique_ptr<GeometricModel> geometric;  // a copy: joint states update the held joints
  VectorD u_cur, p;
  bool have_u, have_p, tripped;
  int in_a_row;
  tbnpb::JointWrap wrap;
  TrustRegion trust;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    model = model_;
    if (geometric_) geometric = std::make_unique<GeometricModel>(*geometric_);
    have_u = have_u_;
    have_p = have_p_;
    u_cur = u_cur_;
    if (model) p = have_p_ ? p_ : VectorD::Zero(model->dimP());
    wrap = wrap_;
    trust = trust_;
    tripped = failures_.tripped();
    in_a_row = failures_.consecutive();
  }
  if (!have_u) return fail(Result::INVALID_GOAL, "no joint states of the model's joints yet", &GoalCounts::no_input);
  if (!have_p && !geometric) {
    return fail(Result::NO_GRASPING_STATE, "no grasping state yet (is the learning node running?)",
                &GoalCounts::no_input);
  }
  if (!model) return fail(Result::NO_MODEL, "no model", &GoalCounts::no_input);
  // The safety's refusals before planning: stale inputs (every goal: the plan starts from them);
  // halted motors and too many failures in a row (goals that would move the arm).
  {
    const std::string fault = inputFaultNow(lock_step, !geometric, goal->execute);
    if (!fault.empty()) {
      const int code = fault.find("joint state") != std::string::npos ? Result::INVALID_GOAL
                       : fault.find("grasping") != std::string::npos  ? Result::NO_GRASPING_STATE
                                                                      : Result::EXECUTION_FAILED;
      return fail(code, "refused: " + fault, &GoalCounts::input_fault);
    }
  }
  if (goal->execute && tripped) {
    return fail(Result::EXECUTION_FAILED,
                "refused: " + std::to_string(in_a_row) +
                    " executed goals in a row failed (~max_consecutive_failures); call ~reset_failures once the "
                    "arm is fit to move",
                &GoalCounts::failures_in_a_row);
  }
  OptimizerConfig cfg;
  std::string why;
  if (!configure(*goal, model->dimU(), cfg, why)) return fail(Result::INVALID_GOAL, why, &GoalCounts::bad_settings);
  if (!wrap.empty() && cfg.reference.size() == wrap.size()) cfg.reference = wrap.wrap(cfg.reference);
  geometry_msgs::PointStamped target;
  try {
    target = t.header.frame_id.empty() || t.header.frame_id == model->frame_id
                 ? t
                 : tf_.transform(t, model->frame_id, ros::Duration(0.5));
  } catch (const tf2::TransformException& e) {
    return fail(
        Result::TF_ERROR,
        "cannot transform the target from '" + t.header.frame_id + "' to '" + model->frame_id + "': " + e.what(),
        &GoalCounts::unknown_frame);
  }
  const Eigen::Vector3d x_ref(target.point.x, target.point.y, target.point.z);
  Workspace workspace;
  if (!workspaceIn(model->frame_id, !lock_step, workspace, why)) {
    return fail(Result::TF_ERROR, why, &GoalCounts::unknown_frame);
  }
  why = workspace.violation(x_ref, "the target");
  if (!why.empty()) return fail(Result::INVALID_GOAL, "refused: " + why, &GoalCounts::workspace);
  ToolTipOptimizer opt(*model);
  OptimizerResult r;
  std::string stopped;  // why the solver stopped, for the result's message
  MatrixD path;         // the estimated tip along the straight joint path
  try {
    if (geometric) {
      // The baseline: a rigid tool on the URDF's kinematics, numerical IK.
      const IkResult ik = geometric->solve(u_cur, x_ref, tool_);
      r.u = ik.u;
      r.tip = ik.tip;
      r.tip_error = ik.tip_error;
      r.loss = ik.tip_error;
      r.iterations = ik.iterations;
      stopped = "geometric IK";
      path.resize(3, kTipPathSegments + 1);
      for (int i = 0; i <= kTipPathSegments; ++i) {
        path.col(i) = geometric->tip(u_cur + (static_cast<double>(i) / kTipPathSegments) * (r.u - u_cur), tool_);
      }
    } else {
      r = opt.solve(u_cur, p, x_ref, cfg, [&](const IterationReport& it) {
        tbnpb_msgs::ReachToolTipFeedback fb;
        fb.iteration = static_cast<uint32_t>(it.iteration);
        fb.loss = it.loss;
        fb.estimated_tip.header.frame_id = model->frame_id;
        fb.estimated_tip.header.stamp = ros::Time::now();
        fb.estimated_tip.point.x = it.tip[0];
        fb.estimated_tip.point.y = it.tip[1];
        fb.estimated_tip.point.z = it.tip[2];
        server_->publishFeedback(fb);
        return !server_->isPreemptRequested() && ros::ok();
      });
      stopped = stopReasonName(r.stop_reason);
      path = tipPath(*model, p, u_cur, r.u - u_cur, kTipPathSegments);
    }
  } catch (const std::invalid_argument& e) {
    return fail(Result::INVALID_GOAL, e.what(), &GoalCounts::bad_settings);
  }
  res.joint_names = model->joint_names;
  res.command.assign(r.u.data(), r.u.data() + r.u.size());
  res.estimated_tip.header.frame_id = model->frame_id;
  if (!lock_step) res.estimated_tip.header.stamp = ros::Time::now();
  res.estimated_tip.point.x = r.tip[0];
  res.estimated_tip.point.y = r.tip[1];
  res.estimated_tip.point.z = r.tip[2];
  res.final_loss = r.loss;
  res.tip_error = r.tip_error;
  res.iterations = static_cast<uint32_t>(r.iterations);
  if (!geometric && r.stop_reason == StopReason::kPreempted) {
    res.success = false;
    res.error_code = Result::PREEMPTED;
    res.message = "preempted after " + std::to_string(r.iterations) + " iterations";
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++goals_.preempted;
    }
    server_->setPreempted(res, res.message);
    return;
  }
  // The plan's safety (the result keeps the plan): within the model's trust region (the network is
  // only trusted near its training postures), the estimated tip and its path within the workspace.
  if (!geometric) {
    why = trust.violation(r.u, model->joint_names);
    if (!why.empty())
      return fail(Result::UNREACHABLE, "refused: the plan leaves the trust region: " + why, &GoalCounts::trust_region);
  }
  why = workspace.violation(r.tip, "the planned tip");
  for (Eigen::Index i = 1; why.empty() && i < path.cols(); ++i) {
    why = workspace.violation(path.col(i), "the planned tip's path");
  }
  if (!why.empty()) return fail(Result::UNREACHABLE, "refused: " + why, &GoalCounts::workspace);
  const bool reached = r.tip_error <= goal_tolerance_;
  ros::Time arrived;  // lock step: the joint state that decided the arrival, acknowledged below
  Timing timing;
  if (goal->execute) {
    timing = trajectoryTiming(r.u - u_cur, pathLength(path), timing_);
    if (lock_step) {
      std::lock_guard<std::mutex> lock(mutex_);
      awaiting_arrival_ = true;  // from here on the joint states are the arrival test's
    }
    send(model->joint_names, r.u, timing.duration, lock_step ? sent : ros::Time());
    if (lock_step) goal_ack_.ack(sent, {"command"});  // the result goes with the arrival's joint state
    goal_ack.handOver();
    const bool ok = waitArrival(r.u, res, arrived);
    if (lock_step) res.estimated_tip.header.stamp = arrived;
    if (!ok) {
      if (lock_step) joint_state_ack_.ack(arrived, {result_input_});
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    failures_.success();
  }
  res.success = reached;
  res.error_code = reached ? Result::SUCCESS : Result::UNREACHABLE;
  char msg[240];
  char executed[96] = "";
  if (goal->execute) {
    std::snprintf(executed, sizeof(executed), ", executed in %.2f s (%s; the tip's estimated path %.0f mm)",
                  timing.duration, timing.limited_by, 1e3 * timing.tip_travel);
  }
  std::snprintf(msg, sizeof(msg), "%s: estimated tip error %.1f mm after %d iterations (%s)%s",
                reached ? "reached" : "best effort", 1e3 * r.tip_error, r.iterations, stopped.c_str(), executed);
  res.message = msg;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++(reached ? goals_.succeeded : goals_.unreachable);
  }
  if (reached) {
    server_->setSucceeded(res, res.message);
  } else {
    server_->setAborted(res, res.message);
  }
  if (lock_step && goal->execute) joint_state_ack_.ack(arrived, {result_input_});
}

bool ToolTipController::workspaceIn(const std::string& frame, bool wait, Workspace& w, std::string& why) {
  w = workspace_;
  w.keep_out.clear();
  if (keep_out_frame_.empty()) return true;
  try {
    geometry_msgs::TransformStamped tf;
    try {
      tf = tf_.lookupTransform(frame, keep_out_frame_, ros::Time(0));
    } catch (const tf2::TransformException&) {
      if (!wait) throw;  // (lock step: simulated time may stand while the node waits)
      tf = tf_.lookupTransform(frame, keep_out_frame_, ros::Time(0), ros::Duration(0.5));
    }
    const auto& o = tf.transform.translation;
    w.keep_out.push_back({keep_out_frame_, Eigen::Vector3d(o.x, o.y, o.z), keep_out_radius_});
    return true;
  } catch (const tf2::TransformException& e) {
    why = "cannot place the keep-out about '" + keep_out_frame_ + "' in '" + frame + "' (set ~keep_out_frame to " +
          "a frame of the robot, or empty for none): " + e.what();
    return false;
  }
}

void ToolTipController::send(const std::vector<std::string>& names, const VectorD& u, double duration,
                             const ros::Time& stamp) {
  trajectory_msgs::JointTrajectory traj;
  traj.header.stamp = stamp;
  traj.joint_names = names;
  trajectory_msgs::JointTrajectoryPoint pt;
  pt.positions.assign(u.data(), u.data() + u.size());
  pt.velocities.assign(static_cast<size_t>(u.size()), 0.0);  // ends at rest
  pt.time_from_start = ros::Duration(duration);
  traj.points.push_back(pt);
  command_pub_.publish(traj);
  last_duration_ = duration;
  last_sent_ = stamp.isZero() ? ros::Time::now() : stamp;
}

void ToolTipController::hold(const std::string& why, bool posture_known, const ros::Time& stamp) {
  trajectory_msgs::JointTrajectory traj;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // the current posture, reached in ~hold_duration and at rest; without a posture to trust (stale
    // joint states) an empty trajectory, which a PR2's trajectory controller takes as a stop
    if (posture_known && have_u_) {
      traj.joint_names = model_->joint_names;
      trajectory_msgs::JointTrajectoryPoint pt;
      pt.positions.assign(u_cur_.data(), u_cur_.data() + u_cur_.size());
      pt.velocities.assign(static_cast<size_t>(u_cur_.size()), 0.0);
      pt.time_from_start = ros::Duration(hold_duration_);
      traj.points.push_back(pt);
    }
    traj.header.stamp = stamp;
    ++holds_;
    last_hold_ = why;
  }
  command_pub_.publish(traj);
  ROS_WARN("tool_tip_controller: holding the arm where it is (%s)", why.c_str());
}

bool ToolTipController::waitArrival(const VectorD& u, Result& res, ros::Time& at) {
  bool lock_step;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    lock_step = awaiting_arrival_;
  }
  if (lock_step) return waitArrivalInLockStep(u, res, at);
  at = ros::Time::now();
  const ros::Time deadline = ros::Time::now() + ros::Duration(last_duration_ + arrival_timeout_);
  ros::Rate rate(50);
  std::string fault;
  while (ros::ok() && ros::Time::now() < deadline) {
    if (server_->isPreemptRequested()) {
      hold("preempted", true);
      res.success = false;
      res.error_code = Result::PREEMPTED;
      res.message = "preempted while the arm was moving; holding it where it is";
      {
        std::lock_guard<std::mutex> lock(mutex_);
        ++goals_.preempted;
      }
      server_->setPreempted(res, res.message);
      return false;
    }
    fault = inputFaultNow(false, false, true);  // joint states and motors while moving (p is used)
    if (!fault.empty()) break;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (arrivedAt(ros::Time::now(), u)) return true;
    }
    rate.sleep();
  }
  res.success = false;
  res.error_code = Result::EXECUTION_FAILED;
  res.message = fault.empty() ? "the arm did not reach the command within " +
                                    std::to_string(last_duration_ + arrival_timeout_) + " s; holding it where it is"
                              : "stopped while moving: " + fault + "; holding the arm";
  hold(fault.empty() ? "arrival timeout" : fault, fault.find("joint state") == std::string::npos);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++(fault.empty() ? goals_.execution_failed : goals_.input_fault);
    failures_.failure();
    last_refusal_ = res.message;
  }
  ROS_WARN("tool_tip_controller: goal aborted: %s", res.message.c_str());
  server_->setAborted(res, res.message);
  return false;
}

bool ToolTipController::arrivedAt(const ros::Time& now, const VectorD& u) const {
  // the trajectory's time is over, every joint is within arrival_tolerance of the command (the
  // shortest angle on continuous joints) and, where the joint states give velocities, the arm is
  // at rest (slower than rest_velocity on every joint; 0 turns that test off)
  const bool at_rest = rest_velocity_ <= 0 || speed_ < 0 || speed_ < rest_velocity_;
  return have_u_ && now >= last_sent_ + ros::Duration(last_duration_) &&
         wrap_.difference(u_cur_, u).cwiseAbs().maxCoeff() < arrival_tolerance_ && at_rest;
}

bool ToolTipController::waitArrivalInLockStep(const VectorD& u, Result& res, ros::Time& at) {
  // waitArrival's test on each joint state, timed by their stamps; each is acknowledged once
  // tested, but the one that decides, which simulated time waits on until the result is out
  const ros::Time deadline = last_sent_ + ros::Duration(last_duration_ + arrival_timeout_);
  enum class Outcome { kArrived, kPreempted, kTimedOut, kHalted, kStopped } outcome = Outcome::kStopped;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    while (ros::ok()) {
      // (a wall-clock bound, so that a preemption or a halt is seen while the simulator stands)
      if (!joint_state_cv_.wait_for(lock, std::chrono::milliseconds(200), [&] { return !arrival_tests_.empty(); })) {
        if (!server_->isPreemptRequested() && !motors_halted_) continue;
        at = joint_state_stamp_;
        outcome = motors_halted_ ? Outcome::kHalted : Outcome::kPreempted;
        break;
      }
      at = arrival_tests_.front();
      arrival_tests_.pop_front();
      if (server_->isPreemptRequested()) {
        outcome = Outcome::kPreempted;
      } else if (motors_halted_) {
        outcome = Outcome::kHalted;
      } else if (arrivedAt(at, u)) {
        outcome = Outcome::kArrived;
      } else if (at > deadline) {
        outcome = Outcome::kTimedOut;
      } else {
        lock.unlock();
        joint_state_ack_.ack(at);
        lock.lock();
        continue;
      }
      break;
    }
    awaiting_arrival_ = false;
    for (const ros::Time& t : arrival_tests_) joint_state_ack_.ack(t);  // none while the simulator waits for `at`
    arrival_tests_.clear();
    switch (outcome) {
      case Outcome::kArrived:
        return true;
      case Outcome::kPreempted:
        ++goals_.preempted;
        res.message = "preempted while the arm was moving; holding it where it is";
        break;
      case Outcome::kHalted:
        ++goals_.input_fault;
        failures_.failure();
        res.message = "stopped while moving: the motors are halted (run-stop); holding the arm";
        last_refusal_ = res.message;
        break;
      case Outcome::kTimedOut:
      case Outcome::kStopped:
        ++goals_.execution_failed;
        failures_.failure();
        res.message = "the arm did not reach the command within " + std::to_string(last_duration_ + arrival_timeout_) +
                      " s; holding it where it is";
        last_refusal_ = res.message;
        break;
    }
  }
  // stamped with the deciding joint state's time (in lock step the simulator counts commands by stamp)
  hold(outcome == Outcome::kPreempted ? "preempted" : res.message, true, at);
  res.success = false;
  if (outcome == Outcome::kPreempted) {
    res.error_code = Result::PREEMPTED;
    server_->setPreempted(res, res.message);
  } else {
    res.error_code = Result::EXECUTION_FAILED;
    server_->setAborted(res, res.message);
  }
  return false;
}

void ToolTipController::onStream(const ros::TimerEvent&) {
  geometry_msgs::PointStamped target;
  std::shared_ptr<const tbnpb::TbnpbModel> model;
  VectorD u_cur, p;
  TrustRegion trust;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!enable_streaming_ || !have_stream_target_ || !have_u_ || !have_p_ || server_->isActive()) return;
    // a target no longer streamed is dropped: it must not pull the arm back after a goal
    if ((ros::Time::now() - stream_target_received_).toSec() > target_timeout_) return;
    if (failures_.tripped()) {
      ROS_WARN_THROTTLE(10.0,
                        "tool_tip_controller: streamed target not tracked: %d executed goals in a row failed "
                        "(call ~reset_failures)",
                        failures_.consecutive());
      return;
    }
    target = stream_target_;
    model = model_;
    u_cur = u_cur_;
    p = p_;
    trust = trust_;
  }
  try {
    std::string why = inputFaultNow(false, true, true);
    if (!why.empty()) throw std::runtime_error(why);
    if (!target.header.frame_id.empty() && target.header.frame_id != model->frame_id) {
      target = tf_.transform(target, model->frame_id, ros::Duration(0.05));
    }
    const Eigen::Vector3d x_ref(target.point.x, target.point.y, target.point.z);
    Workspace workspace;
    if (!workspaceIn(model->frame_id, false, workspace, why)) throw std::runtime_error(why);
    why = workspace.violation(x_ref, "the target");
    if (!why.empty()) throw std::runtime_error(why);
    OptimizerConfig c = defaults_;
    c.constraint = Constraint::kNone;
    c.lower = lower_;
    c.upper = upper_;
    if (c.lower.size() != model->dimU()) c.lower = c.upper = VectorD();
    const OptimizerResult r = ToolTipOptimizer(*model).solve(u_cur, p, x_ref, c);
    why = trust.violation(r.u, model->joint_names);
    if (!why.empty()) throw std::runtime_error("the plan leaves the trust region: " + why);
    const MatrixD path = tipPath(*model, p, u_cur, r.u - u_cur, kTipPathSegments);
    why = workspace.violation(r.tip, "the planned tip");
    for (Eigen::Index i = 1; why.empty() && i < path.cols(); ++i) {
      why = workspace.violation(path.col(i), "the planned tip's path");
    }
    if (!why.empty()) throw std::runtime_error(why);
    send(model->joint_names, r.u, trajectoryTiming(r.u - u_cur, pathLength(path), timing_).duration);
  } catch (const std::exception& e) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++inputs_.targets_refused;
    }
    ROS_WARN_THROTTLE(5.0, "tool_tip_controller: streaming target ignored: %s", e.what());
  }
}

// ---- diagnostics (the wall timer's thread) ----

void ToolTipController::diagnoseGoals(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  std::lock_guard<std::mutex> lock(mutex_);
  const GoalCounts& g = goals_;
  const uint64_t refused = g.refused() - goals_reported_.refused();
  const uint64_t failed = g.execution_failed - goals_reported_.execution_failed;
  if (refused > 0 || failed > 0) {
    stat.summaryf(DiagnosticStatus::WARN, "%llu goals refused, %llu not executed since the last report (last: %s)",
                  static_cast<unsigned long long>(refused), static_cast<unsigned long long>(failed),
                  last_refusal_.c_str());
  } else {
    stat.summaryf(DiagnosticStatus::OK, "%s; %llu goals, %llu reached",
                  server_ && server_->isActive() ? "busy" : "idle", static_cast<unsigned long long>(g.received),
                  static_cast<unsigned long long>(g.succeeded));
  }
  stat.add("goals received", g.received);
  stat.add("reached", g.succeeded);
  stat.add("refused: NaN target", g.nan_target);
  stat.add("refused: bad settings or sizes", g.bad_settings);
  stat.add("refused: unknown frame", g.unknown_frame);
  stat.add("refused: no joint or grasping state", g.no_input);
  stat.add("refused or stopped: stale inputs or motors halted", g.input_fault);
  stat.add("refused: failures in a row", g.failures_in_a_row);
  stat.add("refused: outside the workspace", g.workspace);
  stat.add("refused: outside the trust region", g.trust_region);
  stat.add("best effort (unreachable)", g.unreachable);
  stat.add("preempted", g.preempted);
  stat.add("execution failed", g.execution_failed);
  stat.add("last refusal", last_refusal_);
  goals_reported_ = goals_;
}

void ToolTipController::diagnoseInputs(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  std::lock_guard<std::mutex> lock(mutex_);
  const ros::WallTime now = ros::WallTime::now();
  const double period = std::max(1e-3, (now - diag_last_).toSec());
  const double js_rate = static_cast<double>(inputs_.joint_states - inputs_reported_.joint_states) / period;
  const double js_age = wallAge(last_joint_state_wall_), gs_age = wallAge(last_grasping_state_wall_);
  const uint64_t nan = inputs_.joint_states_nan - inputs_reported_.joint_states_nan;
  const uint64_t refused_gs = inputs_.grasping_states_refused - inputs_reported_.grasping_states_refused;
  const uint64_t refused_targets = inputs_.targets_refused - inputs_reported_.targets_refused;
  if (!have_u_) {
    stat.summaryf(DiagnosticStatus::ERROR, "no joint states with the model's %zu joints yet",
                  model_ ? model_->joint_names.size() : size_t{0});
  } else if (js_age > stale_after_) {
    stat.summaryf(DiagnosticStatus::ERROR, "stale: the last joint state is %.2f s old", js_age);
  } else if (!have_p_ && !geometric_) {
    stat.summary(DiagnosticStatus::WARN, "no grasping state yet (is the learning node running?)");
  } else if (nan + refused_gs + refused_targets > 0) {
    stat.summaryf(DiagnosticStatus::WARN,
                  "refused since the last report: %llu joint states with NaN, %llu grasping states of the wrong size "
                  "or with NaN, %llu streaming targets",
                  static_cast<unsigned long long>(nan), static_cast<unsigned long long>(refused_gs),
                  static_cast<unsigned long long>(refused_targets));
  } else {
    stat.summaryf(DiagnosticStatus::OK, "joint states at %.0f Hz", js_rate);
  }
  stat.add("joint states rate [Hz, wall clock]", js_rate);
  stat.add("joint state age [s]", js_age);
  stat.add("joint states used", inputs_.joint_states);
  stat.add("joint states without the model's joints", inputs_.joint_states_other);
  stat.add("joint states refused (NaN)", inputs_.joint_states_nan);
  stat.add("grasping state age [s]", gs_age);
  stat.add("grasping states used", inputs_.grasping_states);
  stat.add("grasping states refused (size, NaN)", inputs_.grasping_states_refused);
  stat.add("streaming targets received", inputs_.targets);
  stat.add("streaming targets refused", inputs_.targets_refused);
  inputs_reported_ = inputs_;
  diag_last_ = now;
}

void ToolTipController::diagnoseSafety(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (motors_halted_) {
    stat.summary(DiagnosticStatus::ERROR, "the motors are halted: goals that move the arm are refused");
  } else if (failures_.tripped()) {
    stat.summaryf(DiagnosticStatus::ERROR,
                  "%d executed goals in a row failed: goals that move the arm are refused "
                  "until ~reset_failures",
                  failures_.consecutive());
  } else if (holds_ > holds_reported_) {
    stat.summaryf(DiagnosticStatus::WARN, "the arm was held %llu times since the last report (last: %s)",
                  static_cast<unsigned long long>(holds_ - holds_reported_), last_hold_.c_str());
  } else {
    stat.summaryf(DiagnosticStatus::OK, "%s limits; %d of %d failures in a row; streaming %s", joint_limits_.c_str(),
                  failures_.consecutive(), failures_.max(), enable_streaming_ ? "on" : "off");
  }
  stat.add("joint limits", joint_limits_);
  stat.add("motors halted", motors_halted_);
  stat.add("motors_halted received", have_motors_halted_);
  stat.add("failures in a row", failures_.consecutive());
  stat.add("max consecutive failures", failures_.max());
  stat.add("holds sent", holds_);
  stat.add("last hold", last_hold_);
  stat.add("streaming enabled", enable_streaming_);
  stat.add("joint state timeout [s]", input_limits_.joint_state_timeout);
  stat.add("grasping state timeout [s]", input_limits_.grasping_state_timeout);
  stat.add("max tip speed [m/s]", timing_.tip_speed);
  stat.add("max joint speed fraction", max_joint_speed_fraction_);
  char box[160];
  std::snprintf(box, sizeof(box), "(%.3f, %.3f, %.3f) .. (%.3f, %.3f, %.3f)", workspace_.min[0], workspace_.min[1],
                workspace_.min[2], workspace_.max[0], workspace_.max[1], workspace_.max[2]);
  stat.add("workspace [m]", box);
  stat.add("keep-out", keep_out_frame_.empty() ? std::string("none")
                                               : keep_out_frame_ + ", radius " + std::to_string(keep_out_radius_));
  stat.add("trust region", "mean +- " + std::to_string(trust_k_) + " std + " + std::to_string(trust_margin_) + " rad");
  holds_reported_ = holds_;
}

void ToolTipController::diagnoseModel(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  std::lock_guard<std::mutex> lock(mutex_);
  const double age = model_ ? fileAge(model_mtime_ns_) : -1.0;
  if (!model_) {
    stat.summaryf(DiagnosticStatus::ERROR, "no model loaded from %s", model_path_.c_str());
  } else if (!reload_error_.empty()) {
    stat.summaryf(DiagnosticStatus::WARN, "keeping the loaded model: %s", reload_error_.c_str());
  } else {
    stat.summaryf(DiagnosticStatus::OK, "%s loaded, the file is %.0f s old", model_path_.c_str(), age);
  }
  stat.add("path", model_path_);
  stat.add("file age [s]", age);
  stat.add("dim(u)", model_ ? model_->dimU() : 0);
  stat.add("dim(p)", model_ ? model_->dimP() : 0);
  stat.add("frame", model_ ? model_->frame_id : std::string());
  stat.add("mode", mode_);
  stat.add("reloads", reloads_);
  stat.add("reload failures", reload_failures_);
  stat.add("last reload error", reload_error_);
}

}  // namespace tbnpb_control
