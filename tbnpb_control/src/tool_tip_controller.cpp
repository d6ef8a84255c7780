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

// A modification time [ns since the epoch] as seconds before now.
double fileAge(int64_t mtime_ns) {
  const int64_t now =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  return 1e-9 * static_cast<double>(now - mtime_ns);
}

}  // namespace

ToolTipController::ToolTipController(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh),
      pnh_(pnh),
      opts_(ControllerOptions::fromParams(pnh)),
      tf_listener_(tf_),
      diag_(nh, pnh, ros::this_node::getName()),
      lock_step_(nh) {
  const std::string invalid = opts_.validate();
  if (!invalid.empty()) throw std::runtime_error(invalid);
  defaults_ = opts_.optimizer();
  tool_.l_tool = opts_.geometric_l_tool;
  tool_.phi_tool = opts_.geometric_phi_tool;
  tool_.psi_tool = opts_.geometric_psi_tool;
  timing_.tip_speed = opts_.max_tip_speed;
  timing_.min_duration = opts_.trajectory_duration;
  input_limits_ = opts_.inputLimits();
  failures_ = FailureGuard(opts_.max_consecutive_failures);
  enable_streaming_ = opts_.enable_streaming;
  workspace_ = opts_.workspaceBox();  // the tool tip's box in the model's frame; the keep-out through tf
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

  command_pub_ =
      tbnpb_common::PassOnPublisher(nh_.advertise<trajectory_msgs::JointTrajectory>("command", 1), "command");
  arrival_tests_ = tbnpb_common::HandOff(lock_step_.acker("joint_states"));
  // no Nagle delay: in lock step the simulator waits for each joint state to be processed
  js_sub_ = lock_step_.subscribe(nh_, "joint_states", 10, "joint_states", &ToolTipController::onJointState, this,
                                 ros::TransportHints().tcpNoDelay());
  state_sub_ =
      lock_step_.subscribe(nh_, "grasping_state", 1, "grasping_state", &ToolTipController::onGraspingState, this);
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
  reload_timer_ = nh_.createWallTimer(ros::WallDuration(opts_.model_check_period), [this](const ros::WallTimerEvent&) {
    std::string e;
    if (!reloadModel(e)) ROS_WARN_THROTTLE(10.0, "tool_tip_controller: keeping the current model: %s", e.c_str());
  });
  stream_timer_ = nh_.createTimer(ros::Duration(1.0 / opts_.stream_rate), &ToolTipController::onStream, this);

  diag_.setHardwareID(ros::this_node::getName());
  diag_.add("goals", this, &ToolTipController::diagnoseGoals);
  diag_.add("inputs", this, &ToolTipController::diagnoseInputs);
  diag_.add("model", this, &ToolTipController::diagnoseModel);
  diag_.add("safety", this, &ToolTipController::diagnoseSafety);
  diag_timer_ = nh_.createWallTimer(ros::WallDuration(diag_.getPeriod()),
                                    [this](const ros::WallTimerEvent&) { diag_.force_update(); });

  // goals stamped with the experiment's time take part in lock step (tbnpb_common::LockStep::goals)
  server_ = std::make_unique<actionlib::SimpleActionServer<tbnpb_msgs::ReachToolTipAction>>(
      pnh_, "reach",
      lock_step_.goals<Goal>(
          pnh_.resolveName("reach"), [](const Goal& g) { return g.target.header.stamp; },
          [this](const tbnpb_msgs::ReachToolTipGoalConstPtr& g) { execute(g); }),
      false);
  server_->start();
  ROS_INFO("tool_tip_controller: model %s, %zu joints, frame %s, mode %s%s", opts_.model_path.c_str(),
           model_->joint_names.size(), model_->frame_id.c_str(), opts_.mode.c_str(),
           geometric_ ? (", tool frame " + opts_.tool_frame).c_str() : "");
}

