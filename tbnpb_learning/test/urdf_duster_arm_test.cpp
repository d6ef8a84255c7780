// The kinematic dataset's arm from the URDF (what make_kinematic_dataset samples) against the
// analytic PR2 of the tests: the same joints and sampling ranges, so the same postures for a
// seed, and the same tips to 1e-9 m; and the MusashiLarm's arm with psi through the same rule.
#include <gtest/gtest.h>

#include <cmath>

#include "tbnpb_core_test/pr2_duster_arm.h"
#include "tbnpb_kinematics/chain_kinematics.h"
#include "tbnpb_kinematics/tree_kinematics.h"
#include "tbnpb_learning/urdf_duster_arm.h"

using namespace tbnpb;

namespace {

const std::string& pr2Urdf() {
  static const std::string xml = tbnpb_kinematics::readFile(TBNPB_PR2_URDF);
  return xml;
}

}  // namespace

TEST(UrdfDusterArm, IsTheAnalyticPr2) {
  for (double torso : {0.0, 0.3}) {
    const DusterArm urdf = pr2DusterArm(pr2Urdf(), torso);
    const DusterArm analytic = tbnpb_core_test::analyticPr2DusterArm(torso);
    EXPECT_EQ(urdf.joint_names, analytic.joint_names);
    EXPECT_EQ(urdf.lower, analytic.lower) << "the URDF's limits, continuous joints -pi .. pi";
    EXPECT_EQ(urdf.upper, analytic.upper);
    EXPECT_EQ(urdf.frame_id, "base_link");
    // the datasets of make_kinematic_dataset's defaults and of a centred sample, seed for seed
    const std::vector<double> centre = {0.08, 0.114, 0.629, -0.341, -0.757, -1.755, 0.041};
    for (bool centred : {false, true}) {
      const Dataset a = kinematicDusterDataset(urdf, {0.3, 0.5, 0.7}, {0.0, M_PI / 6, M_PI / 3}, 40, 3, 1.0,
                                               centred ? centre : std::vector<double>{}, 0.35);
      const Dataset b = kinematicDusterDataset(analytic, {0.3, 0.5, 0.7}, {0.0, M_PI / 6, M_PI / 3}, 40, 3, 1.0,
                                               centred ? centre : std::vector<double>{}, 0.35);
      ASSERT_EQ(a.size(), 360);
      ASSERT_EQ(a.size(), b.size());
      EXPECT_EQ(a.labels, b.labels);
      EXPECT_EQ(a.state, b.state);
      EXPECT_EQ(a.U, b.U) << "the same postures";
      EXPECT_LT((a.X - b.X).cwiseAbs().maxCoeff(), 1e-9) << "the same tips";
    }
  }
}

TEST(UrdfDusterArm, RefusesWhatIsNotThere) {
  const std::vector<std::string> arm = chainJoints(pr2Urdf(), "torso_lift_link", "r_gripper_tool_frame");
  ASSERT_EQ(arm.size(), 7u);
  EXPECT_EQ(arm.front(), "r_shoulder_pan_joint");
  EXPECT_THROW(pr2DusterArm("<robot"), std::runtime_error);
  EXPECT_THROW(urdfDusterArm(pr2Urdf(), "base_link", "no_frame", arm), std::runtime_error);
  EXPECT_THROW(urdfDusterArm(pr2Urdf(), "base_link", "r_gripper_tool_frame", {"head_pan_joint"}), std::runtime_error)
      << "the head is not on the arm's chain";
  EXPECT_THROW(urdfDusterArm(pr2Urdf(), "base_link", "r_gripper_tool_frame", arm, {{"head_pan_joint", 0}}),
               std::runtime_error)
      << "nor can it be held";
  EXPECT_THROW(urdfDusterArm(pr2Urdf(), "base_link", "r_gripper_tool_frame", arm, {{"r_elbow_flex_joint", 0}}),
               std::runtime_error)
      << "a joint of u cannot be held";
}

// Another robot through the same rule: the MusashiLarm's five arm joints with its wrist held at
// 0, against the controller's rule written out (tool frame pose from the chain, the stick along
// R_z(psi) R_y(phi) x, the cloth 0.1 m below), and psi turning the stick about the tool's z axis.
TEST(UrdfDusterArm, AnyRobotAndPsi) {
  const std::string xml = tbnpb_kinematics::readFile(TBNPB_MUSASHI_URDF);
  const std::vector<std::string> joints = {"l_shoulder_p_joint", "l_shoulder_r_joint", "l_shoulder_y_joint",
                                           "l_elbow_p_joint", "l_elbow_y_joint"};
  const DusterArm arm = urdfDusterArm(xml, "base_link", "l_hand_tool_frame", joints);
  EXPECT_EQ(arm.joint_names, joints);
  const tbnpb_kinematics::ChainKinematics chain(xml, "base_link", "l_hand_tool_frame", joints);
  VectorD q(5);
  q << -0.6, 0.15, 0.0, -0.9, 0.0;
  for (double psi : {-M_PI / 6, 0.0, M_PI / 6}) {
    const Eigen::Isometry3d frame = chain.pose(q);
    const Eigen::Vector3d dir(std::cos(psi) * std::cos(M_PI / 6), std::sin(psi) * std::cos(M_PI / 6),
                              -std::sin(M_PI / 6));
    const Eigen::Vector3d expected = frame * (0.5 * dir) - Eigen::Vector3d(0, 0, 0.1);
    EXPECT_LT((arm.tip(q, 0.5, M_PI / 6, psi) - expected).norm(), 1e-12) << "psi " << psi;
  }
  const Dataset d = kinematicDusterDataset(arm, {0.5}, {0.0, M_PI / 6}, 10, 4, 1.0, {-0.6, 0.15, 0.0, -0.9, 0.0}, 0.35,
                                           {0.0, M_PI / 6});
  EXPECT_EQ(d.labels, (std::vector<std::string>{"l500_phi0", "l500_phi0_psi30", "l500_phi30", "l500_phi30_psi30"}));
  EXPECT_LE((d.U.colwise() - q).cwiseAbs().maxCoeff(), 0.35 + 1e-12) << "within the spread of the centre";
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
