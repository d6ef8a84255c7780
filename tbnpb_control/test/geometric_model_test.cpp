// The geometric baseline: forward kinematics from the URDF against hand-computed values and
// against tbnpb_learning's analytic PR2 (an independent implementation), and IK to targets.
#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>

#include "tbnpb_control/geometric_model.h"
#include "tbnpb_learning/kinematic_duster.h"

using namespace tbnpb_control;

namespace {

const GeometricModel& pr2() {
  static const GeometricModel m = [] {
    std::ifstream in(TBNPB_TEST_URDF);
    std::stringstream s;
    s << in.rdbuf();
    std::vector<std::string> joints(tbnpb::Pr2ArmGeometry::kJointNames.begin(),
                                    tbnpb::Pr2ArmGeometry::kJointNames.end());
    return GeometricModel(s.str(), "base_link", "r_gripper_tool_frame", joints);
  }();
  return m;
}

}  // namespace

TEST(GeometricModel, ForwardKinematics) {
  // torso held at 0: the tool frame at zero joint angles is 1.001 m ahead of the shoulder
  const Eigen::Vector3d t = pr2().toolFrame(VectorD::Zero(7)).translation();
  EXPECT_NEAR(t.x(), -0.05 + 1.001, 1e-9);
  EXPECT_NEAR(t.y(), -0.188, 1e-9);
  EXPECT_NEAR(t.z(), 0.739675, 1e-9);
  EXPECT_DOUBLE_EQ(pr2().lower()[0], -2.2854);
  EXPECT_TRUE(std::isinf(pr2().upper()[4]));  // forearm roll is continuous
  // the same tips as the analytic model of tbnpb_learning, everywhere
  tbnpb::Pr2ArmGeometry arm;
  arm.torso_lift = 0.0;
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> d(-1.5, 1.5);
  for (int i = 0; i < 50; ++i) {
    VectorD u(7);
    for (int k = 0; k < 7; ++k) u[k] = d(rng);
    RigidTool tool;
    tool.l_tool = 0.3 + 0.4 * (i % 3) / 2.0;
    tool.phi_tool = 0.5 * (i % 4);
    EXPECT_NEAR((pr2().tip(u, tool) - arm.dusterTip(u, tool.l_tool, tool.phi_tool)).norm(), 0.0, 1e-9);
  }
  EXPECT_THROW(GeometricModel("<robot", "base_link", "r_gripper_tool_frame", {}), std::runtime_error);
  // the torso lift is on the chain but not in u: held where it is set
  GeometricModel lifted = pr2();
  EXPECT_EQ(lifted.heldJoints(), std::vector<std::string>{"torso_lift_joint"});
  ASSERT_TRUE(lifted.setHeldJoint("torso_lift_joint", 0.3));
  EXPECT_FALSE(lifted.setHeldJoint("r_elbow_flex_joint", 0.3));
  EXPECT_NEAR(lifted.toolFrame(VectorD::Zero(7)).translation().z(), 0.739675 + 0.3, 1e-9);
}

TEST(GeometricModel, IkReachesTargetsWithinLimits) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> d(-0.4, 0.4);
  RigidTool tool;
  tool.phi_tool = 0.5236;
  VectorD centre(7);
  centre << 0.08, 0.114, 0.629, -0.341, -0.757, -1.755, 0.041;
  int reached = 0;
  for (int i = 0; i < 20; ++i) {
    VectorD ut = centre, u0 = centre;
    for (int k = 0; k < 7; ++k) {
      ut[k] += d(rng);
      u0[k] += d(rng);
    }
    ut = ut.cwiseMax(pr2().lower()).cwiseMin(pr2().upper());
    const Eigen::Vector3d target = pr2().tip(ut, tool);
    const IkResult r = pr2().solve(u0, target, tool);
    if (r.tip_error < 1e-3) ++reached;
    EXPECT_TRUE((r.u.array() >= pr2().lower().array()).all() && (r.u.array() <= pr2().upper().array()).all());
  }
  // 1 mm for targets the arm can reach; damped least squares with limits may stall at a few
  EXPECT_GE(reached, 18) << reached << " of 20 within 1 mm";
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
