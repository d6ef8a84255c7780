// musashi_geometric_sim: the MusashiLarm's geometric simulator, stage 1 of the method, as a node:
// the method's one geometric simulator (the chain model_frame -> tool_frame of the URDF through
// tbnpb_kinematics' KDL chain, the rigid tool of tbnpb_kinematics/rigid_tool.h: a stick at
// (l_tool, phi_tool, psi_tool) in l_hand_tool_frame, the tip 0.1 m below its end; the same two
// pieces make_kinematic_dataset samples and the controller's geometric model plans with). It has
// the services of the physical simulators that collect_data uses, so that the same collection
// runs on it; moves are instantaneous and exact (no muscles, no sag, no time).
//
// Publishes   joint_states (sensor_msgs/JointState, every movable joint; remap to
//             /musashi/joint_states) and tbnpb_sim/ground_truth/tool_tip at ~publish_rate, and
//             tbnpb_sim/ground_truth/grasp_state (latched)
// Services    ~set_grasp_state (geometric grasps; free ones belong to the musculoskeletal
//             simulator), ~move_and_settle (joint targets within the limits), ~reset, ~pause
//             (accepted: there is no time to stop)
// Parameters  robot_description (or ~robot_description), ~initial_positions, ~l_tool, ~phi_tool,
//             ~psi_tool, ~tool_frame (l_hand_tool_frame), ~model_frame (base_link), ~hang (0.1 m),
//             ~publish_rate (10 Hz), ~diagnostic_period [s, wall] (1)
// Diagnostics /diagnostics: the service calls (rate, age of the last, refused by service), the
//             grasp in use, the moves made and the joint states published
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/PointStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_srvs/SetBool.h>
#include <std_srvs/Trigger.h>
#include <tbnpb_msgs/MoveAndSettle.h>
#include <tbnpb_msgs/SetGraspState.h>

#include <atomic>
#include <cmath>
#include <memory>
#include <mutex>

#include "tbnpb_common/input_stats.h"
#include "tbnpb_kinematics/chain_kinematics.h"
#include "tbnpb_kinematics/rigid_tool.h"
#include "tbnpb_kinematics/tree_kinematics.h"
#include "tbnpb_sim/duster.h"
#include "tbnpb_sim/sim_diagnostics.h"
#include "tbnpb_sim/sim_ros.h"

namespace tbnpb_sim {

class GeometricSimNode {
 public:
  GeometricSimNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh), diag_(nh, pnh) {
    std::string urdf;
    if (!pnh_.getParam("robot_description", urdf) && !nh_.getParam("robot_description", urdf)) {
      throw std::runtime_error("need the URDF on 'robot_description' (or '~robot_description')");
    }
    kin_ = std::make_unique<tbnpb_kinematics::TreeKinematics>(urdf);
    std::string tool_frame;
    double rate = 10.0;
    pnh_.param<std::string>("tool_frame", tool_frame, "l_hand_tool_frame");
    pnh_.param<std::string>("model_frame", model_frame_, "base_link");
    pnh_.param("hang", hang_, 0.1);
    pnh_.param("publish_rate", rate, 10.0);
    if (!(rate > 0)) throw std::runtime_error("'~publish_rate' must be > 0");
    if (!(std::isfinite(hang_) && hang_ >= 0)) throw std::runtime_error("'~hang' must be a length >= 0 [m]");
    // the tip's chain: every movable joint between the two frames, read from the arm's posture
    const std::vector<std::string> chain_joints =
        tbnpb_kinematics::ChainKinematics::movableJoints(urdf, model_frame_, tool_frame);
    chain_ = std::make_unique<tbnpb_kinematics::ChainKinematics>(urdf, model_frame_, tool_frame, chain_joints);
    for (const auto& name : chain_joints) {
      chain_of_q_.push_back(kin_->jointIndex(name));
      if (chain_of_q_.back() < 0) throw std::runtime_error("the chain's joint " + name + " is not a joint of the tree");
    }
    initial_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(kin_->joints().size()));
    std::map<std::string, double> init;
    pnh_.getParam("initial_positions", init);
    for (const auto& kv : init) {
      const int j = kin_->jointIndex(kv.first);
      if (j < 0) throw std::runtime_error("~initial_positions: unknown joint " + kv.first);
      initial_[j] = kv.second;
    }
    pnh_.param("l_tool", initial_grasp_.l_tool, 0.5);
    pnh_.param("phi_tool", initial_grasp_.phi_tool, 0.5236);
    pnh_.param("psi_tool", initial_grasp_.psi_tool, 0.0);
    const std::string why = validateGrasp(DusterParams(), initial_grasp_);
    if (!why.empty()) throw std::runtime_error("the initial grasp: " + why);
    q_ = initial_;
    grasp_ = initial_grasp_;

