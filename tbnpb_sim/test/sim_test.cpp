// The simulator's core: URDF and forward kinematics, the duster's physics, the camera, and
// the arm following commands.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "pr2_test_support.h"
#include "tbnpb_kinematics_test/pr2_arm_oracle.h"
#include "tbnpb_sim/pr2_sim.h"

using namespace tbnpb_sim;

namespace {

using tbnpb_sim_test::pr2Model;

SimParams params(double lift = 0.0) {
  SimParams p;
  p.initial["torso_lift_joint"] = 0.0;
  p.initial["r_shoulder_lift_joint"] = lift;
  return p;
}

using tbnpb_sim_test::run;

constexpr double kReach = 0.1 + 0.4 + 0.321 + 0.18;

}  // namespace

TEST(RobotModel, LoadsThePr2Arm) {
  // the arm's limits: the analytic arm's (tbnpb_kinematics' test oracle, whose own test checks
  // them against the URDF with urdfdom), and the shared kinematics' for every movable joint
  using tbnpb_kinematics_test::Pr2ArmGeometry;
  for (int i = 0; i < 7; ++i) {
    const JointInfo* j = pr2Model().joint(Pr2ArmGeometry::kJointNames[i]);
    ASSERT_NE(j, nullptr) << Pr2ArmGeometry::kJointNames[i];
    if (j->type == JointInfo::kContinuous) continue;
    EXPECT_EQ(j->lower, Pr2ArmGeometry::kLower[i]) << j->name;
    EXPECT_EQ(j->upper, Pr2ArmGeometry::kUpper[i]) << j->name;
  }
  int movable = 0;
  for (const JointInfo& j : pr2Model().joints()) {
    if (!j.movable()) continue;
    ++movable;
    const int k = pr2Model().kinematics().jointIndex(j.name);
    ASSERT_GE(k, 0) << j.name;
    if (j.limited()) {
      EXPECT_EQ(pr2Model().kinematics().joints()[k].lower, j.lower) << j.name;
      EXPECT_EQ(pr2Model().kinematics().joints()[k].upper, j.upper) << j.name;
    }
  }
  EXPECT_EQ(movable, static_cast<int>(pr2Model().kinematics().joints().size()));
  EXPECT_EQ(pr2Model().joint("r_forearm_roll_joint")->type, JointInfo::kContinuous);
  EXPECT_EQ(pr2Model().rootLink(), "base_footprint");
  EXPECT_GT(pr2Model().mass("r_upper_arm_link"), 1.0);
  EXPECT_THROW(RobotModel("<robot"), std::runtime_error);
}

TEST(RobotModel, ForwardKinematicsByHand) {
  // tool frame in base_link: torso joint (-0.05, 0, 0.739675), shoulder y -0.188, reach 1.001 m
  auto tool = [](const std::map<std::string, double>& q) -> Eigen::Vector3d {
    return (pr2Model().linkPose("base_link", q).inverse() * pr2Model().linkPose("r_gripper_tool_frame", q))
        .translation();
  };
  Eigen::Vector3d t = tool({});
  EXPECT_NEAR(t.x(), -0.05 + kReach, 1e-9);
  EXPECT_NEAR(t.y(), -0.188, 1e-9);
  EXPECT_NEAR(t.z(), 0.739675, 1e-9);
  t = tool({{"torso_lift_joint", 0.2}, {"r_shoulder_pan_joint", -M_PI / 2}});
  EXPECT_NEAR(t.x(), -0.05, 1e-9);
  EXPECT_NEAR(t.y(), -0.188 - kReach, 1e-9);
  EXPECT_NEAR(t.z(), 0.939675, 1e-9);
  t = tool({{"r_elbow_flex_joint", -M_PI / 2}});
  EXPECT_NEAR(t.x(), 0.45, 1e-9);
  EXPECT_NEAR(t.z(), 0.739675 + 0.501, 1e-9);
  // base_link is 0.051 above base_footprint
  EXPECT_NEAR(pr2Model().linkPose("base_link", {}).translation().z(), 0.051, 1e-12);
  // every link's pose, through the map interface the simulator uses, against the analytic arm
  tbnpb_kinematics_test::Pr2ArmGeometry arm;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int n = 0; n < 50; ++n) {
    std::map<std::string, double> q = {{"torso_lift_joint", 0.15 + 0.15 * unit(rng)}, {"head_pan_joint", unit(rng)}};
    arm.torso_lift = q["torso_lift_joint"];
    Eigen::VectorXd u(7);
    for (int i = 0; i < 7; ++i) q[tbnpb_kinematics_test::Pr2ArmGeometry::kJointNames[i]] = u[i] = 2 * unit(rng);
    const auto poses = pr2Model().forwardKinematics(q);
    EXPECT_EQ(poses.size(), pr2Model().kinematics().linkNames().size());
    const Eigen::Isometry3d t = poses.at("base_link").inverse() * poses.at("r_gripper_tool_frame");
    EXPECT_NEAR((t.matrix() - arm.toolFrame(u).matrix()).norm(), 0.0, 1e-9) << "posture " << n;
  }
}

