// The geometric baseline: forward kinematics from the URDF against hand-computed values and
// against independent implementations (the analytic PR2 of tbnpb_kinematics' test support; for
// the MusashiLarm, the KDL tree kinematics), and IK to targets within the limits.
#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>

#include "tbnpb_control/geometric_model.h"
#include "tbnpb_kinematics/tree_kinematics.h"
#include "tbnpb_kinematics_test/pr2_arm_oracle.h"

using namespace tbnpb_control;

namespace {

std::string readFile(const char* path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const GeometricModel& pr2() {
  static const GeometricModel m = [] {
    std::vector<std::string> joints(tbnpb_kinematics_test::Pr2ArmGeometry::kJointNames.begin(),
                                    tbnpb_kinematics_test::Pr2ArmGeometry::kJointNames.end());
    return GeometricModel(readFile(TBNPB_TEST_URDF), "base_link", "r_gripper_tool_frame", joints);
  }();
  return m;
}

// The MusashiLarm: u is the 5 commanded joints; the 2-DOF wrist is on the chain but not in u.
const std::vector<std::string> kMusashiJoints = {"l_shoulder_p_joint", "l_shoulder_r_joint", "l_shoulder_y_joint",
                                                 "l_elbow_p_joint", "l_elbow_y_joint"};

const GeometricModel& musashi() {
  static const GeometricModel m(readFile(TBNPB_MUSASHI_URDF), "base_link", "l_hand_tool_frame", kMusashiJoints);
  return m;
}

// The working posture of the duster task (tbnpb_sim/config/musashi_sim.yaml).
VectorD musashiWorking() {
  VectorD u(5);
  u << -0.6, 0.15, 0.0, -0.9, 0.0;
  return u;
}

// The reference tip from KDL: the pose of l_hand_tool_frame (tbnpb_kinematics::TreeKinematics
// over the whole tree, wrist at `wrist`), the stick R_z(psi) R_y(phi) x l in it written out here,
// the cloth 0.1 m below in base_link. Only a const dynamic vector crosses into tbnpb_kinematics,
// which is built without tbnpb_learning's Eigen allocator settings: nothing it allocates is freed
// here, or vice versa.
Eigen::Vector3d kdlTip(const tbnpb_kinematics::TreeKinematics& kin, const VectorD& u, const RigidTool& tool,
                       double wrist_r = 0.0, double wrist_p = 0.0) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(kin.joints().size()));
  for (size_t k = 0; k < kMusashiJoints.size(); ++k) q[kin.jointIndex(kMusashiJoints[k])] = u[static_cast<int>(k)];
  q[kin.jointIndex("l_wrist_r_joint")] = wrist_r;
  q[kin.jointIndex("l_wrist_p_joint")] = wrist_p;
  const Eigen::Isometry3d hand = kin.linkPose("l_hand_tool_frame", q);
  const Eigen::Vector3d d = Eigen::AngleAxisd(tool.psi_tool, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(tool.phi_tool, Eigen::Vector3d::UnitY()) * Eigen::Vector3d::UnitX();
  return hand * (tool.l_tool * d) - Eigen::Vector3d(0, 0, tool.hang);
}

}  // namespace

