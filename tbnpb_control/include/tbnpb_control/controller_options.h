// The tool_tip_controller's parameters (its private namespace), read once and validated in one
// place. fromParams() reads them from the node's private handle; fromXmlRpc() from a struct of
// the same names (tests, no master). validate() says what is wrong, in the words the node
// refuses to start with. The defaults are the node's (config/controller.yaml sets most of them).
#pragma once

#include <xmlrpcpp/XmlRpcValue.h>

#include <map>
#include <string>
#include <vector>

#include "tbnpb_control/optimizer.h"
#include "tbnpb_control/safety.h"

namespace ros {
class NodeHandle;
}

namespace tbnpb_control {

struct ControllerOptions {
  std::string model_path;  // ~model_path: the learning node's model file (required)
  // ---- goals and execution ----
  double trajectory_duration = 2.0;  // [s] at least
  double goal_tolerance = 0.03;      // [m] estimated tip error counted as reached
  double arrival_tolerance = 0.01;   // [rad]
  double arrival_timeout = 5.0;      // [s] beyond the trajectory's duration
  double rest_velocity = 0.02;       // [rad/s] 0: no rest test
  // ---- the optimiser's defaults (a goal may override them) ----
  int iterations = OptimizerConfig().iterations;
  int line_search_size = OptimizerConfig().line_search;
  double gamma_max = OptimizerConfig().gamma_max;
  double alpha = 0.0;
  bool refine = false;
  std::string direction = "gradient";  // gradient or gauss_newton
  double damping = OptimizerConfig().damping;
  // ---- the solver ----
  std::string mode = "tbnpb";  // tbnpb, or geometric (the baseline)
  std::string tool_frame = "r_gripper_tool_frame";
  double geometric_l_tool = 0.5, geometric_phi_tool = 0.0, geometric_psi_tool = 0.0;  // [m], [rad], [rad]
  std::map<std::string, double> geometric_fixed_joints;                               // name: position [rad]
  bool geometric_fixed_joints_malformed = false;                                      // set, but not such a map
  // ---- streaming ----
  double stream_rate = 5.0;     // [Hz]
  double target_timeout = 1.0;  // [s]
  bool enable_streaming = false;
  // ---- safety ----
  std::string joint_limits = "soft";  // soft or hard
  double max_joint_speed_fraction = 0.5;
  double max_tip_speed = 0.25;          // [m/s]
  double hold_duration = 0.25;          // [s]
  double joint_state_timeout = 0.5;     // [s, wall clock]
  double grasping_state_timeout = 0.0;  // [s, wall clock] 0: not checked
  int max_consecutive_failures = 5;
  std::vector<double> workspace_min = {0.3, -0.6, 0.9};  // [m] (set but not a list of numbers: empty)
  std::vector<double> workspace_max = {1.3, 0.6, 2.0};   // [m]
  std::string keep_out_frame = "head_mount_kinect_rgb_link";
  double keep_out_radius = 0.25;  // [m]
  double trust_region_k = 2.0;
  double trust_region = 0.1;  // [rad]
  // ---- diagnostics and the model file ----
  double diagnostic_period = 1.0;       // [s] (diagnostic_updater reads it too)
  double diagnostic_stale_after = 1.0;  // [s, wall clock]
  double model_check_period = 1.0;      // [s]

  static ControllerOptions fromParams(const ros::NodeHandle& pnh);
  // `params`: a struct of the private parameters (what pnh.getParam("", ...) gives); a value of
  // the wrong type counts as not set, as with ros::NodeHandle::param.
  static ControllerOptions fromXmlRpc(const XmlRpc::XmlRpcValue& params);

  // Empty when the node can run with them; else the first problem, as a sentence.
  std::string validate() const;

  // The optimiser's defaults (the direction by name; call after validate()).
  OptimizerConfig optimizer() const;
  // The workspace box (no keep-out: it is placed through tf); call after validate().
  Workspace workspaceBox() const;
  InputLimits inputLimits() const { return {joint_state_timeout, grasping_state_timeout}; }
};

}  // namespace tbnpb_control
