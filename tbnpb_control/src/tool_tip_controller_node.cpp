// tool_tip_controller: the ReachToolTip action server, a thin ROS shell over ToolTipOptimizer.
//
// Subscribes  joint_states (the current command u), grasping_state (tbnpb_msgs/GraspingState: p),
//             ~target (geometry_msgs/PointStamped: streaming mode)
// Publishes   command (trajectory_msgs/JointTrajectory; remap to /r_arm_controller/command)
// Action      ~reach (tbnpb_msgs/ReachToolTip)
// The model comes from ~model_path (the file the learning node uses) and is reloaded when the
// file changes (checked every ~model_check_period s; point it at the learning node's
// ~adapted_model_path to follow the weight updater). The robot is whatever the model names:
// dim(u) and the joints come from the model file, the limits from robot_description.
// ~mode geometric solves with the geometric baseline instead: a rigid tool of ~geometric_l_tool /
// ~geometric_phi_tool / ~geometric_psi_tool in ~tool_frame (r_gripper_tool_frame) on the URDF's
// chain from the model frame; joints of that chain that are not in u follow their measured
// position (the PR2's torso) unless ~geometric_fixed_joints (name: position) holds them.
#include <actionlib/server/simple_action_server.h>
#include <geometry_msgs/PointStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <sys/stat.h>
#include <tbnpb_msgs/GraspingState.h>
#include <tbnpb_msgs/ReachToolTipAction.h>
#include <tbnpb_msgs/lock_step.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <trajectory_msgs/JointTrajectory.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>

#include "tbnpb_control/geometric_model.h"
#include "tbnpb_control/optimizer.h"
#include "tbnpb_learning/model_io.h"

namespace tbnpb_control {

using Result = tbnpb_msgs::ReachToolTipResult;

class ToolTipController {
 public:
  ToolTipController(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh), tf_listener_(tf_) {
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
    if (!(trajectory_duration_ > 0 && goal_tolerance_ > 0 && arrival_tolerance_ > 0 && arrival_timeout_ > 0 &&
          stream_rate > 0 && rest_velocity_ >= 0 && std::isfinite(rest_velocity_))) {
      throw std::runtime_error("durations, tolerances and ~stream_rate must be > 0, ~rest_velocity >= 0");
    }
    if (!pnh_.getParam("geometric_fixed_joints", fixed_joints_) && pnh_.hasParam("geometric_fixed_joints")) {
      throw std::runtime_error("'~geometric_fixed_joints' must map joint names to positions [rad]");
    }
    std::string error;
    if (!reloadModel(error)) throw std::runtime_error(error);
    // The optimiser's settings against the model's dim(u); goals bring their own reference.
    const std::string why = defaults_.validate(model_->dimU());
    if (!why.empty() && why.find("reference") == std::string::npos) throw std::runtime_error(why);
    readLimits();

    command_pub_ = nh_.advertise<trajectory_msgs::JointTrajectory>("command", 1);
    joint_state_ack_ = tbnpb_msgs::LockStepAcker(nh_, "joint_states");
    // no Nagle delay: in lock step the simulator waits for each joint state to be processed
    js_sub_ =
        nh_.subscribe("joint_states", 10, &ToolTipController::onJointState, this, ros::TransportHints().tcpNoDelay());
    state_sub_ = nh_.subscribe("grasping_state", 1, &ToolTipController::onGraspingState, this);
    target_sub_ = pnh_.subscribe("target", 1, &ToolTipController::onTarget, this);
    double check_period = 1.0;
    pnh_.param("model_check_period", check_period, 1.0);
    if (!(check_period > 0)) throw std::runtime_error("'~model_check_period' must be > 0 [s]");
    reload_timer_ = nh_.createWallTimer(ros::WallDuration(check_period), [this](const ros::WallTimerEvent&) {
      std::string e;
      if (!reloadModel(e)) ROS_WARN_THROTTLE(10.0, "tool_tip_controller: keeping the current model: %s", e.c_str());
    });
    stream_timer_ = nh_.createTimer(ros::Duration(1.0 / stream_rate), &ToolTipController::onStream, this);
    server_ = std::make_unique<actionlib::SimpleActionServer<tbnpb_msgs::ReachToolTipAction>>(
        pnh_, "reach", [this](const tbnpb_msgs::ReachToolTipGoalConstPtr& g) { execute(g); }, false);
    server_->start();
    ROS_INFO("tool_tip_controller: model %s, %zu joints, frame %s, mode %s%s", model_path_.c_str(),
             model_->joint_names.size(), model_->frame_id.c_str(), mode_.c_str(),
             geometric_ ? (", tool frame " + tool_frame_).c_str() : "");
  }

