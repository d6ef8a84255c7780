// The kinematic dataset's arm from the URDF (what make_kinematic_dataset samples) against the
// analytic PR2 of the tests: the same joints and sampling ranges, so the same postures for a
// seed, and the same tips to 1e-9 m.
#include <gtest/gtest.h>

#include "tbnpb_core_test/pr2_duster_arm.h"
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
  EXPECT_THROW(pr2DusterArm("<robot"), std::runtime_error);
  EXPECT_THROW(urdfDusterArm(pr2Urdf(), "base_link", "torso_lift_link", "no_frame"), std::runtime_error);
  EXPECT_THROW(
      urdfDusterArm(pr2Urdf(), "base_link", "torso_lift_link", "r_gripper_tool_frame", {{"head_pan_joint", 0}}),
      std::runtime_error)
      << "the head is not on the arm's chain";
  EXPECT_THROW(
      urdfDusterArm(pr2Urdf(), "base_link", "torso_lift_link", "r_gripper_tool_frame", {{"r_elbow_flex_joint", 0}}),
      std::runtime_error)
      << "a joint of u cannot be held";
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
