// The controller's parameters without a master: ControllerOptions read from XmlRpc structs (as
// the private namespace gives them) and validated.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tbnpb_control/controller_options.h"

namespace tbnpb_control {
namespace {

XmlRpc::XmlRpcValue minimal() {
  XmlRpc::XmlRpcValue p;
  p["model_path"] = std::string("/tmp/model.tbnpb");
  return p;
}

XmlRpc::XmlRpcValue list(double a, double b, double c) {
  XmlRpc::XmlRpcValue v;
  v.setSize(3);
  v[0] = a;
  v[1] = b;
  v[2] = c;
  return v;
}

// The first problem validate() finds with `name` set to `value` on top of the minimal set.
std::string problemWith(const std::string& name, const XmlRpc::XmlRpcValue& value) {
  XmlRpc::XmlRpcValue p = minimal();
  p[name] = value;
  return ControllerOptions::fromXmlRpc(p).validate();
}

TEST(ControllerOptions, DefaultsAreTheNodesAndValid) {
  const ControllerOptions o = ControllerOptions::fromXmlRpc(minimal());
  EXPECT_EQ(o.validate(), "");
  EXPECT_EQ(o.model_path, "/tmp/model.tbnpb");
  EXPECT_EQ(o.mode, "tbnpb");
  EXPECT_EQ(o.joint_limits, "soft");
  EXPECT_DOUBLE_EQ(o.trajectory_duration, 2.0);
  EXPECT_DOUBLE_EQ(o.goal_tolerance, 0.03);
  EXPECT_EQ(o.max_consecutive_failures, 5);
  EXPECT_FALSE(o.enable_streaming);
  const OptimizerConfig c = o.optimizer();
  EXPECT_EQ(c.iterations, OptimizerConfig().iterations);
  EXPECT_EQ(c.line_search, OptimizerConfig().line_search);
  EXPECT_EQ(c.direction, Direction::kGradient);
  EXPECT_FALSE(c.refine);
  const Workspace w = o.workspaceBox();
  EXPECT_EQ(w.min, Eigen::Vector3d(0.3, -0.6, 0.9));
  EXPECT_EQ(w.max, Eigen::Vector3d(1.3, 0.6, 2.0));
  EXPECT_TRUE(w.keep_out.empty());
  EXPECT_DOUBLE_EQ(o.inputLimits().joint_state_timeout, 0.5);
  EXPECT_DOUBLE_EQ(o.inputLimits().grasping_state_timeout, 0.0);
}

TEST(ControllerOptions, ReadsValuesWithGetParamsConversions) {
  XmlRpc::XmlRpcValue p = minimal();
  p["iterations"] = 30;
  p["line_search_size"] = 19.6;  // a double for an int: rounded, as ros::param::get does
  p["trajectory_duration"] = 1;  // an int for a double
  p["refine"] = true;
  p["direction"] = std::string("gauss_newton");
  p["mode"] = std::string("geometric");
  p["geometric_phi_tool"] = 0.5236;
  p["workspace_min"] = list(-0.3, -0.6, 0.9);
  p["geometric_fixed_joints"]["torso_lift_joint"] = 0.1;
  p["goal_tolerance"] = std::string("wide");  // the wrong type: the default, as with NodeHandle::param
  const ControllerOptions o = ControllerOptions::fromXmlRpc(p);
  EXPECT_EQ(o.validate(), "");
  EXPECT_EQ(o.iterations, 30);
  EXPECT_EQ(o.line_search_size, 20);
  EXPECT_DOUBLE_EQ(o.trajectory_duration, 1.0);
  EXPECT_TRUE(o.optimizer().refine);
  EXPECT_EQ(o.optimizer().direction, Direction::kGaussNewton);
  EXPECT_EQ(o.mode, "geometric");
  EXPECT_DOUBLE_EQ(o.geometric_phi_tool, 0.5236);
  EXPECT_EQ(o.workspaceBox().min, Eigen::Vector3d(-0.3, -0.6, 0.9));
  ASSERT_EQ(o.geometric_fixed_joints.size(), 1u);
  EXPECT_DOUBLE_EQ(o.geometric_fixed_joints.at("torso_lift_joint"), 0.1);
  EXPECT_DOUBLE_EQ(o.goal_tolerance, 0.03);
}

TEST(ControllerOptions, ValidationNamesTheParameter) {
  EXPECT_EQ(ControllerOptions::fromXmlRpc(XmlRpc::XmlRpcValue()).validate(),
            "need a '~model_path' parameter (the model file of the learning node)");
  EXPECT_EQ(problemWith("model_path", std::string("")),
            "need a '~model_path' parameter (the model file of the learning node)");
  EXPECT_EQ(problemWith("direction", std::string("newton")).rfind("'~direction': ", 0), 0u);
  EXPECT_EQ(problemWith("mode", std::string("ik")), "'~mode' must be tbnpb or geometric");
  const std::string durations =
      "durations, tolerances, ~stream_rate and ~target_timeout must be > 0, ~rest_velocity >= 0";
  EXPECT_EQ(problemWith("trajectory_duration", 0.0), durations);
  EXPECT_EQ(problemWith("arrival_tolerance", -0.01), durations);
  EXPECT_EQ(problemWith("stream_rate", 0.0), durations);
  EXPECT_EQ(problemWith("rest_velocity", -1.0), durations);
  EXPECT_EQ(problemWith("rest_velocity", 0.0), "");  // 0: no rest test
  EXPECT_EQ(problemWith("geometric_fixed_joints", std::string("torso")),
            "'~geometric_fixed_joints' must map joint names to positions [rad]");
  EXPECT_EQ(problemWith("joint_limits", std::string("none")), "'~joint_limits' must be soft or hard");
  const std::string speeds =
      "'~max_joint_speed_fraction' must be in (0, 1], '~max_tip_speed' [m/s] and '~hold_duration' [s] > 0";
  EXPECT_EQ(problemWith("max_joint_speed_fraction", 1.5), speeds);
  EXPECT_EQ(problemWith("max_tip_speed", 0.0), speeds);
  EXPECT_EQ(problemWith("hold_duration", -0.1), speeds);
  const std::string timeouts =
      "'~joint_state_timeout' must be > 0 and '~grasping_state_timeout' >= 0 (0: not checked) [s, wall clock]";
  EXPECT_EQ(problemWith("joint_state_timeout", 0.0), timeouts);
  EXPECT_EQ(problemWith("grasping_state_timeout", -1.0), timeouts);
  EXPECT_EQ(problemWith("max_consecutive_failures", 0), "'~max_consecutive_failures' must be >= 1");
  EXPECT_EQ(problemWith("workspace_min", list(0.3, -0.6, std::nan(""))),
            "'~workspace_min' must be a list of 3 finite numbers [m]");
  EXPECT_EQ(problemWith("workspace_max", std::string("big")),
            "'~workspace_max' must be a list of 3 finite numbers [m]");
  EXPECT_EQ(problemWith("workspace_max", list(0.2, 0.6, 2.0))
                .rfind("'~workspace_min', '~workspace_max', '~keep_out_radius': ", 0),
            0u);
  EXPECT_EQ(problemWith("keep_out_radius", -0.25).rfind("'~workspace_min', '~workspace_max', '~keep_out_radius': ", 0),
            0u);
  EXPECT_EQ(problemWith("trust_region_k", 0.0), "'~trust_region_k' must be > 0 and '~trust_region' [rad] >= 0");
  EXPECT_EQ(problemWith("trust_region", -0.1), "'~trust_region_k' must be > 0 and '~trust_region' [rad] >= 0");
  EXPECT_EQ(problemWith("diagnostic_period", 0.0),
            "'~diagnostic_period' and '~diagnostic_stale_after' must be > 0 [s]");
  EXPECT_EQ(problemWith("diagnostic_stale_after", -1.0),
            "'~diagnostic_period' and '~diagnostic_stale_after' must be > 0 [s]");
  EXPECT_EQ(problemWith("model_check_period", 0.0), "'~model_check_period' must be > 0 [s]");
}

TEST(ControllerOptions, APlainStructValidatesToo) {
  ControllerOptions o;
  o.model_path = "/tmp/model.tbnpb";
  EXPECT_EQ(o.validate(), "");
  o.workspace_min = {0.3, -0.6};
  EXPECT_EQ(o.validate(), "'~workspace_min' must be a list of 3 finite numbers [m]");
  o.workspace_min = {0.3, -0.6, 0.9};
  o.mode = "geometric";
  o.max_consecutive_failures = 0;
  EXPECT_EQ(o.validate(), "'~max_consecutive_failures' must be >= 1");  // the first problem only
}

}  // namespace
}  // namespace tbnpb_control

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