void ToolTipController::readLimits() {
  std::string xml;
  if (!nh_.getParam("robot_description", xml)) {
    if (opts_.mode == "geometric") throw std::runtime_error("the geometric mode needs robot_description");
    ROS_WARN("tool_tip_controller: no robot_description: commands are not bounded by joint limits");
    return;
  }
  if (opts_.mode == "geometric") {
    geometric_ = std::make_unique<GeometricModel>(xml, model_->frame_id, opts_.tool_frame, model_->joint_names);
    for (const auto& [name, position] : opts_.geometric_fixed_joints) {
      if (!std::isfinite(position) || !geometric_->setHeldJoint(name, position)) {
        throw std::runtime_error("'~geometric_fixed_joints': " + name + " is not a joint of the chain " +
                                 model_->frame_id + " -> " + opts_.tool_frame +
                                 " outside u, or its position is not finite");
      }
    }
  } else if (!opts_.geometric_fixed_joints.empty()) {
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
  const bool soft = opts_.joint_limits == "soft";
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
    joint_speed_[i] = opts_.max_joint_speed_fraction * (joint.velocity > 0 ? joint.velocity : 1.0);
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
    trust_ = TrustRegion::fromModel(*model_, opts_.trust_region_k, opts_.trust_region);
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
  if (stat(opts_.model_path.c_str(), &st) != 0) return failed("cannot read " + opts_.model_path);
  const int64_t mtime = int64_t(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (model_ && mtime == model_mtime_ns_) {
      reload_error_.clear();
      return true;
    }
  }
  try {
    auto m = std::make_shared<const tbnpb::TbnpbModel>(tbnpb::loadModel(opts_.model_path));
    if (m->joint_names.empty()) return failed("model " + opts_.model_path + " has no joint names");
    std::lock_guard<std::mutex> lock(mutex_);
    // The limits, the geometric chain and the commands were set up for the first model's
    // joints and frame: a model of another robot needs a restart.
    if (model_ && (m->joint_names != model_->joint_names || m->frame_id != model_->frame_id)) {
      const std::string why = "model " + opts_.model_path + " names other joints or another frame than the loaded one";
      if (why != reload_error_) ++reload_failures_;
      reload_error_ = error = why;
      return false;
    }
    if (model_) {
      ROS_INFO_THROTTLE(10.0, "tool_tip_controller: reloaded %s", opts_.model_path.c_str());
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
  std::lock_guard<std::mutex> lock(mutex_);
  joint_states_.received();
  const auto& names = model_->joint_names;
  VectorD u(static_cast<Eigen::Index>(names.size()));
  // the joints' largest speed, for arrival at rest (-1 when the joint states carry no velocities)
  const bool with_velocity = msg->velocity.size() == msg->name.size();
  double speed = with_velocity ? 0.0 : -1.0;
  for (size_t j = 0; j < names.size(); ++j) {
    const auto it = std::find(msg->name.begin(), msg->name.end(), names[j]);
    if (it == msg->name.end() || msg->position.size() != msg->name.size()) {  // another joint group
      joint_states_.refused(kOtherJoints, "no " + names[j]);
      return;
    }
    const size_t k = static_cast<size_t>(it - msg->name.begin());
    u[static_cast<Eigen::Index>(j)] = msg->position[k];
    if (with_velocity) speed = std::max(speed, std::abs(msg->velocity[k]));
  }
  if (!u.allFinite()) {
    joint_states_.refused(kNaN, "NaN in the joint states");
    ROS_WARN_THROTTLE(5.0, "tool_tip_controller: NaN in the joint states; ignored");
    return;
  }
  joint_states_.used();
  // a real PR2 reports its continuous joints unwrapped: u as the model was trained on it
  u_cur_ = wrap_.empty() ? u : wrap_.wrap(u);
  have_u_ = true;
  speed_ = speed;
  joint_state_stamp_ = msg->header.stamp;
  if (awaiting_arrival_) arrival_tests_.push(msg->header.stamp);  // a goal's arrival test takes it on
  if (geometric_) {
    for (const auto& held : geometric_->heldJoints()) {
      if (opts_.geometric_fixed_joints.count(held)) continue;  // held where ~geometric_fixed_joints says
      const auto it = std::find(msg->name.begin(), msg->name.end(), held);
      if (it != msg->name.end())
        geometric_->setHeldJoint(held, msg->position[static_cast<size_t>(it - msg->name.begin())]);
    }
  }
}

void ToolTipController::onGraspingState(const tbnpb_msgs::GraspingState::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  grasping_states_.received();
  VectorD p = Eigen::Map<const VectorD>(msg->p.data(), static_cast<Eigen::Index>(msg->p.size()));
  if (p.size() != model_->dimP() || !p.allFinite()) {
    grasping_states_.refused(
        kSizeOrNaN, std::to_string(msg->p.size()) + " values, the model takes " + std::to_string(model_->dimP()));
    ROS_WARN_THROTTLE(5.0, "tool_tip_controller: a grasping state with %zu values (the model takes %d); ignored",
                      msg->p.size(), model_->dimP());
    return;
  }
  grasping_states_.used();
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

std::string ToolTipController::inputFaultNow(bool time_stands, bool needs_p, bool motors) {
  std::lock_guard<std::mutex> lock(mutex_);
  InputState in;
  in.motors_halted = motors && motors_halted_;
  InputLimits limits = input_limits_;
  // In a lock-step graph the simulator stands while the nodes work (a goal stamped or not): a
  // wall-clock age says nothing there.
  if (time_stands || lock_step_.enabled()) {
    limits.joint_state_timeout = limits.grasping_state_timeout = 0;
  } else {
    in.joint_state_age = joint_states_.usedAge();
    in.grasping_state_age = grasping_states_.usedAge();
  }
  return inputFault(in, limits, needs_p);
}

void ToolTipController::onTarget(const geometry_msgs::PointStamped::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  targets_.received();
  if (!enable_streaming_) {
    targets_.refused(kStreamingOff, "streaming is off (~enable_streaming)");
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

// ---- a goal (the action server's thread) ----

void ToolTipController::execute(const tbnpb_msgs::ReachToolTipGoalConstPtr& goal) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++goals_.received;
  }
  GoalRun run;
  // An experiment in lock step stamps the target with the time it sent the goal; simulated time
  // stands there until the goal is processed (the joint states up to that time are in: the
  // simulator sent them, and waited for them to be processed, before the ground truth the
  // experiment decided on).
  run.sent = goal->target.header.stamp;
  run.time_stands = lock_step_.stands(run.sent);
  Result res;
  res.estimated_tip.header.stamp = run.time_stands ? run.sent : ros::Time::now();
  Step refusal = checkGoal(*goal);
  if (!refusal) refusal = startFrom(*goal, run);
  if (!refusal) refusal = targetInModelFrame(*goal, run);
  if (!refusal) refusal = solve(run);
  if (refusal) return abort(res, *refusal);
  fillResult(run, res);
  if (run.plan.r.stop_reason == StopReason::kPreempted) return endPreempted(res);
  refusal = checkPlan(run);
  if (refusal) return abort(res, *refusal);
  if (goal->execute && !executeMotion(run, res)) return;
  finishGoal(run, goal->execute, res);
}

ToolTipController::Step ToolTipController::checkGoal(const Goal& goal) {
  const auto& t = goal.target.point;
  if (!std::isfinite(t.x) || !std::isfinite(t.y) || !std::isfinite(t.z)) {
    return Refusal{Result::INVALID_GOAL, "the target contains NaN or Inf", &GoalCounts::nan_target};
  }
  return std::nullopt;
}

ToolTipController::Step ToolTipController::startFrom(const Goal& goal, GoalRun& run) {
  // The model file as it is when the goal starts, not as the wall-clock check last saw it: in
  // lock step every sample before the goal's time has been processed (and a weight update
  // written) before the goal was sent, so the run does not depend on when the timer fired.
  {
    std::string e;
    if (!reloadModel(e)) ROS_WARN_THROTTLE(10.0, "tool_tip_controller: keeping the current model: %s", e.c_str());
  }
  bool have_u, have_p, tripped;
  int in_a_row;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    run.model = model_;
    run.solver = makeSolver();  // (the baseline's chain is copied: joint states update its held joints)
    have_u = have_u_;
    have_p = have_p_;
    run.u_cur = u_cur_;
    if (run.model) run.p = have_p_ ? p_ : VectorD::Zero(run.model->dimP());
    run.wrap = wrap_;
    tripped = failures_.tripped();
    in_a_row = failures_.consecutive();
  }
  if (!have_u) return Refusal{Result::INVALID_GOAL, "no joint states of the model's joints yet", &GoalCounts::no_input};
  if (!have_p && run.solver->needsGraspingState()) {
    return Refusal{Result::NO_GRASPING_STATE, "no grasping state yet (is the learning node running?)",
                   &GoalCounts::no_input};
  }
  if (!run.model) return Refusal{Result::NO_MODEL, "no model", &GoalCounts::no_input};
  // The safety's refusals before planning: stale inputs (every goal: the plan starts from them);
  // halted motors and too many failures in a row (goals that would move the arm).
  const std::string fault = inputFaultNow(run.time_stands, run.solver->needsGraspingState(), goal.execute);
  if (!fault.empty()) {
    const int code = fault.find("joint state") != std::string::npos ? Result::INVALID_GOAL
                     : fault.find("grasping") != std::string::npos  ? Result::NO_GRASPING_STATE
                                                                    : Result::EXECUTION_FAILED;
    return Refusal{code, "refused: " + fault, &GoalCounts::input_fault};
  }
  if (goal.execute && tripped) {
    return Refusal{Result::EXECUTION_FAILED,
                   "refused: " + std::to_string(in_a_row) +
                       " executed goals in a row failed (~max_consecutive_failures); call ~reset_failures once the "
                       "arm is fit to move",
                   &GoalCounts::failures_in_a_row};
  }
  std::string why;
  if (!configure(goal, run.model->dimU(), run.config, why)) {
    return Refusal{Result::INVALID_GOAL, why, &GoalCounts::bad_settings};
  }
  if (!run.wrap.empty() && run.config.reference.size() == run.wrap.size()) {
    run.config.reference = run.wrap.wrap(run.config.reference);
  }
  return std::nullopt;
}

std::unique_ptr<TipSolver> ToolTipController::makeSolver() const {
  if (geometric_) return std::make_unique<GeometricSolver>(*geometric_, tool_, kTipPathSegments);
  return std::make_unique<TbnpbSolver>(model_, trust_, kTipPathSegments);
}

ToolTipController::Step ToolTipController::targetInModelFrame(const Goal& goal, GoalRun& run) {
  const auto& t = goal.target;
  const std::string& frame = run.model->frame_id;
  geometry_msgs::PointStamped target;
  try {
    target = t.header.frame_id.empty() || t.header.frame_id == frame ? t : tf_.transform(t, frame, ros::Duration(0.5));
  } catch (const tf2::TransformException& e) {
    return Refusal{Result::TF_ERROR,
                   "cannot transform the target from '" + t.header.frame_id + "' to '" + frame + "': " + e.what(),
                   &GoalCounts::unknown_frame};
  }
  run.x_ref = Eigen::Vector3d(target.point.x, target.point.y, target.point.z);
  std::string why;
  // (while simulated time stands, tf gets nothing newer: no wait)
  if (!workspaceIn(frame, !run.time_stands, run.workspace, why)) {
    return Refusal{Result::TF_ERROR, why, &GoalCounts::unknown_frame};
  }
  why = run.workspace.violation(run.x_ref, "the target");
  if (!why.empty()) return Refusal{Result::INVALID_GOAL, "refused: " + why, &GoalCounts::workspace};
  return std::nullopt;
}

ToolTipController::Step ToolTipController::solve(GoalRun& run) {
  const std::string& frame = run.model->frame_id;
  try {
    run.plan = run.solver->solve(run.u_cur, run.p, run.x_ref, run.config, [&](const IterationReport& it) {
      tbnpb_msgs::ReachToolTipFeedback fb;
      fb.iteration = static_cast<uint32_t>(it.iteration);
      fb.loss = it.loss;
      fb.estimated_tip.header.frame_id = frame;
      fb.estimated_tip.header.stamp = ros::Time::now();
      fb.estimated_tip.point.x = it.tip[0];
      fb.estimated_tip.point.y = it.tip[1];
      fb.estimated_tip.point.z = it.tip[2];
      server_->publishFeedback(fb);
      return !server_->isPreemptRequested() && ros::ok();
    });
  } catch (const std::invalid_argument& e) {
    return Refusal{Result::INVALID_GOAL, e.what(), &GoalCounts::bad_settings};
  }
  return std::nullopt;
}

void ToolTipController::fillResult(const GoalRun& run, Result& res) const {
  const OptimizerResult& r = run.plan.r;
  res.joint_names = run.model->joint_names;
  res.command.assign(r.u.data(), r.u.data() + r.u.size());
  res.estimated_tip.header.frame_id = run.model->frame_id;
  if (!run.time_stands) res.estimated_tip.header.stamp = ros::Time::now();
  res.estimated_tip.point.x = r.tip[0];
  res.estimated_tip.point.y = r.tip[1];
  res.estimated_tip.point.z = r.tip[2];
  res.final_loss = r.loss;
  res.tip_error = r.tip_error;
  res.iterations = static_cast<uint32_t>(r.iterations);
}

ToolTipController::Step ToolTipController::checkPlan(const GoalRun& run) const {
  // The plan's safety (the result keeps the plan): trusted by its solver (the network only near its
  // training postures), the estimated tip and its path within the workspace.
  std::string why = run.solver->untrusted(run.plan.r.u, run.model->joint_names);
  if (!why.empty()) {
    return Refusal{Result::UNREACHABLE, "refused: the plan leaves the trust region: " + why, &GoalCounts::trust_region};
  }
  why = planOutside(run.workspace, run.plan);
  if (!why.empty()) return Refusal{Result::UNREACHABLE, "refused: " + why, &GoalCounts::workspace};
  return std::nullopt;
}

bool ToolTipController::executeMotion(GoalRun& run, Result& res) {
  const VectorD& u = run.plan.r.u;
  run.timing = trajectoryTiming(u - run.u_cur, pathLength(run.plan.path), timing_);
  if (run.time_stands) {
    std::lock_guard<std::mutex> lock(mutex_);
    awaiting_arrival_ = true;  // from here on the joint states are the arrival test's
  }
  send(run.model->joint_names, u, run.timing.duration, run.time_stands ? run.sent : ros::Time());
  ros::Time arrived;  // while simulated time stands: the joint state that decided the arrival
  const bool ok = waitArrival(u, res, arrived);
  if (run.time_stands) res.estimated_tip.header.stamp = arrived;
  if (!ok) return false;
  std::lock_guard<std::mutex> lock(mutex_);
  failures_.success();
  return true;
}

void ToolTipController::finishGoal(const GoalRun& run, bool executed, Result& res) {
  const OptimizerResult& r = run.plan.r;
  const bool reached = r.tip_error <= opts_.goal_tolerance;
  res.success = reached;
  res.error_code = reached ? Result::SUCCESS : Result::UNREACHABLE;
  char msg[240];
  char motion[96] = "";
  if (executed) {
    std::snprintf(motion, sizeof(motion), ", executed in %.2f s (%s; the tip's estimated path %.0f mm)",
                  run.timing.duration, run.timing.limited_by, 1e3 * run.timing.tip_travel);
  }
  std::snprintf(msg, sizeof(msg), "%s: estimated tip error %.1f mm after %d iterations (%s)%s",
                reached ? "reached" : "best effort", 1e3 * r.tip_error, r.iterations, run.plan.stopped.c_str(), motion);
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
}

void ToolTipController::abort(Result& res, const Refusal& refusal) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++(goals_.*refusal.counter);
    last_refusal_ = refusal.why;
  }
  res.success = false;
  res.error_code = refusal.code;
  res.message = refusal.why;
  ROS_WARN("tool_tip_controller: goal aborted: %s", refusal.why.c_str());
  server_->setAborted(res, refusal.why);
}

void ToolTipController::endPreempted(Result& res) {
  res.success = false;
  res.error_code = Result::PREEMPTED;
  res.message = "preempted after " + std::to_string(res.iterations) + " iterations";
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++goals_.preempted;
  }
  server_->setPreempted(res, res.message);
}

