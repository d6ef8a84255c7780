// pr2_sim: the PR2 + duster simulator as a ROS node: SimNode (sim_node.h: the loop, the camera,
// the ground truth, lock step, the services, the "simulation" diagnostics) over
// tbnpb_sim::Pr2Sim, and what a PR2 adds:
//
// Subscribes  r_arm_controller/command (trajectory_msgs/JointTrajectory; one without points
//             holds the arm where it is, as a PR2's trajectory controller does), ~joint_command
//             (sensor_msgs/JointState: direct position targets)
// Publishes   joint_states (the state), kinect_head/depth_registered/points
// Parameters  the physics' (sim_params.h), ~joint_state_rate [Hz] (100), ~depth_step_at_1m;
//             ~camera_thread (wall clock only, camera_thread.h: frames rendered beside the
//             physics, dropped when it cannot keep up, stamped when sent, as a Kinect's driver
//             does); ~motors: pr2_ethercat's run-stop (pr2_motors.h); pr2_sim.launch
//             interface:=robot sets all three and ~soft_limits
// Diagnostics "arm commands" (rate, age, refused by reason, clamped, holds); in "simulation",
//             the joint-state rate and with ~camera_thread the frames sent and dropped
// Lock step   the state is the joint states; it takes the commands ("command", stamped with
//             the goal's time) and the pushes
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <atomic>
#include <memory>

#include "tbnpb_common/input_stats.h"
#include "tbnpb_sim/camera_thread.h"
#include "tbnpb_sim/pr2_motors.h"
#include "tbnpb_sim/sim_node.h"
#include "tbnpb_sim/sim_params.h"

namespace tbnpb_sim {

class Pr2SimNode : public SimNode {
 public:
  Pr2SimNode(ros::NodeHandle nh, ros::NodeHandle pnh)
      : SimNode(nh, pnh,
                Options("pr2_sim", "joint_states", "joint_state_rate", "kinect_head/depth_registered/points",
                        {"command", "push"})) {
    const Pr2SimConfig config = readPr2SimConfig(pnh, seed());
    if (config.camera_thread && simTime()) {
      throw std::runtime_error("'~camera_thread' is for the wall clock (no /use_sim_time)");
    }
    try {
      model_ = std::make_unique<RobotModel>(urdf());
      sim_ = std::make_unique<Pr2Sim>(*model_, config.sim, config.duster, config.grasp);
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string("cannot build the simulation: ") + e.what());
    }
    js_pub_ = nh.advertise<sensor_msgs::JointState>("joint_states", 10);
    traj_sub_ = nh.subscribe("r_arm_controller/command", 10, &Pr2SimNode::onTrajectory, this);
    target_sub_ = pnh.subscribe("joint_command", 10, &Pr2SimNode::onTargets, this);
    if (pnh.param("motors", false)) motors_ = std::make_unique<Pr2Motors>(nh, [this] { hold(); });
    diagnostics().add("arm commands", this, &Pr2SimNode::diagnoseCommands);
    start(*sim_, config.camera);
    if (config.camera_thread) {  // last: nothing throws after it
      camera_thread_ = std::make_unique<CameraThread>(
          camera(), cameraNoise(), [this](const DepthImage& image) { sendCloud(image, ros::Time::now()); });
    }
    const GraspState& g = config.grasp;
    ROS_INFO("pr2_sim: %s control, %s duster (l %.2f m, phi %.0f deg), camera %dx%d at %.0f Hz, %s",
             config.sim.control_mode.c_str(), g.tool_type.c_str(), g.l_tool, g.phi_tool * 180 / M_PI,
             camera().params().width, camera().params().height, cameraRate(), clockName());
  }

 private:
  ros::Time publishState(const ros::Time& now) override {
    sensor_msgs::JointState js;
    js.header.stamp = now;
    for (const auto& kv : sim_->jointReadings()) {
      js.name.push_back(kv.first);
      js.position.push_back(kv.second);
      js.velocity.push_back(sim_->velocities().at(kv.first));
    }
    js_pub_.publish(js);
    if (lockStep()) last_js_ = js;
    return now;
  }

  bool republishState() override {
    if (last_js_.header.stamp.isZero()) return false;
    js_pub_.publish(last_js_);
    return true;
  }

  // ~camera_thread: the scene as it is now, rendered beside the physics
  void publishCloud(const ros::Time& now) override {
    if (!camera_thread_) return SimNode::publishCloud(now);
    camera_thread_->offer(sim_->scene(), sim_->cameraPose());
  }

  bool applyGrasp(const tbnpb_msgs::SetGraspState::Request& req, std::string& message) override {
    GraspState g = sim_->grasp();
    if (!req.tool_type.empty()) g.tool_type = req.tool_type;
    g.l_tool = req.l_tool;
    g.phi_tool = req.phi_tool;
    g.psi_tool = req.psi_tool;
    if (!sim_->setGrasp(g, message)) return false;
    message = "grasp set to " + g.label() + " (" + g.tool_type + ")";
    return true;
  }