TEST(GeometricModel, ForwardKinematics) {
  // torso held at 0: the tool frame at zero joint angles is 1.001 m ahead of the shoulder
  const Eigen::Vector3d t = pr2().toolFrame(VectorD::Zero(7)).translation();
  EXPECT_NEAR(t.x(), -0.05 + 1.001, 1e-9);
  EXPECT_NEAR(t.y(), -0.188, 1e-9);
  EXPECT_NEAR(t.z(), 0.739675, 1e-9);
  EXPECT_EQ(pr2().lower()[0], tbnpb_kinematics_test::Pr2ArmGeometry::kLower[0]);  // the URDF's (the oracle's test)
  EXPECT_TRUE(std::isinf(pr2().upper()[4]));                                      // forearm roll is continuous
  // the same tips as the analytic model (the test oracle), everywhere
  tbnpb_kinematics_test::Pr2ArmGeometry arm;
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

TEST(GeometricModel, IkKeepsToTheLimitsItIsGiven) {
  // the controller's soft limits: the elbow at most -0.15 rad (its hard limit 0); a target whose
  // posture has the elbow at -0.03, solved from that very posture: with the URDF's limits the IK
  // stays there, with the soft ones it keeps within them
  RigidTool tool;
  tool.phi_tool = 0.5236;
  VectorD centre(7);
  centre << 0.08, 0.114, 0.629, -0.341, -0.757, -1.755, 0.041;
  GeometricModel m = pr2();
  VectorD lower = m.lower(), upper = m.upper();
  upper[3] = -0.15;
  m.setLimits(lower, upper);
  EXPECT_EQ(m.upper()[3], -0.15);
  VectorD ut = centre;
  ut[3] = -0.03;
  const IkResult free = pr2().solve(ut, pr2().tip(ut, tool), tool);
  EXPECT_GT(free.u[3], -0.15) << "with the URDF's limits the IK goes beyond -0.15 (or the case shows nothing)";
  const IkResult r = m.solve(ut, m.tip(ut, tool), tool);
  EXPECT_LE(r.u[3], -0.15);
  EXPECT_TRUE((r.u.array() >= lower.array()).all() && (r.u.array() <= upper.array()).all());
  EXPECT_THROW(m.setLimits(lower.head(6), upper.head(6)), std::invalid_argument);
  EXPECT_THROW(m.setLimits(upper, lower), std::invalid_argument);
}

TEST(GeometricModel, MusashiForwardKinematics) {
  const GeometricModel& m = musashi();
  EXPECT_EQ(m.dimU(), 5);
  EXPECT_EQ(m.heldJoints(), (std::vector<std::string>{"l_wrist_r_joint", "l_wrist_p_joint"}));
  EXPECT_DOUBLE_EQ(m.lower()[0], -2.0);  // l_shoulder_p_joint
  EXPECT_DOUBLE_EQ(m.upper()[1], 1.5);   // l_shoulder_r_joint
  EXPECT_DOUBLE_EQ(m.lower()[3], -2.3);  // l_elbow_p_joint
  EXPECT_DOUBLE_EQ(m.upper()[4], 1.2);   // l_elbow_y_joint
  // By hand from the URDF: at zero the arm hangs straight down from the shoulder (0, 0.22,
  // 0.25), 0.28 + 0.06 + 0.2 + 0.07 m of upper arm, forearm and hand; the tool frame's x (the
  // stick at phi = psi = 0) points down, its z forward.
  const Eigen::Isometry3d zero = m.toolFrame(VectorD::Zero(5));
  EXPECT_NEAR((zero.translation() - Eigen::Vector3d(0, 0.22, 0.25 - 0.61)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((zero.linear().col(0) - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, 1e-6);
  EXPECT_NEAR((zero.linear().col(2) - Eigen::Vector3d(1, 0, 0)).norm(), 0.0, 1e-6);

  // Against KDL over the joint ranges and the grasps of the method's MusashiLarm data
  // (l_tool 0.5, phi 0/30/60 deg, psi -30/0/30 deg) and beyond. Both chains are double
  // precision products of 8 transforms: 1e-9 m is rounding, not a model difference.
  const tbnpb_kinematics::TreeKinematics kin(readFile(TBNPB_MUSASHI_URDF));
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worst = 0;
  for (int i = 0; i < 60; ++i) {
    VectorD u(5);
    for (int k = 0; k < 5; ++k) u[k] = m.lower()[k] + unit(rng) * (m.upper()[k] - m.lower()[k]);
    RigidTool tool;
    tool.l_tool = 0.3 + 0.4 * unit(rng);
    tool.phi_tool = (-30 + 120 * unit(rng)) * M_PI / 180;
    tool.psi_tool = (-45 + 90 * unit(rng)) * M_PI / 180;
    const double e = (m.tip(u, tool) - kdlTip(kin, u, tool)).norm();
    worst = std::max(worst, e);
    EXPECT_NEAR(e, 0.0, 1e-9) << "posture " << i;
  }
  std::ostringstream worst_text;
  worst_text << worst;
  RecordProperty("worst_difference_to_kdl_m", worst_text.str());
  // The wrist held elsewhere (what the controller's ~geometric_fixed_joints sets) moves the tip
  // as KDL says.
  GeometricModel bent = m;
  ASSERT_TRUE(bent.setHeldJoint("l_wrist_r_joint", 0.2));
  ASSERT_TRUE(bent.setHeldJoint("l_wrist_p_joint", -0.3));
  EXPECT_FALSE(bent.setHeldJoint("l_elbow_p_joint", 0.1)) << "a joint of u is not held";
  RigidTool tool;
  tool.phi_tool = 0.5236;
  const VectorD w = musashiWorking();
  EXPECT_NEAR((bent.tip(w, tool) - kdlTip(kin, w, tool, 0.2, -0.3)).norm(), 0.0, 1e-9);
  EXPECT_GT((bent.tip(w, tool) - m.tip(w, tool)).norm(), 0.05) << "the wrist must matter";
  // The PR2's tool frame is not on the MusashiLarm, nor its joints on the Musashi's chain.
  EXPECT_THROW(GeometricModel(readFile(TBNPB_MUSASHI_URDF), "base_link", "r_gripper_tool_frame", kMusashiJoints),
               std::runtime_error);
  EXPECT_THROW(GeometricModel(readFile(TBNPB_MUSASHI_URDF), "base_link", "l_hand_tool_frame", {"r_elbow_flex_joint"}),
               std::runtime_error);
}

TEST(GeometricModel, MusashiIkReachesTargetsWithinLimits) {
  // Targets the arm reaches at postures within +-0.4 rad of the working posture (inside the
  // +-0.6 rad the MusashiLarm's data are collected in), for the data's grasps, from the
  // working posture: the way the controller's geometric mode starts from the current posture.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> d(-0.4, 0.4);
  const GeometricModel& m = musashi();
  const double psis[3] = {-0.5236, 0.0, 0.5236};
  int reached = 0, n = 0;
  for (int i = 0; i < 30; ++i) {
    RigidTool tool;
    tool.phi_tool = 0.5236 * (i % 3);
    tool.psi_tool = psis[(i / 3) % 3];
    VectorD ut = musashiWorking();
    for (int k = 0; k < 5; ++k) ut[k] += d(rng);
    ut = ut.cwiseMax(m.lower()).cwiseMin(m.upper());
    const IkResult r = m.solve(musashiWorking(), m.tip(ut, tool), tool);
    ++n;
    if (r.tip_error < 1e-3) ++reached;
    EXPECT_TRUE((r.u.array() >= m.lower().array()).all() && (r.u.array() <= m.upper().array()).all())
        << "target " << i << " left the joint limits";
    EXPECT_NEAR((m.tip(r.u, tool) - r.tip).norm(), 0.0, 1e-12) << "the reported tip is the command's";
  }
  // 1 mm for targets the arm can reach; damped least squares from another posture may stall at
  // a joint limit for a few (the PR2's test allows 2 of 20)
  RecordProperty("reached_within_1mm", reached);
  EXPECT_GE(reached, 27) << reached << " of " << n << " within 1 mm";
  // A target beyond the arm's reach (2 m ahead of a 1.1 m arm and tool): best effort, in limits.
  RigidTool tool;
  tool.phi_tool = 0.5236;
  const IkResult far = m.solve(musashiWorking(), Eigen::Vector3d(2.5, 0.3, 0.0), tool);
  EXPECT_GT(far.tip_error, 1.0) << "an unreachable target cannot be reached";
  EXPECT_TRUE((far.u.array() >= m.lower().array()).all() && (far.u.array() <= m.upper().array()).all());
  EXPECT_THROW(m.solve(VectorD::Zero(7), Eigen::Vector3d(0.8, 0.3, 0.0), tool), std::invalid_argument)
      << "a PR2-sized command";
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
