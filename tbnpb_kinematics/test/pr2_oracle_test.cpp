// The analytic PR2 arm (the test oracle) against the URDF the stack ships: its constants are the
// URDF's (read with urdfdom, independently of KDL), and the URDF-driven kinematics through KDL
// give its tool frames and duster tips to 1e-9 m over random postures.
#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <random>
#include <sstream>

#include "tbnpb_kinematics/chain_kinematics.h"
#include "tbnpb_kinematics/rigid_tool.h"
#include "tbnpb_kinematics/tree_kinematics.h"
#include "tbnpb_kinematics_test/pr2_arm_oracle.h"

using tbnpb_kinematics::ChainKinematics;
using tbnpb_kinematics::RigidTool;
using tbnpb_kinematics_test::Pr2ArmGeometry;

namespace {

const std::string& pr2Urdf() {
  static const std::string xml = tbnpb_kinematics::readFile(TBNPB_URDF_DIR "/pr2_arm.urdf");
  return xml;
}

const std::vector<std::string> kArm(Pr2ArmGeometry::kJointNames.begin(), Pr2ArmGeometry::kJointNames.end());

// The joint's origin in its parent, checked to be a pure translation, and its axis.
struct UrdfJoint {
  Eigen::Vector3d xyz, axis;
  urdf::JointConstSharedPtr joint;
};

UrdfJoint urdfJoint(const urdf::ModelInterface& m, const std::string& name) {
  const urdf::JointConstSharedPtr j = m.getJoint(name);
  if (!j) throw std::runtime_error("no joint " + name);
  const urdf::Pose& o = j->parent_to_joint_origin_transform;
  double r, p, y;
  o.rotation.getRPY(r, p, y);
  EXPECT_EQ(r, 0.0) << name;
  EXPECT_EQ(p, 0.0) << name;
  EXPECT_EQ(y, 0.0) << name;
  return {{o.position.x, o.position.y, o.position.z}, {j->axis.x, j->axis.y, j->axis.z}, j};
}

constexpr double kTol = 1e-9;  // [m]: both are double-precision products of ~10 transforms

}  // namespace

TEST(Pr2Oracle, ConstantsAreTheUrdfs) {
  const urdf::ModelInterfaceSharedPtr m = urdf::parseURDF(pr2Urdf());
  ASSERT_TRUE(m);
  using G = Pr2ArmGeometry;
  EXPECT_EQ(urdfJoint(*m, "base_footprint_joint").xyz, Eigen::Vector3d(0, 0, G::kBaseZ));
  const UrdfJoint torso = urdfJoint(*m, "torso_lift_joint");
  EXPECT_EQ(torso.xyz, Eigen::Vector3d(G::kTorsoX, 0, G::kTorsoZ));
  EXPECT_EQ(torso.axis, Eigen::Vector3d::UnitZ());
  EXPECT_EQ(torso.joint->type, urdf::Joint::PRISMATIC);
  // the chain from torso_lift_link to r_gripper_tool_frame: the oracle's translations and axes
  const std::vector<std::pair<std::string, Eigen::Vector3d>> offsets = {{"r_shoulder_pan_joint", {0, G::kShoulderY, 0}},
                                                                        {"r_shoulder_lift_joint", {G::kUpperArm, 0, 0}},
                                                                        {"r_upper_arm_roll_joint", {0, 0, 0}},
                                                                        {"r_upper_arm_joint", {0, 0, 0}},
                                                                        {"r_elbow_flex_joint", {G::kForearm, 0, 0}},
                                                                        {"r_forearm_roll_joint", {0, 0, 0}},
                                                                        {"r_forearm_joint", {0, 0, 0}},
                                                                        {"r_wrist_flex_joint", {G::kWrist, 0, 0}},
                                                                        {"r_wrist_roll_joint", {0, 0, 0}},
                                                                        {"r_gripper_palm_joint", {0, 0, 0}},
                                                                        {"r_gripper_tool_joint", {G::kTool, 0, 0}}};
  std::string link = "r_gripper_tool_frame";
  for (auto it = offsets.rbegin(); it != offsets.rend(); ++it) {
    const UrdfJoint j = urdfJoint(*m, it->first);
    EXPECT_EQ(j.joint->child_link_name, link) << it->first << ": the chain is not the oracle's";
    EXPECT_EQ(j.xyz, it->second) << it->first;
    link = j.joint->parent_link_name;
  }
  EXPECT_EQ(link, "torso_lift_link");
  const Eigen::Vector3d axes[7] = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX(),
                                   Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                   Eigen::Vector3d::UnitX()};
  for (int i = 0; i < 7; ++i) {
    const UrdfJoint j = urdfJoint(*m, G::kJointNames[i]);
    EXPECT_EQ(j.axis, axes[i]) << G::kJointNames[i];
    if (j.joint->type == urdf::Joint::CONTINUOUS) {
      // the oracle's range of a continuous joint is one turn
      EXPECT_EQ(G::kLower[i], -M_PI) << G::kJointNames[i];
      EXPECT_EQ(G::kUpper[i], M_PI) << G::kJointNames[i];
    } else {
      ASSERT_EQ(j.joint->type, urdf::Joint::REVOLUTE) << G::kJointNames[i];
      EXPECT_EQ(G::kLower[i], j.joint->limits->lower) << G::kJointNames[i];
      EXPECT_EQ(G::kUpper[i], j.joint->limits->upper) << G::kJointNames[i];
    }
  }
  // and the chain's limits as the shared kinematics reads them
  const ChainKinematics chain(pr2Urdf(), "base_link", "r_gripper_tool_frame", kArm);
  for (int i = 0; i < 7; ++i) {
    if (std::isinf(chain.lower()[i])) {
      EXPECT_EQ(m->getJoint(G::kJointNames[i])->type, urdf::Joint::CONTINUOUS);
      continue;
    }
    EXPECT_EQ(chain.lower()[i], G::kLower[i]) << G::kJointNames[i];
    EXPECT_EQ(chain.upper()[i], G::kUpper[i]) << G::kJointNames[i];
  }
}

