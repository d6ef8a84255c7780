// The shared kinematics on the stack's robots and on a small arm written here: chains and their
// Jacobians against finite differences, held joints, the tree's poses and axes, the rigid-tool
// rule, and the errors a caller can make.
#include <gtest/gtest.h>

#include <random>

#include "tbnpb_kinematics/chain_kinematics.h"
#include "tbnpb_kinematics/rigid_tool.h"
#include "tbnpb_kinematics/tree_kinematics.h"

using namespace tbnpb_kinematics;

namespace {

// A base, a prismatic lift, two revolute joints with offsets and a rotated origin, a continuous
// roll and a fixed tool frame; a second branch (a fixed sensor) off the lift.
const char* kArm = R"(<robot name="arm">
  <link name="base"/><link name="lift"/><link name="a"/><link name="b"/><link name="c"/><link name="tool"/>
  <link name="sensor"/>
  <joint name="lift_joint" type="prismatic"><parent link="base"/><child link="lift"/>
    <origin xyz="0.1 0 0.5"/><axis xyz="0 0 1"/><limit lower="0" upper="0.3" effort="1" velocity="1"/></joint>
  <joint name="sensor_joint" type="fixed"><parent link="lift"/><child link="sensor"/><origin xyz="0 0 0.4"/></joint>
  <joint name="j1" type="revolute"><parent link="lift"/><child link="a"/>
    <origin xyz="0 -0.2 0" rpy="0.3 0 0"/><axis xyz="0 0 1"/><limit lower="-2" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="a"/><child link="b"/>
    <origin xyz="0.4 0 0"/><axis xyz="0 1 0"/><limit lower="-1" upper="1.5" effort="1" velocity="1"/></joint>
  <joint name="j3" type="continuous"><parent link="b"/><child link="c"/>
    <origin xyz="0.3 0 0.05"/><axis xyz="1 0 0"/></joint>
  <joint name="tool_joint" type="fixed"><parent link="c"/><child link="tool"/><origin xyz="0.15 0 0" rpy="0 0.2 0"/></joint>
</robot>)";

const std::vector<std::string> kU = {"j1", "j2", "j3"};

std::string musashiUrdf() { return readFile(TBNPB_URDF_DIR "/musashi_larm.urdf"); }

// Central differences of the tip (and of the tool frame's origin) against the analytic Jacobians.
void checkJacobian(const ChainKinematics& chain, const Eigen::VectorXd& u, const RigidTool& tool) {
  Eigen::Matrix<double, 6, Eigen::Dynamic> twist(6, chain.dimU());
  chain.pose(u, twist);
  Eigen::Matrix<double, 3, Eigen::Dynamic> jt;
  const Eigen::Vector3d tip = rigidToolTip(chain, u, tool, &jt);
  EXPECT_NEAR((tip - rigidToolTip(chain.pose(u), tool)).norm(), 0.0, 1e-15);
  const double h = 1e-6;
  for (int i = 0; i < chain.dimU(); ++i) {
    Eigen::VectorXd up = u, um = u;
    up[i] += h;
    um[i] -= h;
    const Eigen::Vector3d dtip = (rigidToolTip(chain.pose(up), tool) - rigidToolTip(chain.pose(um), tool)) / (2 * h);
    EXPECT_NEAR((jt.col(i) - dtip).norm(), 0.0, 1e-8) << "column " << i;
    const Eigen::Vector3d dorigin = (chain.pose(up).translation() - chain.pose(um).translation()) / (2 * h);
    EXPECT_NEAR((twist.block<3, 1>(0, i) - dorigin).norm(), 0.0, 1e-8) << "column " << i;
    // the angular part: R' R^T is the cross-product matrix of the column
    const Eigen::Matrix3d dR = (chain.pose(up).linear() - chain.pose(um).linear()) / (2 * h);
    const Eigen::Matrix3d W = dR * chain.pose(u).linear().transpose();
    EXPECT_NEAR((Eigen::Vector3d(W(2, 1), W(0, 2), W(1, 0)) - twist.block<3, 1>(3, i)).norm(), 0.0, 1e-8);
  }
}

}  // namespace