TEST(Duster, ClothHangsATenthOfAMetreBelowTheStickEnd) {
  for (const char* tool : {"normal", "connected"}) {
    GraspState g;
    g.tool_type = tool;
    g.l_tool = 0.5;
    Pr2Sim sim(pr2Model(), params(), {}, g);
    run(sim, 3.0);
    const Eigen::Vector3d below = sim.duster().stickEnd() - sim.duster().tip();
    // the method's rule: the tip hangs 0.1 m below the stick end; +-0.02 m
    EXPECT_NEAR(below.z(), 0.1, 0.02) << tool;
    EXPECT_LT(std::hypot(below.x(), below.y()), 0.01) << tool << ": the cloth does not hang straight down";
    // a level stick of 0.5 m: the end is 0.5 m ahead of the hand (the normal tool does not sag)
    if (std::string(tool) == "normal") {
      EXPECT_NEAR(sim.duster().stickEnd().x() - sim.linkPose("r_gripper_tool_frame").translation().x(), 0.5, 0.005);
    }
  }
}

TEST(Duster, ClothSwingsWhenTheArmMoves) {
  Pr2Sim sim(pr2Model(), params(), {}, GraspState());
  run(sim, 1.0);
  std::string why;
  ASSERT_TRUE(sim.setTargets({"r_shoulder_pan_joint"}, {-0.6}, why)) << why;
  double max_dev = 0;
  for (int i = 0; i < 1500; ++i) {
    sim.step();
    const Eigen::Vector3d d = sim.duster().stickEnd() - sim.duster().tip();
    max_dev = std::max(max_dev, std::hypot(d.x(), d.y()));
  }
  EXPECT_GT(max_dev, 0.01) << "the cloth stayed rigidly under the stick end";
}

TEST(Duster, ConnectedToolBendsMoreAtPhi60) {
  // Gripper pointing 75 deg down (shoulder lift 1.3 rad): at phi 0 the stick is 15 deg from
  // vertical, at phi 60 it is 45 deg past vertical, so gravity bends the foam joint more.
  double bend[2];
  for (int i = 0; i < 2; ++i) {
    GraspState g;
    g.tool_type = "connected";
    g.phi_tool = i == 0 ? 0.0 : M_PI / 3;
    Pr2Sim sim(pr2Model(), params(1.3), {}, g);
    run(sim, 3.0);
    bend[i] = sim.duster().bendAngle();
  }
  EXPECT_GT(bend[1], bend[0] + 0.05) << "bend at phi 0: " << bend[0] << " rad, at phi 60: " << bend[1] << " rad";
}

TEST(Duster, LargePushSlipsSmallPushDoesNot) {
  for (double force : {1.0, 20.0}) {
    Pr2Sim sim(pr2Model(), params(), {}, GraspState());
    run(sim, 1.0);
    const GraspState before = sim.grasp();
    EXPECT_NEAR(before.phi_tool, 0.0, 0.01);
    EXPECT_NEAR(before.l_tool, 0.5, 0.005);
    std::string why;
    ASSERT_TRUE(sim.push({0, 0, -force}, 0.3, why)) << why;  // down at the stick end
    run(sim, 2.0);
    const double dphi = sim.grasp().phi_tool - before.phi_tool;
    if (force < 5) {
      EXPECT_LT(std::abs(dphi), 0.01) << force << " N slipped the grasp by " << dphi << " rad";
    } else {
      EXPECT_GT(dphi, 0.1) << force << " N did not slip the grasp";
    }
  }
}