TEST(Pr2Oracle, KdlEqualsTheOracle) {
  ChainKinematics chain(pr2Urdf(), "base_link", "r_gripper_tool_frame", kArm);
  ASSERT_EQ(chain.heldJoints(), std::vector<std::string>{"torso_lift_joint"});
  const tbnpb_kinematics::TreeKinematics tree(pr2Urdf());
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worst = 0;
  for (int i = 0; i < 200; ++i) {
    Pr2ArmGeometry arm;
    arm.torso_lift = 0.33 * unit(rng);
    ASSERT_TRUE(chain.setHeldJoint("torso_lift_joint", arm.torso_lift));
    Eigen::VectorXd q(7);
    // within the limits, and for a quarter of the postures anywhere in +-4 rad
    for (int k = 0; k < 7; ++k) {
      q[k] = i % 4 ? Pr2ArmGeometry::kLower[k] + unit(rng) * (Pr2ArmGeometry::kUpper[k] - Pr2ArmGeometry::kLower[k])
                   : -4 + 8 * unit(rng);
    }
    const Eigen::Isometry3d oracle = arm.toolFrame(q);
    const Eigen::Isometry3d kdl = chain.pose(q);
    EXPECT_NEAR((kdl.translation() - oracle.translation()).norm(), 0.0, kTol) << "posture " << i;
    EXPECT_NEAR((kdl.linear() - oracle.linear()).norm(), 0.0, kTol) << "posture " << i;
    RigidTool tool;
    tool.l_tool = 0.2 + 0.6 * unit(rng);
    tool.phi_tool = -0.5 + 2.0 * unit(rng);
    const double e = (tbnpb_kinematics::rigidToolTip(kdl, tool) - arm.dusterTip(q, tool.l_tool, tool.phi_tool)).norm();
    EXPECT_NEAR(e, 0.0, kTol) << "posture " << i;
    worst = std::max(worst, e);
    // the whole tree: base_link and the tool frame in base_footprint
    Eigen::VectorXd qt = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(tree.joints().size()));
    for (int k = 0; k < 7; ++k) qt[tree.jointIndex(kArm[k])] = q[k];
    qt[tree.jointIndex("torso_lift_joint")] = arm.torso_lift;
    const Eigen::Isometry3d t = tree.linkPose("base_link", qt).inverse() * tree.linkPose("r_gripper_tool_frame", qt);
    EXPECT_NEAR((t.translation() - oracle.translation()).norm(), 0.0, kTol) << "posture " << i;
    EXPECT_NEAR(tree.linkPose("base_link", qt).translation().z(), Pr2ArmGeometry::kBaseZ, kTol);
  }
  std::ostringstream text;
  text << worst;
  RecordProperty("worst_tip_difference_m", text.str());
}

TEST(Pr2Oracle, ForwardKinematicsByHand) {
  Pr2ArmGeometry arm;
  arm.torso_lift = 0.0;
  const double reach = 0.1 + 0.4 + 0.321 + 0.18;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  Eigen::Vector3d t = arm.toolFrame(q).translation();
  EXPECT_NEAR(t.x(), -0.05 + reach, 1e-12);
  EXPECT_NEAR(t.y(), -0.188, 1e-12);
  EXPECT_NEAR(t.z(), 0.739675, 1e-12);
  q[3] = -M_PI / 2;  // elbow up
  t = arm.toolFrame(q).translation();
  EXPECT_NEAR(t.x(), 0.45, 1e-12);
  EXPECT_NEAR(t.z(), 0.739675 + 0.501, 1e-12);
  // stick straight ahead at phi 0, hanging cloth 0.1 below its end
  q.setZero();
  Eigen::Vector3d tip = arm.dusterTip(q, 0.5, 0.0);
  EXPECT_NEAR(tip.x(), -0.05 + reach + 0.5, 1e-12);
  EXPECT_NEAR(tip.z(), 0.739675 - 0.1, 1e-12);
  // phi 90 deg: stick straight down
  tip = arm.dusterTip(q, 0.5, M_PI / 2);
  EXPECT_NEAR(tip.x(), -0.05 + reach, 1e-12);
  EXPECT_NEAR(tip.z(), 0.739675 - 0.5 - 0.1, 1e-12);
}