  std::string pushMessage(const GraspState&, const GraspState& after, bool slipped) const override {
    return slipped ? "the grasp slipped to " + after.label() : "the grasp held";
  }

  // the arm stops where it is (an empty trajectory, or the motors halted)
  void hold() {
    std::lock_guard<std::mutex> lock(mutex());
    sim_->hold();
  }

  // ---- the arm commands ----

  void onTrajectory(const trajectory_msgs::JointTrajectory::ConstPtr& msg) {
    if (!msg->points.empty() && motors_ && motors_->halted()) {
      commands_.received();
      commands_.refused("motors halted", "the motors are halted");
      ROS_WARN_THROTTLE(2.0, "pr2_sim: ignoring a trajectory: the motors are halted");
    } else if (msg->points.empty()) {
      commands_.received();  // a PR2 trajectory controller's stop: the arm holds where it is
      hold();
      ++holds_;
    } else {
      Trajectory t;
      t.joints = msg->joint_names;
      for (const auto& p : msg->points) {
        t.times.push_back(p.time_from_start.toSec());
        t.positions.push_back(p.positions);
      }
      apply(t, "trajectory");
    }
    // lock step: a command passed on by the controller (stamped with the goal's time) has arrived
    if (lockStep()) lockStep()->ack("command", msg->header.stamp);
  }

  void onTargets(const sensor_msgs::JointState::ConstPtr& msg) {
    apply({msg->name, {0.0}, {msg->position}}, "joint command");
  }

  void apply(const Trajectory& t, const char* what) {
    commands_.received();
    std::lock_guard<std::mutex> lock(mutex());
    std::string why;
    bool clamped = false;
    if (!sim_->setTrajectory(t, why, &clamped)) {
      commands_.refused(refusalReason(why), why);
      ROS_WARN_THROTTLE(2.0, "pr2_sim: ignoring a %s: %s", what, why.c_str());
    } else if (clamped) {
      ++clamped_;
      ROS_WARN_THROTTLE(2.0, "pr2_sim: a %s beyond the joint limits was clamped to them", what);
    }
  }

  // The reason counted for one of Pr2Sim::setTrajectory's sentences.
  static std::string refusalReason(const std::string& why) {
    if (why.find("unknown joint") != std::string::npos) return "unknown joint";
    if (why.find("NaN") != std::string::npos) return "NaN or Inf";
    if (why.find("time_from_start") != std::string::npos) return "times";
    return "sizes";
  }

  // ---- diagnostics (a spinner thread, on a wall timer; never under mutex()) ----

  void diagnoseCommands(Status& stat) {
    const tbnpb_common::InputStats::Window w = commands_.window();
    if (commands_.summarizeRefusals(stat, w)) {
      // the refusals are the summary
    } else if (w.total_received == 0) {
      stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "no arm command yet: holding the initial posture");
    } else {
      stat.summaryf(diagnostic_msgs::DiagnosticStatus::OK, "%llu arm commands, the last %.1f s ago",
                    static_cast<unsigned long long>(w.total_received), w.age);
    }
    commands_.add(stat, w);
    stat.add("clamped to the joint limits", clamped_.load());
    stat.add("holds (empty trajectories)", holds_.load());
  }

  void simulationValues(Status& s, double wall) override {
    s.add("joint state rate [Hz]", stateRate(wall));
    s.add("joint states published", statesSent());
    if (camera_thread_) {
      const uint64_t sent = camera_thread_->sent();
      s.add("camera rate [Hz]", static_cast<double>(sent - diag_frames_) / wall);
      s.add("camera frames dropped (rendering behind)", camera_thread_->dropped());
      diag_frames_ = sent;
    }
  }

  std::unique_ptr<RobotModel> model_;
  std::unique_ptr<Pr2Sim> sim_;
  ros::Publisher js_pub_;
  ros::Subscriber traj_sub_, target_sub_;
  std::unique_ptr<Pr2Motors> motors_;  // ~motors
  sensor_msgs::JointState last_js_;    // lock step: for republishState()
  tbnpb_common::InputStats commands_{"arm command", {"unknown joint", "NaN or Inf", "sizes", "times"}};
  std::atomic<uint64_t> clamped_{0}, holds_{0};
  uint64_t diag_frames_ = 0;                     // at the last report (the diagnostics' thread only)
  std::unique_ptr<CameraThread> camera_thread_;  // last: stopped first
};

}  // namespace tbnpb_sim

int main(int argc, char** argv) {
  // a push's caller waits in one spinner thread; the acknowledgements need another
  return tbnpb_sim::runSimNode<tbnpb_sim::Pr2SimNode>(argc, argv, "pr2_sim", 3);
}