TEST(ChainKinematics, PoseByHand) {
  ChainKinematics c(kArm, "base", "tool", kU);
  EXPECT_EQ(c.dimU(), 3);
  EXPECT_EQ(c.heldJoints(), std::vector<std::string>{"lift_joint"});
  EXPECT_EQ(c.lower(), (std::vector<double>{-2, -1, -INFINITY}));
  EXPECT_EQ(c.upper(), (std::vector<double>{1, 1.5, INFINITY}));
  // zero: x 0.1 + 0.4 + 0.3 + 0.15 along the lift's x (j1's rpy turns about x, not in the xy plane)
  const Eigen::Isometry3d zero = c.pose(Eigen::Vector3d::Zero());
  const Eigen::Vector3d r = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()) * Eigen::Vector3d(0.85, 0, 0.05);
  EXPECT_NEAR((zero.translation() - (Eigen::Vector3d(0.1, -0.2, 0.5) + r)).norm(), 0.0, 1e-12);
  // the lift is held where it is set, and a copy keeps its own
  ChainKinematics lifted = c;
  ASSERT_TRUE(lifted.setHeldJoint("lift_joint", 0.25));
  EXPECT_FALSE(lifted.setHeldJoint("j1", 0.1)) << "a joint of u is not held";
  EXPECT_FALSE(lifted.setHeldJoint("tool_joint", 0.1)) << "a fixed joint is not held";
  EXPECT_NEAR(lifted.pose(Eigen::Vector3d::Zero()).translation().z() - zero.translation().z(), 0.25, 1e-12);
  EXPECT_NEAR((c.pose(Eigen::Vector3d::Zero()).translation() - zero.translation()).norm(), 0.0, 0.0);
  c = lifted;
  EXPECT_NEAR(c.pose(Eigen::Vector3d::Zero()).translation().z() - zero.translation().z(), 0.25, 1e-12);
  // u in another order names the same joints
  const ChainKinematics swapped(kArm, "base", "tool", {"j3", "j1", "j2"});
  EXPECT_NEAR((swapped.pose(Eigen::Vector3d(0.3, 0.1, 0.2)).translation() -
               c.pose(Eigen::Vector3d(0.1, 0.2, 0.3)).translation())
                  .norm(),
              0.25, 1e-12);
}

TEST(ChainKinematics, JacobianEqualsFiniteDifferences) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  ChainKinematics arm(kArm, "base", "tool", kU);
  arm.setHeldJoint("lift_joint", 0.1);
  const ChainKinematics musashi(
      musashiUrdf(), "base_link", "l_hand_tool_frame",
      {"l_shoulder_p_joint", "l_shoulder_r_joint", "l_shoulder_y_joint", "l_elbow_p_joint", "l_elbow_y_joint"});
  for (int i = 0; i < 20; ++i) {
    RigidTool tool;
    tool.l_tool = 0.5 + 0.2 * unit(rng);
    tool.phi_tool = unit(rng);
    tool.psi_tool = 0.5 * unit(rng);
    Eigen::VectorXd u3(3), u5(5);
    for (int k = 0; k < 3; ++k) u3[k] = unit(rng);
    for (int k = 0; k < 5; ++k) u5[k] = unit(rng);
    checkJacobian(arm, u3, tool);
    checkJacobian(musashi, u5, tool);
  }
}

TEST(ChainKinematics, RefusesWhatIsNotAChain) {
  EXPECT_THROW(ChainKinematics("<robot", "base", "tool", kU), std::runtime_error);
  EXPECT_THROW(ChainKinematics(kArm, "base", "nowhere", kU), std::runtime_error);
  EXPECT_THROW(ChainKinematics(kArm, "tool", "base", {}), std::runtime_error) << "base below the tip";
  EXPECT_THROW(ChainKinematics(kArm, "sensor", "tool", {}), std::runtime_error) << "another branch";
  EXPECT_THROW(ChainKinematics(kArm, "base", "b", kU), std::runtime_error) << "j3 is beyond b";
  const ChainKinematics c(kArm, "base", "tool", kU);
  EXPECT_THROW(c.pose(Eigen::VectorXd::Zero(7)), std::invalid_argument);
  Eigen::Matrix<double, 6, Eigen::Dynamic> j(6, 2);
  EXPECT_THROW(c.pose(Eigen::Vector3d::Zero(), j), std::invalid_argument);
}

