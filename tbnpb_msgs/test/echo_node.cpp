// Echo node for the tbnpb_msgs round-trip test: republishes every message it receives and
// answers every service and action with fields derived from the request, so that a client in
// another language can check each field crossed the wire intact.
#include <actionlib/server/simple_action_server.h>
#include <ros/ros.h>
#include <tbnpb_msgs/ApplyDisturbance.h>
#include <tbnpb_msgs/EstimateToolTip.h>
#include <tbnpb_msgs/GetModelInfo.h>
#include <tbnpb_msgs/GraspRequest.h>
#include <tbnpb_msgs/GraspState.h>
#include <tbnpb_msgs/GraspingState.h>
#include <tbnpb_msgs/JointToMuscle.h>
#include <tbnpb_msgs/ReachToolTipAction.h>
#include <tbnpb_msgs/SetGraspState.h>
#include <tbnpb_msgs/SetParametricBias.h>
#include <tbnpb_msgs/ToolTipSample.h>
#include <tbnpb_msgs/UpdateGraspingState.h>

#include <memory>
#include <string>
#include <vector>

namespace {

template <class M>
class Echo {
 public:
  Echo(ros::NodeHandle& nh, const std::string& name)
      : pub_(nh.advertise<M>(name + "_out", 10)), sub_(nh.subscribe(name + "_in", 10, &Echo::callback, this)) {}