bool ToolTipController::workspaceIn(const std::string& frame, bool wait, Workspace& w, std::string& why) {
  w = workspace_;
  w.keep_out.clear();
  if (opts_.keep_out_frame.empty()) return true;
  try {
    geometry_msgs::TransformStamped tf;
    try {
      tf = tf_.lookupTransform(frame, opts_.keep_out_frame, ros::Time(0));
    } catch (const tf2::TransformException&) {
      if (!wait) throw;  // (lock step: simulated time may stand while the node waits)
      tf = tf_.lookupTransform(frame, opts_.keep_out_frame, ros::Time(0), ros::Duration(0.5));
    }
    const auto& o = tf.transform.translation;
    w.keep_out.push_back({opts_.keep_out_frame, Eigen::Vector3d(o.x, o.y, o.z), opts_.keep_out_radius});
    return true;
  } catch (const tf2::TransformException& e) {
    why = "cannot place the keep-out about '" + opts_.keep_out_frame + "' in '" + frame + "' (set ~keep_out_frame to " +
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
      pt.time_from_start = ros::Duration(opts_.hold_duration);
      traj.points.push_back(pt);
    }
    traj.header.stamp = stamp;
    ++holds_;
    last_hold_ = why;
  }
  command_pub_.plain().publish(traj);  // (not passed on: the simulator does not wait for it)
  ROS_WARN("tool_tip_controller: holding the arm where it is (%s)", why.c_str());
}