TEST(TreeKinematics, PosesAxesAndJoints) {
  const TreeKinematics t(kArm);
  EXPECT_EQ(t.rootLink(), "base");
  ASSERT_EQ(t.joints().size(), 4u);
  EXPECT_EQ(t.joints()[t.jointIndex("lift_joint")].type, TreeKinematics::Joint::kPrismatic);
  EXPECT_EQ(t.joints()[t.jointIndex("j3")].type, TreeKinematics::Joint::kContinuous);
  EXPECT_TRUE(std::isinf(t.joints()[t.jointIndex("j3")].upper));
  EXPECT_EQ(t.jointIndex("tool_joint"), -1);
  EXPECT_EQ(t.parentIndex(t.linkIndex("sensor")), t.linkIndex("lift"));
  EXPECT_TRUE(t.moves(t.jointIndex("lift_joint"), t.linkIndex("sensor")));
  EXPECT_FALSE(t.moves(t.jointIndex("j1"), t.linkIndex("sensor")));
  // the chain and the tree agree
  ChainKinematics c(kArm, "base", "tool", kU);
  c.setHeldJoint("lift_joint", 0.2);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(4);
  q[t.jointIndex("lift_joint")] = 0.2;
  q[t.jointIndex("j1")] = 0.4;
  q[t.jointIndex("j2")] = -0.7;
  q[t.jointIndex("j3")] = 1.1;
  const Eigen::Isometry3d chain = c.pose(Eigen::Vector3d(0.4, -0.7, 1.1));
  EXPECT_NEAR((t.linkPose("tool", q).matrix() - chain.matrix()).norm(), 0.0, 1e-12);
  // an axis: j2's passes through link a's origin along a's y
  std::vector<Eigen::Isometry3d> poses;
  std::vector<TreeKinematics::Axis> axes;
  t.forward(q, poses, axes);
  const Eigen::Isometry3d& b = poses[t.linkIndex("b")];
  EXPECT_NEAR((axes[t.jointIndex("j2")].origin - b.translation()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((axes[t.jointIndex("j2")].direction - b.linear().col(1)).norm(), 0.0, 1e-12);
  EXPECT_THROW(t.forward(Eigen::VectorXd::Zero(3), poses), std::invalid_argument);
  EXPECT_THROW(t.linkPose("nowhere", q), std::invalid_argument);
  EXPECT_THROW(TreeKinematics("<robot name='x'><link name='a'/>"), std::runtime_error);
  EXPECT_THROW(TreeKinematics(R"(<robot name="x"><link name="a"/><link name="b"/>
    <joint name="f" type="floating"><parent link="a"/><child link="b"/></joint></robot>)"),
               std::runtime_error);
}

TEST(TreeKinematics, SoftLimitsAndVelocities) {
  // the <safety_controller>'s soft limits where they form a range within the hard one; the hard
  // limits elsewhere: none given, a continuous joint, urdfdom's 0 / 0 for absent attributes
  const TreeKinematics t(R"(<robot name="x">
    <link name="a"/><link name="b"/><link name="c"/><link name="d"/><link name="e"/>
    <joint name="soft" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
      <limit lower="-2.3213" upper="0" effort="1" velocity="3.3"/>
      <safety_controller k_velocity="3" k_position="100" soft_lower_limit="-2.1213" soft_upper_limit="-0.15"/></joint>
    <joint name="hard" type="revolute"><parent link="b"/><child link="c"/><axis xyz="0 1 0"/>
      <limit lower="-1" upper="1" effort="1" velocity="2"/></joint>
    <joint name="roll" type="continuous"><parent link="c"/><child link="d"/><axis xyz="1 0 0"/>
      <limit effort="1" velocity="3.6"/><safety_controller k_velocity="1"/></joint>
    <joint name="absent" type="revolute"><parent link="d"/><child link="e"/><axis xyz="1 0 0"/>
      <limit lower="-1" upper="1" effort="1" velocity="0"/><safety_controller k_velocity="1"/></joint>
  </robot>)");
  const auto& soft = t.joints()[t.jointIndex("soft")];
  EXPECT_TRUE(soft.has_soft_limits);
  EXPECT_EQ(soft.soft_lower, -2.1213);
  EXPECT_EQ(soft.soft_upper, -0.15);
  EXPECT_EQ(soft.lower, -2.3213) << "the hard limits stay";
  EXPECT_EQ(soft.velocity, 3.3);
  const auto& hard = t.joints()[t.jointIndex("hard")];
  EXPECT_FALSE(hard.has_soft_limits);
  EXPECT_EQ(hard.soft_lower, -1.0);
  EXPECT_EQ(hard.soft_upper, 1.0);
  EXPECT_EQ(hard.velocity, 2.0);
  const auto& roll = t.joints()[t.jointIndex("roll")];
  EXPECT_TRUE(roll.continuous());
  EXPECT_FALSE(roll.has_soft_limits);
  EXPECT_TRUE(std::isinf(roll.soft_lower) && std::isinf(roll.soft_upper));
  EXPECT_EQ(roll.velocity, 3.6);
  const auto& absent = t.joints()[t.jointIndex("absent")];
  EXPECT_FALSE(absent.has_soft_limits) << "soft limits 0 / 0 are no range";
  EXPECT_EQ(absent.soft_lower, -1.0);
  EXPECT_EQ(absent.velocity, 0.0) << "no velocity limit given";
  EXPECT_FALSE(hard.continuous());
}

TEST(RigidTool, TheMethodsRule) {
  // the stick along the tool frame's x at phi = psi = 0; phi turns it down (about y), psi about z
  RigidTool tool;
  tool.l_tool = 0.5;
  EXPECT_NEAR((stickDirection(tool) - Eigen::Vector3d::UnitX()).norm(), 0.0, 1e-15);
  tool.phi_tool = M_PI / 2;
  EXPECT_NEAR((stickDirection(tool) - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, 1e-15);
  tool.phi_tool = 0;
  tool.psi_tool = M_PI / 2;
  EXPECT_NEAR((stickDirection(tool) - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-15);
  // the cloth hangs along the frame the tip is in, whatever the tool frame's orientation
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
  frame.translate(Eigen::Vector3d(1, 2, 3));
  frame.rotate(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()));  // the frame's x points down
  tool.psi_tool = 0;
  EXPECT_NEAR((rigidToolTip(frame, tool) - Eigen::Vector3d(1, 2, 3 - 0.5 - 0.1)).norm(), 0.0, 1e-12);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