 private:
  void callback(const typename M::ConstPtr& msg) { pub_.publish(*msg); }
  ros::Publisher pub_;
  ros::Subscriber sub_;
};

bool estimate(tbnpb_msgs::EstimateToolTip::Request& req, tbnpb_msgs::EstimateToolTip::Response& res) {
  res.success = req.u.size() >= 3;
  res.message = res.success ? "echo" : "need at least 3 values in u";
  if (res.success) {
    res.tip.x = req.u[0];
    res.tip.y = req.u[1];
    res.tip.z = req.u[2];
    for (int r = 0; r < 3; ++r) res.jacobian.insert(res.jacobian.end(), req.u.begin(), req.u.end());
  }
  res.frame_id = "echo_frame";
  res.p = req.p;
  return true;
}

bool update(tbnpb_msgs::UpdateGraspingState::Request& req, tbnpb_msgs::UpdateGraspingState::Response& res) {
  res.success = true;
  res.message = req.samples.empty() ? "" : req.samples.back().grasp_label;
  for (const auto& s : req.samples) res.p.push_back(s.tip.x + s.tip.y + s.tip.z);
  res.loss_before = req.reset ? 1.0 : 0.0;
  res.loss_after = req.run_update ? 1.0 : 0.0;
  res.buffered_samples = static_cast<uint32_t>(req.samples.size());
  return true;
}

bool setPb(tbnpb_msgs::SetParametricBias::Request& req, tbnpb_msgs::SetParametricBias::Response& res) {
  res.success = !req.clear_buffer;
  res.message = req.label;
  res.p = req.p;
  return true;
}

bool modelInfo(tbnpb_msgs::GetModelInfo::Request&, tbnpb_msgs::GetModelInfo::Response& res) {
  res.success = true;
  res.message = "echo";
  res.model_path = "/nonexistent/echo.tbnpb";
  res.frame_id = "base_link";
  res.dim_u = 7;
  res.dim_p = 2;
  res.layer_sizes = {9, 300, 300, 300, 300, 300, 3};
  res.activation = "tanh";
  res.joint_names = {"j0", "j1", "j2", "j3", "j4", "j5", "j6"};
  res.labels = {"l300_phi0", "l500_phi30"};
  res.pb_table = {0.25, -0.5, 1.0 / 3.0, 1e-300};
  res.input_mean.assign(9, 0.5);
  res.input_std.assign(9, 2.0);
  res.output_mean = {0.8, -0.1, 1.6};
  res.output_std = {0.1, 0.2, 0.3};
  return true;
}

bool setGrasp(tbnpb_msgs::SetGraspState::Request& req, tbnpb_msgs::SetGraspState::Response& res) {
  res.success = req.l_tool > 0.0;
  res.message = req.tool_type + " " + std::to_string(req.phi_tool) + " " + std::to_string(req.psi_tool);
  return true;
}

bool disturb(tbnpb_msgs::ApplyDisturbance::Request& req, tbnpb_msgs::ApplyDisturbance::Response& res) {
  res.success = true;
  res.message = req.frame_id;
  res.slipped = req.slip_to_target;
  res.grasp_after.header.frame_id = req.frame_id;
  res.grasp_after.tool_type = tbnpb_msgs::GraspState::TOOL_CONNECTED;
  res.grasp_after.l_tool = req.target_l_tool + req.force.x;
  res.grasp_after.phi_tool = req.target_phi_tool + req.force.y;
  res.grasp_after.psi_tool = req.target_psi_tool + req.force.z;
  res.grasp_after.label = std::to_string(req.duration);
  return true;
}

bool jointToMuscle(tbnpb_msgs::JointToMuscle::Request& req, tbnpb_msgs::JointToMuscle::Response& res) {
  res.success = req.joint_names.size() == req.joint_angles.size();
  res.message = res.success ? "echo" : "joint_names and joint_angles differ in length";
  if (!res.success) return true;
  for (size_t i = 0; i < req.joint_names.size(); ++i) {
    res.muscle_names.push_back(req.joint_names[i] + "_muscle");
    res.muscle_lengths.push_back(2.0 * req.joint_angles[i]);
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "tbnpb_msgs_echo");
  ros::NodeHandle nh("echo");

  Echo<tbnpb_msgs::ToolTipSample> e1(nh, "tool_tip_sample");
  Echo<tbnpb_msgs::GraspingState> e2(nh, "grasping_state");
  Echo<tbnpb_msgs::GraspState> e3(nh, "grasp_state");
  Echo<tbnpb_msgs::GraspRequest> e4(nh, "grasp_request");

  std::vector<ros::ServiceServer> services = {nh.advertiseService("estimate", estimate),
                                              nh.advertiseService("update", update),
                                              nh.advertiseService("set_parametric_bias", setPb),
                                              nh.advertiseService("get_model_info", modelInfo),
                                              nh.advertiseService("set_grasp_state", setGrasp),
                                              nh.advertiseService("apply_disturbance", disturb),
                                              nh.advertiseService("joint_to_muscle", jointToMuscle)};

  using ReachServer = actionlib::SimpleActionServer<tbnpb_msgs::ReachToolTipAction>;
  std::unique_ptr<ReachServer> reach;
  reach = std::make_unique<ReachServer>(
      nh, "reach",
      [&reach](const tbnpb_msgs::ReachToolTipGoalConstPtr& goal) {
        tbnpb_msgs::ReachToolTipFeedback fb;
        fb.iteration = goal->iterations;
        fb.loss = goal->alpha;
        fb.estimated_tip = goal->target;
        // iterations 0: answered on arrival, without feedback (a goal the server finishes at once)
        for (int i = 0; i < (goal->iterations == 0 ? 0 : 10); ++i) {
          reach->publishFeedback(fb);
          ros::Duration(0.02).sleep();
        }
        tbnpb_msgs::ReachToolTipResult res;
        if (goal->constraint == "bad") {
          res.success = false;
          res.error_code = tbnpb_msgs::ReachToolTipResult::INVALID_GOAL;
          res.message = "unknown constraint 'bad'";
          reach->setAborted(res, res.message);
          return;
        }
        res.success = goal->execute;
        res.error_code = tbnpb_msgs::ReachToolTipResult::SUCCESS;
        res.message = goal->constraint;
        res.joint_names = {"a", "b"};
        res.command = goal->reference_command;
        res.estimated_tip = goal->target;
        res.final_loss = goal->gamma_max;
        res.tip_error = goal->joint_weights.empty() ? -1.0 : goal->joint_weights[0];
        res.iterations = goal->line_search_size;
        reach->setSucceeded(res);
      },
      false);
  reach->start();
  ROS_INFO("tbnpb_msgs echo node ready");
  ros::spin();
  return 0;
}