TEST(Duster, BadGraspsAreRefused) {
  Pr2Sim sim(pr2Model(), params(), {}, GraspState());
  std::string why;
  GraspState g;
  g.tool_type = "hose";
  EXPECT_FALSE(sim.setGrasp(g, why));
  EXPECT_NE(why.find("hose"), std::string::npos);
  g = GraspState();
  g.l_tool = 2.0;
  EXPECT_FALSE(sim.setGrasp(g, why));
  g.l_tool = NAN;
  EXPECT_FALSE(sim.setGrasp(g, why));
  EXPECT_FALSE(sim.push({0, 0, NAN}, 1.0, why));
  EXPECT_FALSE(sim.push({0, 0, 1}, -1.0, why));
  EXPECT_NEAR(sim.grasp().l_tool, 0.5, 1e-6);
  g = GraspState();
  g.l_tool = 0.7;
  g.phi_tool = M_PI / 6;
  EXPECT_TRUE(sim.setGrasp(g, why)) << why;
  EXPECT_NEAR(sim.grasp().l_tool, 0.7, 1e-6);
  EXPECT_NEAR(sim.grasp().phi_tool, M_PI / 6, 1e-6);
  EXPECT_EQ(sim.grasp().label(), "l700_phi30");
}

TEST(Camera, KnownSceneRendersWhereGeometrySays) {
  // Camera at the origin looking along +x (optical z = world x, optical x = -world y).
  Eigen::Isometry3d cam = Eigen::Isometry3d::Identity();
  cam.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  CameraParams p = CameraParams().scaled(160, 120);
  DepthCamera camera(p);
  const std::vector<Primitive> scene = {Primitive::sphere({2.0, 0, 0}, 0.5, {1, 0, 0}),
                                        Primitive::plane({0, 0, -1.0}, {0, 0, 1}, {0, 1, 0})};
  DepthImage img;
  camera.render(scene, cam, img, false);
  auto at = [&](int u, int v) { return Eigen::Vector3f(&img.xyz[3 * static_cast<size_t>(v * img.width + u)]); };
  auto color = [&](int u, int v) { return img.rgb[3 * static_cast<size_t>(v * img.width + u)]; };
  // the centre ray (u = cx, v = cy) meets the sphere's front at depth 1.5
  const int cu = static_cast<int>(p.cx + 0.5), cv = static_cast<int>(p.cy + 0.5);
  EXPECT_NEAR(at(cu, cv).z(), 2.0 - 0.5, 0.01);
  EXPECT_EQ(color(cu, cv), 255);
  // the bottom row sees the floor 1 m below: depth = 1 / slope of the ray
  const int vb = img.height - 1;
  const double slope = (vb - p.cy) / p.fy;
  EXPECT_NEAR(at(0, vb).z(), 1.0 / slope, 1e-3);
  EXPECT_NEAR(at(0, vb).y(), 1.0, 1e-3);  // optical y is down
  // the top row sees nothing: NaN
  EXPECT_TRUE(std::isnan(at(0, 0).z()));
  EXPECT_TRUE(std::isnan(at(img.width - 1, 0).x()));
  // with noise: still close, some pixels invalid at the sphere's rim
  DepthImage noisy;
  camera.render(scene, cam, noisy, true);
  EXPECT_LT(noisy.valid, img.valid);
  EXPECT_GT(noisy.valid, img.valid / 2);
}

TEST(Camera, TheDusterIsInViewOfTheHead) {
  SimParams sp = params();
  sp.initial["head_tilt_joint"] = 0.5;
  sp.initial["torso_lift_joint"] = 0.3;
  Pr2Sim sim(pr2Model(), sp, {}, GraspState());
  run(sim, 0.5);
  DepthCamera camera(CameraParams().scaled(320, 240));
  DepthImage img;
  sim.render(camera, img);
  int cloth = 0;
  for (size_t k = 0; k < img.rgb.size() / 3; ++k) {
    if (img.rgb[3 * k] == 255 && img.rgb[3 * k + 1] < 40 && std::isfinite(img.xyz[3 * k])) ++cloth;
  }
  EXPECT_GT(cloth, 20) << "the cloth is not in the camera's view";
}

