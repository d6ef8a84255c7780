// Test and benchmark support, not installed: the analytic PR2 (tbnpb_kinematics' test oracle) as
// the kinematic dataset's arm, for tests and benchmarks that need data without a URDF.
// (Production data come from the URDF: tbnpb_learning/urdf_duster_arm.h; tbnpb_learning's
// urdf_duster_arm_test checks that both give the same datasets.)
#pragma once

#include "tbnpb_core/kinematic_duster.h"
#include "tbnpb_kinematics_test/pr2_arm_oracle.h"

namespace tbnpb_core_test {

inline tbnpb::DusterArm analyticPr2DusterArm(double torso_lift = 0.3) {
  using tbnpb_kinematics_test::Pr2ArmGeometry;
  tbnpb::DusterArm arm;
  arm.joint_names.assign(Pr2ArmGeometry::kJointNames.begin(), Pr2ArmGeometry::kJointNames.end());
  arm.lower.assign(Pr2ArmGeometry::kLower.begin(), Pr2ArmGeometry::kLower.end());
  arm.upper.assign(Pr2ArmGeometry::kUpper.begin(), Pr2ArmGeometry::kUpper.end());
  arm.frame_id = "base_link";
  Pr2ArmGeometry g;
  g.torso_lift = torso_lift;
  arm.tip = [g](const Eigen::Ref<const tbnpb::VectorD>& q, double l_tool, double phi_tool, double psi_tool) {
    return g.dusterTip(q, l_tool, phi_tool, psi_tool);
  };
  return arm;
}

}  // namespace tbnpb_core_test