 private:
  // Joint limits of the model's joints from the URDF on robot_description (continuous joints
  // unbounded). Without a description the optimiser runs unbounded, with a warning.
  void readLimits() {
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
                                   model_->frame_id + " -> " + tool_frame_ +
                                   " outside u, or its position is not finite");
        }
      }
    } else if (!fixed_joints_.empty()) {
      ROS_WARN("tool_tip_controller: '~geometric_fixed_joints' is ignored outside the geometric mode");
    }
    const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(xml);
    if (!urdf) throw std::runtime_error("robot_description is not a valid URDF");
    const auto& names = model_->joint_names;
    lower_.resize(static_cast<Eigen::Index>(names.size()));
    upper_.resize(lower_.size());
    for (size_t j = 0; j < names.size(); ++j) {
      const urdf::JointConstSharedPtr joint = urdf->getJoint(names[j]);
      if (!joint) throw std::runtime_error("the model's joint " + names[j] + " is not in robot_description");
      const bool bounded = joint->type != urdf::Joint::CONTINUOUS && joint->limits;
      lower_[static_cast<Eigen::Index>(j)] = bounded ? joint->limits->lower : -INFINITY;
      upper_[static_cast<Eigen::Index>(j)] = bounded ? joint->limits->upper : INFINITY;
    }
  }

  bool reloadModel(std::string& error) {
    struct stat st {};
    if (stat(model_path_.c_str(), &st) != 0) {
      error = "cannot read " + model_path_;
      return false;
    }
    const int64_t mtime = int64_t(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
    if (model_ && mtime == model_mtime_ns_) return true;
    try {
      auto m = std::make_shared<const tbnpb::TbnpbModel>(tbnpb::loadModel(model_path_));
      if (m->joint_names.empty()) {
        error = "model " + model_path_ + " has no joint names";
        return false;
      }
      // The limits, the geometric chain and the commands were set up for the first model's
      // joints and frame: a model of another robot needs a restart.
      if (model_ && (m->joint_names != model_->joint_names || m->frame_id != model_->frame_id)) {
        error = "model " + model_path_ + " names other joints or another frame than the loaded one";
        return false;
      }
      std::lock_guard<std::mutex> lock(mutex_);
      if (model_) ROS_INFO_THROTTLE(10.0, "tool_tip_controller: reloaded %s", model_path_.c_str());
      model_ = m;
      model_mtime_ns_ = mtime;
      return true;
    } catch (const std::exception& e) {
      error = e.what();
      return false;
    }
  }

  void onJointState(const sensor_msgs::JointState::ConstPtr& msg) {
    tbnpb_msgs::LockStepAcker::Scope processed(joint_state_ack_, msg->header.stamp);
    std::lock_guard<std::mutex> lock(mutex_);
    const auto& names = model_->joint_names;
    VectorD u(static_cast<Eigen::Index>(names.size()));
    // the joints' largest speed, for arrival at rest (-1 when the joint states carry no velocities)
    const bool with_velocity = msg->velocity.size() == msg->name.size();
    double speed = with_velocity ? 0.0 : -1.0;
    for (size_t j = 0; j < names.size(); ++j) {
      const auto it = std::find(msg->name.begin(), msg->name.end(), names[j]);
      if (it == msg->name.end() || msg->position.size() != msg->name.size()) return;  // another joint group
      const size_t k = static_cast<size_t>(it - msg->name.begin());
      u[static_cast<Eigen::Index>(j)] = msg->position[k];
      if (with_velocity) speed = std::max(speed, std::abs(msg->velocity[k]));
    }
    if (!u.allFinite()) {
      ROS_WARN_THROTTLE(5.0, "tool_tip_controller: NaN in the joint states; ignored");
      return;
    }
    u_cur_ = u;
    have_u_ = true;
    speed_ = speed;
    if (geometric_) {
      for (const auto& held : geometric_->heldJoints()) {
        if (fixed_joints_.count(held)) continue;  // held where ~geometric_fixed_joints says
        const auto it = std::find(msg->name.begin(), msg->name.end(), held);
        if (it != msg->name.end())
          geometric_->setHeldJoint(held, msg->position[static_cast<size_t>(it - msg->name.begin())]);
      }
    }
  }

  void onGraspingState(const tbnpb_msgs::GraspingState::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    VectorD p = Eigen::Map<const VectorD>(msg->p.data(), static_cast<Eigen::Index>(msg->p.size()));
    if (p.size() != model_->dimP() || !p.allFinite()) {
      ROS_WARN_THROTTLE(5.0, "tool_tip_controller: a grasping state with %zu values (the model takes %d); ignored",
                        msg->p.size(), model_->dimP());
      return;
    }
    p_ = p;
    have_p_ = true;
  }

  void onTarget(const geometry_msgs::PointStamped::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    stream_target_ = *msg;
    have_stream_target_ = true;
  }

  // The goal's optimiser settings; false and why when they are invalid.
  bool configure(const tbnpb_msgs::ReachToolTipGoal& g, int dim_u, OptimizerConfig& c, std::string& why) const {
    c = defaults_;
    try {
      c.constraint = constraintFromName(g.constraint);
    } catch (const std::invalid_argument& e) {
      why = e.what();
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

  void execute(const tbnpb_msgs::ReachToolTipGoalConstPtr& goal) {
    Result res;
    auto fail = [&](int code, const std::string& why) {
      res.success = false;
      res.error_code = code;
      res.message = why;
      ROS_WARN("tool_tip_controller: goal aborted: %s", why.c_str());
      server_->setAborted(res, why);
    };
    const auto& t = goal->target;
    if (!std::isfinite(t.point.x) || !std::isfinite(t.point.y) || !std::isfinite(t.point.z)) {
      return fail(Result::INVALID_GOAL, "the target contains NaN or Inf");
    }
    std::shared_ptr<const tbnpb::TbnpbModel> model;
    std::unique_ptr<GeometricModel> geometric;  // a copy: joint states update the held joints
    VectorD u_cur, p;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      model = model_;
      if (geometric_) geometric = std::make_unique<GeometricModel>(*geometric_);
      if (!have_u_) return fail(Result::INVALID_GOAL, "no joint states of the model's joints yet");
      if (!have_p_ && !geometric_) {
        return fail(Result::NO_GRASPING_STATE, "no grasping state yet (is the learning node running?)");
      }
      u_cur = u_cur_;
      p = have_p_ ? p_ : VectorD::Zero(model->dimP());
    }
    if (!model) return fail(Result::NO_MODEL, "no model");
    OptimizerConfig cfg;
    std::string why;
    if (!configure(*goal, model->dimU(), cfg, why)) return fail(Result::INVALID_GOAL, why);
    geometry_msgs::PointStamped target;
    try {
      target = t.header.frame_id.empty() || t.header.frame_id == model->frame_id
                   ? t
                   : tf_.transform(t, model->frame_id, ros::Duration(0.5));
    } catch (const tf2::TransformException& e) {
      return fail(Result::TF_ERROR, "cannot transform the target from '" + t.header.frame_id + "' to '" +
                                        model->frame_id + "': " + e.what());
    }
    const Eigen::Vector3d x_ref(target.point.x, target.point.y, target.point.z);
    ToolTipOptimizer opt(*model);
    OptimizerResult r;
    try {
      if (geometric) {
        // The baseline: a rigid tool on the URDF's kinematics, numerical IK.
        const IkResult ik = geometric->solve(u_cur, x_ref, tool_);
        r.u = ik.u;
        r.tip = ik.tip;
        r.tip_error = ik.tip_error;
        r.loss = ik.tip_error;
        r.iterations = ik.iterations;
        r.stop_reason = "geometric IK";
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
      }
    } catch (const std::invalid_argument& e) {
      return fail(Result::INVALID_GOAL, e.what());
    }
    res.joint_names = model->joint_names;
    res.command.assign(r.u.data(), r.u.data() + r.u.size());
    res.estimated_tip.header.frame_id = model->frame_id;
    res.estimated_tip.header.stamp = ros::Time::now();
    res.estimated_tip.point.x = r.tip[0];
    res.estimated_tip.point.y = r.tip[1];
    res.estimated_tip.point.z = r.tip[2];
    res.final_loss = r.loss;
    res.tip_error = r.tip_error;
    res.iterations = static_cast<uint32_t>(r.iterations);
    if (r.stop_reason == "preempted") {
      res.success = false;
      res.error_code = Result::PREEMPTED;
      res.message = "preempted after " + std::to_string(r.iterations) + " iterations";
      server_->setPreempted(res, res.message);
      return;
    }
    const bool reached = r.tip_error <= goal_tolerance_;
    if (goal->execute) {
      send(model->joint_names, r.u, u_cur);
      if (!waitArrival(model->joint_names, r.u, res)) return;
    }
    res.success = reached;
    res.error_code = reached ? Result::SUCCESS : Result::UNREACHABLE;
    char msg[160];
    std::snprintf(msg, sizeof(msg), "%s: estimated tip error %.1f mm after %d iterations (%s)%s",
                  reached ? "reached" : "best effort", 1e3 * r.tip_error, r.iterations, r.stop_reason.c_str(),
                  goal->execute ? ", executed" : "");
    res.message = msg;
    if (reached) {
      server_->setSucceeded(res, res.message);
    } else {
      server_->setAborted(res, res.message);
    }
  }

  void send(const std::vector<std::string>& names, const VectorD& u, const VectorD& from) {
    trajectory_msgs::JointTrajectory traj;
    traj.joint_names = names;
    trajectory_msgs::JointTrajectoryPoint pt;
    pt.positions.assign(u.data(), u.data() + u.size());
    // at least ~trajectory_duration, and slow enough for 1 rad/s on every joint
    const double d = std::max(trajectory_duration_, (u - from).cwiseAbs().maxCoeff() / 1.0);
    pt.time_from_start = ros::Duration(d);
    traj.points.push_back(pt);
    command_pub_.publish(traj);
    last_duration_ = d;
    last_sent_ = ros::Time::now();
  }

  bool waitArrival(const std::vector<std::string>&, const VectorD& u, Result& res) {
    const ros::Time deadline = ros::Time::now() + ros::Duration(last_duration_ + arrival_timeout_);
    ros::Rate rate(50);
    while (ros::ok() && ros::Time::now() < deadline) {
      if (server_->isPreemptRequested()) {
        res.success = false;
        res.error_code = Result::PREEMPTED;
        res.message = "preempted while the arm was moving";
        server_->setPreempted(res, res.message);
        return false;
      }
      {
        // arrived: the trajectory's time is over, every joint is within arrival_tolerance of the
        // command and, where the joint states give velocities, the arm is at rest (slower than
        // rest_velocity on every joint; 0 turns that test off)
        std::lock_guard<std::mutex> lock(mutex_);
        const bool at_rest = rest_velocity_ <= 0 || speed_ < 0 || speed_ < rest_velocity_;
        if (have_u_ && ros::Time::now() >= last_sent_ + ros::Duration(last_duration_) &&
            (u_cur_ - u).cwiseAbs().maxCoeff() < arrival_tolerance_ && at_rest)
          return true;
      }
      rate.sleep();
    }
    res.success = false;
    res.error_code = Result::EXECUTION_FAILED;
    res.message =
        "the arm did not reach the command within " + std::to_string(last_duration_ + arrival_timeout_) + " s";
    server_->setAborted(res, res.message);
    return false;
  }

  // Streaming: the latest ~target is tracked at ~stream_rate while no goal is active.
  void onStream(const ros::TimerEvent&) {
    geometry_msgs::PointStamped target;
    std::shared_ptr<const tbnpb::TbnpbModel> model;
    VectorD u_cur, p;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!have_stream_target_ || !have_u_ || !have_p_ || server_->isActive()) return;
      target = stream_target_;
      model = model_;
      u_cur = u_cur_;
      p = p_;
    }
    try {
      if (!target.header.frame_id.empty() && target.header.frame_id != model->frame_id) {
        target = tf_.transform(target, model->frame_id, ros::Duration(0.05));
      }
      OptimizerConfig c = defaults_;
      c.constraint = Constraint::kNone;
      const OptimizerResult r =
          ToolTipOptimizer(*model).solve(u_cur, p, Eigen::Vector3d(target.point.x, target.point.y, target.point.z), c);
      send(model->joint_names, r.u, u_cur);
    } catch (const std::exception& e) {
      ROS_WARN_THROTTLE(5.0, "tool_tip_controller: streaming target ignored: %s", e.what());
    }
  }

  ros::NodeHandle nh_, pnh_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener tf_listener_;
  std::string model_path_;
  int64_t model_mtime_ns_ = 0;  // of the loaded file [ns]
  std::shared_ptr<const tbnpb::TbnpbModel> model_;
  OptimizerConfig defaults_;
  VectorD lower_, upper_;
  double trajectory_duration_ = 2.0, goal_tolerance_ = 0.03, arrival_tolerance_ = 0.01, arrival_timeout_ = 5.0;
  double rest_velocity_ = 0.02;  // [rad/s]
  double speed_ = -1;            // the model joints' largest speed [rad/s]; -1 when not known
  ros::Time last_sent_;          // when the last trajectory went out
  double last_duration_ = 2.0;
  std::mutex mutex_;
  VectorD u_cur_, p_;
  bool have_u_ = false, have_p_ = false, have_stream_target_ = false;
  geometry_msgs::PointStamped stream_target_;
  std::string mode_ = "tbnpb", tool_frame_ = "r_gripper_tool_frame";
  RigidTool tool_;
  std::map<std::string, double> fixed_joints_;  // ~geometric_fixed_joints
  std::unique_ptr<GeometricModel> geometric_;
  ros::Publisher command_pub_;
  ros::Subscriber js_sub_, state_sub_, target_sub_;
  tbnpb_msgs::LockStepAcker joint_state_ack_;  // lock-step simulation (/tbnpb/lock_step)
  ros::WallTimer reload_timer_;
  ros::Timer stream_timer_;
  std::unique_ptr<actionlib::SimpleActionServer<tbnpb_msgs::ReachToolTipAction>> server_;
};

}  // namespace tbnpb_control

int main(int argc, char** argv) {
  ros::init(argc, argv, "tool_tip_controller");
  try {
    tbnpb_control::ToolTipController node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::AsyncSpinner spinner(2);
    spinner.start();
    ros::waitForShutdown();
  } catch (const std::exception& e) {
    ROS_FATAL("tool_tip_controller: %s", e.what());
    std::fprintf(stderr, "tool_tip_controller: %s\n", e.what());
    return 1;
  }
  return 0;
}