bool ToolTipController::waitArrival(const VectorD& u, Result& res, ros::Time& at) {
  bool by_joint_states;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    by_joint_states = awaiting_arrival_;
  }
  if (by_joint_states) return waitArrivalByJointStates(u, res, at);
  at = ros::Time::now();
  const ros::Time deadline = ros::Time::now() + ros::Duration(last_duration_ + opts_.arrival_timeout);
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
  res.message = fault.empty()
                    ? "the arm did not reach the command within " +
                          std::to_string(last_duration_ + opts_.arrival_timeout) + " s; holding it where it is"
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
  const bool at_rest = opts_.rest_velocity <= 0 || speed_ < 0 || speed_ < opts_.rest_velocity;
  return have_u_ && now >= last_sent_ + ros::Duration(last_duration_) &&
         wrap_.difference(u_cur_, u).cwiseAbs().maxCoeff() < opts_.arrival_tolerance && at_rest;
}

bool ToolTipController::waitArrivalByJointStates(const VectorD& u, Result& res, ros::Time& at) {
  // waitArrival's test on each joint state, timed by their stamps (simulated time stands while
  // the goal waits); the goal goes on with the one that decides
  const ros::Time deadline = last_sent_ + ros::Duration(last_duration_ + opts_.arrival_timeout);
  enum class Outcome { kArrived, kPreempted, kTimedOut, kHalted, kStopped } outcome = Outcome::kStopped;
  std::unique_lock<std::mutex> lock(mutex_, std::defer_lock);
  while (ros::ok()) {
    if (lock.owns_lock()) lock.unlock();
    ros::Time next;
    // (a wall-clock bound, so that a preemption or a halt is seen while the simulator stands)
    const bool tested = arrival_tests_.take(next, std::chrono::milliseconds(200));
    lock.lock();
    if (!tested) {
      if (!server_->isPreemptRequested() && !motors_halted_) continue;
      at = joint_state_stamp_;
      arrival_tests_.takeAgain(at);  // the outcome goes with the last joint state
      outcome = motors_halted_ ? Outcome::kHalted : Outcome::kPreempted;
      break;
    }
    at = next;
    if (server_->isPreemptRequested()) {
      outcome = Outcome::kPreempted;
    } else if (motors_halted_) {
      outcome = Outcome::kHalted;
    } else if (arrivedAt(at, u)) {
      outcome = Outcome::kArrived;
    } else if (at > deadline) {
      outcome = Outcome::kTimedOut;
    } else {
      continue;
    }
    break;
  }
  {
    if (!lock.owns_lock()) lock.lock();
    awaiting_arrival_ = false;
    arrival_tests_.clear();  // (none while the simulator waits for `at`)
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
        res.message = "the arm did not reach the command within " +
                      std::to_string(last_duration_ + opts_.arrival_timeout) + " s; holding it where it is";
        last_refusal_ = res.message;
        break;
    }
    lock.unlock();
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
    if ((ros::Time::now() - stream_target_received_).toSec() > opts_.target_timeout) return;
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
    const TbnpbSolver solver(model, trust, kTipPathSegments);  // (streaming plans with the network in both modes)
    const TipPlan plan = solver.solve(u_cur, p, x_ref, c, nullptr);
    why = solver.untrusted(plan.r.u, model->joint_names);
    if (!why.empty()) throw std::runtime_error("the plan leaves the trust region: " + why);
    why = planOutside(workspace, plan);
    if (!why.empty()) throw std::runtime_error(why);
    send(model->joint_names, plan.r.u, trajectoryTiming(plan.r.u - u_cur, pathLength(plan.path), timing_).duration);
  } catch (const std::exception& e) {
    targets_.refused(kNotTracked, e.what());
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
  stat.add("refused since the last report", refused);
  stat.add("not executed since the last report", failed);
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
  const tbnpb_common::InputStats::Window js = joint_states_.window(), gs = grasping_states_.window(),
                                         targets = targets_.window();
  const auto total = [](const tbnpb_common::InputStats::Window& w, const char* reason) {
    const auto it = w.by_reason.find(reason);
    return it == w.by_reason.end() ? uint64_t{0} : it->second;
  };
  const uint64_t nan_total = total(js, kNaN);
  const uint64_t nan = nan_total - joint_states_nan_reported_;
  joint_states_nan_reported_ = nan_total;
  // (rates and ages of the joint and grasping states count the ones used)
  if (!have_u_) {
    stat.summaryf(DiagnosticStatus::ERROR, "no joint states with the model's %zu joints yet",
                  model_ ? model_->joint_names.size() : size_t{0});
  } else if (js.used_age > opts_.diagnostic_stale_after) {
    stat.summaryf(DiagnosticStatus::ERROR, "stale: the last joint state is %.2f s old", js.used_age);
  } else if (!have_p_ && !geometric_) {
    stat.summary(DiagnosticStatus::WARN, "no grasping state yet (is the learning node running?)");
  } else if (nan + gs.refused + targets.refused > 0) {
    stat.summaryf(DiagnosticStatus::WARN,
                  "refused since the last report: %llu joint states with NaN, %llu grasping states of the wrong size "
                  "or with NaN, %llu streaming targets",
                  static_cast<unsigned long long>(nan), static_cast<unsigned long long>(gs.refused),
                  static_cast<unsigned long long>(targets.refused));
  } else {
    stat.summaryf(DiagnosticStatus::OK, "joint states at %.0f Hz", js.used_rate);
  }
  stat.add("joint states rate [Hz, wall clock]", js.used_rate);
  stat.add("joint state age [s]", js.used_age);
  stat.add("joint states used", js.total_used);
  stat.add("joint states without the model's joints", total(js, kOtherJoints));
  stat.add("joint states refused (NaN)", nan_total);
  stat.add("grasping state age [s]", gs.used_age);
  stat.add("grasping states used", gs.total_used);
  stat.add("grasping states refused (size, NaN)", gs.total_refused);
  stat.add("streaming targets received", targets.total_received);
  stat.add("streaming targets refused", targets.total_refused);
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
    stat.summaryf(DiagnosticStatus::OK, "%s limits; %d of %d failures in a row; streaming %s",
                  opts_.joint_limits.c_str(), failures_.consecutive(), failures_.max(),
                  enable_streaming_ ? "on" : "off");
  }
  stat.add("joint limits", opts_.joint_limits);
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
  stat.add("max joint speed fraction", opts_.max_joint_speed_fraction);
  char box[160];
  std::snprintf(box, sizeof(box), "(%.3f, %.3f, %.3f) .. (%.3f, %.3f, %.3f)", workspace_.min[0], workspace_.min[1],
                workspace_.min[2], workspace_.max[0], workspace_.max[1], workspace_.max[2]);
  stat.add("workspace [m]", box);
  stat.add("keep-out", opts_.keep_out_frame.empty()
                           ? std::string("none")
                           : opts_.keep_out_frame + ", radius " + std::to_string(opts_.keep_out_radius));
  stat.add("trust region",
           "mean +- " + std::to_string(opts_.trust_region_k) + " std + " + std::to_string(opts_.trust_region) + " rad");
  holds_reported_ = holds_;
}

void ToolTipController::diagnoseModel(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  std::lock_guard<std::mutex> lock(mutex_);
  const double age = model_ ? fileAge(model_mtime_ns_) : -1.0;
  if (!model_) {
    stat.summaryf(DiagnosticStatus::ERROR, "no model loaded from %s", opts_.model_path.c_str());
  } else if (!reload_error_.empty()) {
    stat.summaryf(DiagnosticStatus::WARN, "keeping the loaded model: %s", reload_error_.c_str());
  } else {
    stat.summaryf(DiagnosticStatus::OK, "%s loaded, the file is %.0f s old", opts_.model_path.c_str(), age);
  }
  stat.add("path", opts_.model_path);
  stat.add("file age [s]", age);
  stat.add("dim(u)", model_ ? model_->dimU() : 0);
  stat.add("dim(p)", model_ ? model_->dimP() : 0);
  stat.add("frame", model_ ? model_->frame_id : std::string());
  stat.add("mode", opts_.mode);
  stat.add("reloads", reloads_);
  stat.add("reload failures", reload_failures_);
  stat.add("last reload error", reload_error_);
}

}  // namespace tbnpb_control