TEST(Arm, FollowsTrajectoriesWithinLimits) {
  for (const char* mode : {"pd", "kinematic"}) {
    SimParams sp = params();
    sp.control_mode = mode;
    Pr2Sim sim(pr2Model(), sp, {}, GraspState());
    Trajectory t;
    t.joints = {"r_shoulder_pan_joint", "r_elbow_flex_joint"};
    t.times = {0.5, 1.0};
    t.positions = {{-0.3, -0.5}, {-0.5, -1.0}};
    std::string why;
    ASSERT_TRUE(sim.setTrajectory(t, why)) << why;
    run(sim, 3.0);
    EXPECT_NEAR(sim.positions().at("r_shoulder_pan_joint"), -0.5, 2e-3) << mode;
    EXPECT_NEAR(sim.positions().at("r_elbow_flex_joint"), -1.0, 2e-3) << mode;
    EXPECT_TRUE(sim.settled({2e-3, 2e-2})) << mode;
    bool clamped = false;
    ASSERT_TRUE(sim.setTargets({"r_elbow_flex_joint"}, {1.0}, why, &clamped));
    EXPECT_TRUE(clamped);
    run(sim, 3.0);
    EXPECT_NEAR(sim.positions().at("r_elbow_flex_joint"), 0.0, 1e-9) << "beyond the upper limit 0";
    EXPECT_FALSE(sim.setTargets({"r_elbow_joint"}, {0.0}, why));
    EXPECT_NE(why.find("r_elbow_joint"), std::string::npos);
    EXPECT_FALSE(sim.setTargets({"r_elbow_flex_joint"}, {NAN}, why));
    t.times = {1.0, 0.5};
    EXPECT_FALSE(sim.setTrajectory(t, why));
  }
}

TEST(Arm, SoftLimitsHoldTheArmAsTheSafetyControllerDoes) {
  // the URDF's <safety_controller> limits (pr2_description's): read, and inside the hard ones
  const JointInfo* elbow = pr2Model().joint("r_elbow_flex_joint");
  EXPECT_DOUBLE_EQ(elbow->soft_upper, -0.15);
  EXPECT_DOUBLE_EQ(elbow->soft_lower, -2.1213);
  EXPECT_DOUBLE_EQ(pr2Model().joint("r_upper_arm_roll_joint")->soft_upper, 0.65);
  EXPECT_DOUBLE_EQ(pr2Model().joint("r_shoulder_lift_joint")->soft_lower, -0.3536);
  for (const JointInfo& j : pr2Model().joints()) {
    if (!j.limited()) continue;
    EXPECT_LE(j.lower, j.soft_lower) << j.name;
    EXPECT_LT(j.soft_lower, j.soft_upper) << j.name;
    EXPECT_LE(j.soft_upper, j.upper) << j.name;
  }
  for (bool soft : {false, true}) {
    SimParams sp = params();
    sp.soft_limits = soft;
    Pr2Sim sim(pr2Model(), sp, {}, GraspState());
    std::string why;
    bool clamped = false;
    ASSERT_TRUE(sim.setTargets({"r_elbow_flex_joint"}, {-0.05}, why, &clamped)) << why;
    EXPECT_EQ(clamped, soft);
    run(sim, 3.0);
    // PD tracking settles within 2 mrad (FollowsTrajectoriesWithinLimits)
    EXPECT_NEAR(sim.positions().at("r_elbow_flex_joint"), soft ? -0.15 : -0.05, 2e-3) << soft;
  }
}

TEST(Arm, AHoldStopsTheArmWhereItIs) {
  Pr2Sim sim(pr2Model(), params(), {}, GraspState());
  std::string why;
  ASSERT_TRUE(sim.setTargets({"r_shoulder_pan_joint"}, {-1.5}, why)) << why;
  run(sim, 0.3);  // on its way: 2.088 rad/s at most
  const double moving = sim.positions().at("r_shoulder_pan_joint");
  ASSERT_LT(moving, -0.1);
  ASSERT_GT(moving, -1.4);
  sim.hold();
  run(sim, 2.0);
  // it stops within the distance its PD loop brakes over (25 rad/s: a few hundredths of a rad
  // at this speed), far from the command it had
  EXPECT_NEAR(sim.positions().at("r_shoulder_pan_joint"), moving, 0.15);
  EXPECT_TRUE(sim.settled({2e-3, 2e-2}));
}

TEST(Arm, RealProfileOffsetsTheJoints) {
  SimParams sp = params();
  sp.joint_offsets["r_shoulder_pan_joint"] = 0.02;
  Pr2Sim real(pr2Model(), sp, {}, GraspState());
  Pr2Sim ideal(pr2Model(), params(), {}, GraspState());
  const double dy = real.linkPose("r_gripper_tool_frame").translation().y() -
                    ideal.linkPose("r_gripper_tool_frame").translation().y();
  EXPECT_NEAR(dy, kReach * std::sin(0.02), 1e-6);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