    js_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 10);
    tip_pub_ = nh_.advertise<geometry_msgs::PointStamped>("tbnpb_sim/ground_truth/tool_tip", 10);
    grasp_pub_ = nh_.advertise<tbnpb_msgs::GraspState>("tbnpb_sim/ground_truth/grasp_state", 1, true);
    srvs_.push_back(pnh_.advertiseService("set_grasp_state", &GeometricSimNode::setGrasp, this));
    srvs_.push_back(pnh_.advertiseService("move_and_settle", &GeometricSimNode::moveAndSettle, this));
    srvs_.push_back(pnh_.advertiseService("reset", &GeometricSimNode::reset, this));
    srvs_.push_back(pnh_.advertiseService("pause", &GeometricSimNode::pause, this));
    timer_ = nh_.createWallTimer(ros::WallDuration(1.0 / rate), [this](const ros::WallTimerEvent&) {
      std::lock_guard<std::mutex> lock(mutex_);
      publish();
    });
    diag_.add("simulator", this, &GeometricSimNode::diagnose);
    diag_timer_ = tbnpb_common::reportOnWallClock(nh_, pnh_, diag_);
    std::lock_guard<std::mutex> lock(mutex_);
    publish();
    ROS_INFO("musashi_geometric_sim: %zu joints, a rigid stick in %s, grasp %s", kin_->joints().size(),
             tool_frame.c_str(), grasp_.label().c_str());
  }

 private:
  Eigen::Vector3d tip() const {
    Eigen::VectorXd u(static_cast<Eigen::Index>(chain_of_q_.size()));
    for (size_t i = 0; i < chain_of_q_.size(); ++i) u[static_cast<Eigen::Index>(i)] = q_[chain_of_q_[i]];
    tbnpb_kinematics::RigidTool tool;
    tool.l_tool = grasp_.l_tool;
    tool.phi_tool = grasp_.phi_tool;
    tool.psi_tool = grasp_.psi_tool;
    tool.hang = hang_;
    return tbnpb_kinematics::rigidToolTip(*chain_, u, tool);
  }

  void publish() {
    const ros::Time now = ros::Time::now();
    sensor_msgs::JointState js;
    js.header.stamp = now;
    for (size_t j = 0; j < kin_->joints().size(); ++j) {
      js.name.push_back(kin_->joints()[j].name);
      js.position.push_back(q_[static_cast<Eigen::Index>(j)]);
    }
    js_pub_.publish(js);
    ++joint_states_sent_;
    geometry_msgs::PointStamped p;
    p.header.stamp = now;
    p.header.frame_id = model_frame_;
    const Eigen::Vector3d x = tip();
    p.point.x = x.x();
    p.point.y = x.y();
    p.point.z = x.z();
    tip_pub_.publish(p);
    tbnpb_msgs::GraspState g = toMsg(grasp_);
    g.header.stamp = now;
    grasp_pub_.publish(g);
  }

  bool setGrasp(tbnpb_msgs::SetGraspState::Request& req, tbnpb_msgs::SetGraspState::Response& res) {
    calls_.received();
    if (!req.grasp_name.empty()) {
      res.success = false;
      res.message = "the geometric simulator holds a rigid stick at (l_tool, phi_tool, psi_tool); free grasps like '" +
                    req.grasp_name + "' are the musculoskeletal simulator's";
      calls_.refused("set_grasp_state", res.message);
      return true;
    }
    if (!req.tool_type.empty() && req.tool_type != "normal") {
      res.success = false;
      res.message = "the geometric simulator's tool is a rigid stick (normal), not '" + req.tool_type + "'";
      calls_.refused("set_grasp_state", res.message);
      return true;
    }
    GraspState g;
    g.l_tool = req.l_tool;
    g.phi_tool = req.phi_tool;
    g.psi_tool = req.psi_tool;
    res.message = validateGrasp(DusterParams(), g);
    res.success = res.message.empty();
    if (res.success) {
      std::lock_guard<std::mutex> lock(mutex_);
      grasp_ = g;
      publish();
      res.message = "grasp set to " + g.label();
    } else {
      calls_.refused("set_grasp_state", res.message);
    }
    return true;
  }

  bool moveAndSettle(tbnpb_msgs::MoveAndSettle::Request& req, tbnpb_msgs::MoveAndSettle::Response& res) {
    calls_.received();
    std::string why;
    if (req.joint_names.empty() || req.joint_names.size() != req.positions.size()) {
      why = "need as many positions as joint names (and at least one)";
    } else if (!(std::isfinite(req.move_time) && std::isfinite(req.settle_time) && req.move_time > 0 &&
                 req.settle_time >= 0)) {
      why = "need move_time > 0 and settle_time >= 0";
    }
    Eigen::VectorXd q;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      q = q_;
    }
    for (size_t i = 0; why.empty() && i < req.joint_names.size(); ++i) {
      const int j = kin_->jointIndex(req.joint_names[i]);
      if (j < 0) {
        why = "unknown joint '" + req.joint_names[i] + "'";
      } else if (!std::isfinite(req.positions[i]) || !kin_->joints()[j].contains(req.positions[i])) {
        why = req.joint_names[i] + ": " + std::to_string(req.positions[i]) + " rad is NaN or beyond its limits";
      } else {
        q[j] = req.positions[i];
      }
    }
    if (!why.empty()) {
      res.success = false;
      res.message = "cannot move: " + why;
      calls_.refused("move_and_settle", res.message);
      return true;
    }
    ++moves_;
    std::lock_guard<std::mutex> lock(mutex_);
    q_ = q;
    publish();
    const Eigen::Vector3d x = tip();
    res.tip.header.stamp = ros::Time::now();
    res.tip.header.frame_id = model_frame_;
    res.tip.point.x = x.x();
    res.tip.point.y = x.y();
    res.tip.point.z = x.z();
    res.residual_motion = 0.0;  // a rigid, kinematic tool is at rest at once
    res.grasp = toMsg(grasp_);
    res.grasp.header.stamp = res.tip.header.stamp;
    res.clamped = false;
    res.success = true;
    res.message = "at the posture (geometric: no motion, no settling)";
    return true;
  }

  bool reset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    q_ = initial_;
    grasp_ = initial_grasp_;
    publish();
    res.success = true;
    res.message = "back to the initial posture and grasp";
    return true;
  }

  bool pause(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
    res.success = true;
    res.message = std::string(req.data ? "paused" : "running") + " (the geometric simulator has no time to stop)";
    return true;
  }

  // ---- diagnostics (a spinner thread, on a wall timer) ----
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    const tbnpb_common::InputStats::Window w = calls_.window();
    using diagnostic_msgs::DiagnosticStatus;
    if (!calls_.summarizeRefusals(stat, w)) {
      stat.summaryf(DiagnosticStatus::OK, "%llu moves", static_cast<unsigned long long>(moves_.load()));
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stat.add("grasp", grasp_.label());
    }
    stat.add("moves", moves_.load());
    stat.add("joint states published", joint_states_sent_.load());
    calls_.add(stat, w);
  }

  ros::NodeHandle nh_, pnh_;
  diagnostic_updater::Updater diag_;
  ros::WallTimer diag_timer_;
  tbnpb_common::InputStats calls_{"service call", {"set_grasp_state", "move_and_settle"}};
  std::atomic<uint64_t> moves_{0}, joint_states_sent_{0};
  std::unique_ptr<tbnpb_kinematics::TreeKinematics> kin_;
  std::unique_ptr<tbnpb_kinematics::ChainKinematics> chain_;
  std::vector<int> chain_of_q_;  // per joint of the chain: its index in q_
  double hang_ = 0.1;
  std::string model_frame_;
  Eigen::VectorXd initial_, q_;
  GraspState initial_grasp_, grasp_;
  std::mutex mutex_;
  ros::Publisher js_pub_, tip_pub_, grasp_pub_;
  ros::WallTimer timer_;
  std::vector<ros::ServiceServer> srvs_;
};

}  // namespace tbnpb_sim

int main(int argc, char** argv) {
  ros::init(argc, argv, "musashi_geometric_sim");
  try {
    tbnpb_sim::GeometricSimNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::AsyncSpinner spinner(2);
    spinner.start();
    ros::waitForShutdown();
  } catch (const std::exception& e) {
    ROS_FATAL("musashi_geometric_sim: %s", e.what());
    std::fprintf(stderr, "musashi_geometric_sim: %s\n", e.what());
    return 1;
  }
  return 0;
}
