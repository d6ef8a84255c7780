// The "real robot" profile's error sources in the simulator's core: the camera's depth steps, the
// head camera where a calibration puts it, the joint loops' deflection under load, and a stick
// that bends.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "pr2_test_support.h"
#include "tbnpb_sim/pr2_sim.h"

using namespace tbnpb_sim;

namespace {

using tbnpb_sim_test::pr2Model;

SimParams working() {
  SimParams p;
  p.initial = {{"torso_lift_joint", 0.3},      {"head_tilt_joint", 0.5},      {"r_shoulder_pan_joint", -0.3},
               {"r_shoulder_lift_joint", 0.2}, {"r_upper_arm_roll_joint", 0}, {"r_elbow_flex_joint", -1.2},
               {"r_forearm_roll_joint", 0},    {"r_wrist_flex_joint", -0.6},  {"r_wrist_roll_joint", 0}};
  return p;
}

// the PR2's arm controller gains (pr2_controller_configuration/pr2_arm_controllers.yaml)
SimParams withPr2Loops() {
  SimParams p = working();
  p.pid["r_shoulder_pan_joint"] = {2400, 800, 4};
  p.pid["r_shoulder_lift_joint"] = {1200, 700, 4};
  p.pid["r_upper_arm_roll_joint"] = {1000, 600, 4};
  p.pid["r_elbow_flex_joint"] = {700, 450, 4};
  p.pid["r_forearm_roll_joint"] = {300, 300, 2};
  p.pid["r_wrist_flex_joint"] = {300, 300, 2};
  p.pid["r_wrist_roll_joint"] = {300, 300, 2};
  p.counterbalance_residual = {{"r_shoulder_lift_joint", 2.0}, {"r_elbow_flex_joint", 2.0}};
  return p;
}

using tbnpb_sim_test::run;

double largestDeflection(const Pr2Sim& sim) {
  double worst = 0;
  for (const auto& kv : sim.deflections()) worst = std::max(worst, std::abs(kv.second));
  return worst;
}

}  // namespace

TEST(DepthSteps, GrowWithTheSquareOfTheDepth) {
  const double c = 2.9e-3;  // [m] at 1 m
  for (double z : {0.5, 1.0, 2.0}) {
    // the next level beyond z's: a step of c z^2 (to 1 %), and z within half a step of its level
    const double level = quantizeDepth(z, c);
    double next = level;
    for (double dz = 1e-5; next == level; dz += 1e-5) next = quantizeDepth(level + dz, c);
    const double step = next - level;
    // 1 / level - 1 / next = c exactly: a step of c * level * next, c z^2 to first order
    EXPECT_NEAR(step, c * level * next, 1e-9) << "at " << z << " m";
    EXPECT_NEAR(step, c * z * z, 0.02 * c * z * z) << "at " << z << " m";
    EXPECT_LE(std::abs(level - z), 0.5 * step + 1e-12) << "at " << z << " m";
  }
  EXPECT_DOUBLE_EQ(quantizeDepth(1.2345, 0.0), 1.2345);
  EXPECT_TRUE(std::isnan(quantizeDepth(std::nan(""), c)));
}

TEST(DepthSteps, TheCameraReportsOnlyTheLevels) {
  // a wall 1 m ahead, seen with noise: every depth on a level of the 2.9 mm steps, and several
  // levels in use (the noise spreads the wall over them)
  Eigen::Isometry3d cam = Eigen::Isometry3d::Identity();
  cam.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  CameraParams p = CameraParams().scaled(160, 120);
  p.depth_step_at_1m = 2.9e-3;
  DepthCamera camera(p);
  DepthImage img;
  camera.render({Primitive::plane({1.0, 0, 0}, {-1, 0, 0}, {1, 1, 1})}, cam, img, true);
  ASSERT_GT(img.valid, 1000);
  std::set<long> levels;
  for (int k = 0; k < img.width * img.height; ++k) {
    const float z = img.xyz[3 * static_cast<size_t>(k) + 2];
    if (!std::isfinite(z)) continue;
    const double inverse = 1.0 / (z * p.depth_step_at_1m);
    EXPECT_NEAR(inverse, std::round(inverse), 1e-3) << "depth " << z << " is not on a level";
    levels.insert(std::lround(inverse));
  }
  EXPECT_GE(levels.size(), 3u);
}

TEST(CameraMount, MovesTheCameraByTheCalibrationsOffset) {
  const Eigen::Vector3d xyz(-0.0047, 0.0070, -0.0229), rpy(-0.0077, -0.0314, 0.0034);
  Pr2Sim nominal(pr2Model(), working(), {}, GraspState());
  SimParams sp = working();
  sp.camera_mount_joint = "head_mount_kinect_rgb_joint";
  sp.camera_mount_xyz = xyz;
  Pr2Sim moved(pr2Model(), sp, {}, GraspState());
  // the URDF's camera is the nominal one; the true one is moved in the mount's parent frame
  const Eigen::Isometry3d urdf = nominal.linkPose(nominal.params().camera_frame);
  EXPECT_LT((nominal.cameraPose().matrix() - urdf.matrix()).norm(), 1e-12);
  const Eigen::Matrix3d parent = nominal.linkPose("head_mount_kinect_ir_link").linear();
  EXPECT_LT((moved.cameraPose().translation() - urdf.translation() - parent * xyz).norm(), 1e-9);
  EXPECT_LT((moved.cameraPose().linear() - urdf.linear()).norm(), 1e-9);
  // turned: by the rotation's angle, and about where the mount is (not moved)
  sp.camera_mount_xyz.setZero();
  sp.camera_mount_rpy = rpy;
  Pr2Sim turned(pr2Model(), sp, {}, GraspState());
  const Eigen::AngleAxisd turn(urdf.linear().transpose() * turned.cameraPose().linear());
  const Eigen::AngleAxisd expected(Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                                   Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                                   Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()));
  EXPECT_NEAR(turn.angle(), expected.angle(), 1e-9);
  EXPECT_LT((turned.cameraPose().translation() - urdf.translation()).norm(), 1e-9);
  // the point the URDF's camera sees 1 m ahead is seen ~31 mm aside by the turned one
  const Eigen::Vector3d ahead = urdf * Eigen::Vector3d(0, 0, 1.0);
  const Eigen::Vector3d seen = turned.cameraPose().inverse() * ahead;
  EXPECT_NEAR(std::hypot(seen.x(), seen.y()), expected.angle(), 2e-3);
}

TEST(CameraMount, RefusesAJointOffTheCamerasChain) {
  SimParams sp = working();
  sp.camera_mount_joint = "r_shoulder_pan_joint";  // movable
  EXPECT_THROW(Pr2Sim(pr2Model(), sp, {}, GraspState()), std::invalid_argument);
  sp.camera_mount_joint = "no_such_joint";
  EXPECT_THROW(Pr2Sim(pr2Model(), sp, {}, GraspState()), std::invalid_argument);
  sp.camera_mount_joint = "head_mount_kinect_rgb_joint";
  sp.camera_mount_xyz.x() = NAN;
  EXPECT_THROW(Pr2Sim(pr2Model(), sp, {}, GraspState()), std::invalid_argument);
}

TEST(JointLoad, TheToolsWeightAndTheCounterbalanceLoadTheShoulder) {
  Pr2Sim sim(pr2Model(), withPr2Loops(), {}, GraspState());
  // the duster: stick (l + butt) at 0.2 kg/m and the cloth
  const DusterParams dp;
  EXPECT_NEAR(sim.duster().mass(), dp.stick_mass_per_m * (0.5 + dp.butt) + dp.cloth_mass, 1e-6);
  // the arm reaches forward: the weight pulls the shoulder lift down (+ on the PR2), by the
  // tool's weight times its lever (0.5-1.2 m) and the counterbalance's 2 N m
  const double lift = sim.loadTorques().at("r_shoulder_lift_joint");
  const double tool = sim.duster().mass() * 9.81;
  EXPECT_GT(lift, 2.0 + 0.5 * tool);
  EXPECT_LT(lift, 2.0 + 1.2 * tool);
  // at rest from the start: the integral terms hold the load, nothing deflected
  run(sim, 0.5);
  EXPECT_LT(largestDeflection(sim), 1e-4);
}

TEST(JointLoad, AMoveLeavesTheArmOffItsCommandUntilTheIntegralCatchesUp) {
  Pr2Sim sim(pr2Model(), withPr2Loops(), {}, GraspState());
  run(sim, 1.0);
  Trajectory t;
  t.joints = {"r_shoulder_lift_joint", "r_elbow_flex_joint"};
  t.times = {1.0};
  t.positions = {{-0.1, -0.9}};  // up, against gravity
  std::string why;
  ASSERT_TRUE(sim.setTrajectory(t, why)) << why;
  run(sim, 1.3);  // the trajectory's time and the tracking loop's settling
  // off by a few mrad, on the measured angles (the encoders see the joint deflect)
  const double off = largestDeflection(sim);
  EXPECT_GT(off, 1e-3);
  EXPECT_LT(off, 10e-3);
  const double lift_err = sim.positions().at("r_shoulder_lift_joint") - (-0.1);
  EXPECT_NEAR(lift_err, sim.deflections().at("r_shoulder_lift_joint"), 1e-4);
  // the integral unwinds with p / i (1.7 s at the shoulder lift): a tenth after 5 s
  run(sim, 5.0);
  EXPECT_LT(largestDeflection(sim), 0.15 * off);
  // the nominal simulator: no loop model, the measured angle is the tracked one
  Pr2Sim nominal(pr2Model(), working(), {}, GraspState());
  ASSERT_TRUE(nominal.setTrajectory(t, why)) << why;
  run(nominal, 2.3);
  EXPECT_TRUE(nominal.deflections().empty());
  EXPECT_NEAR(nominal.positions().at("r_shoulder_lift_joint"), -0.1, 2e-3);
}

TEST(JointLoad, RefusesBadGains) {
  SimParams sp = withPr2Loops();
  sp.pid["r_shoulder_lift_joint"].p = 0;
  EXPECT_THROW(Pr2Sim(pr2Model(), sp, {}, GraspState()), std::invalid_argument);
  sp = withPr2Loops();
  sp.pid["r_elbow_joint"] = {100, 10, 1};
  EXPECT_THROW(Pr2Sim(pr2Model(), sp, {}, GraspState()), std::invalid_argument);
  sp = withPr2Loops();
  sp.counterbalance_residual["r_wrist_roll_joint"] = 1.0;
  sp.pid.erase("r_wrist_roll_joint");
  EXPECT_THROW(Pr2Sim(pr2Model(), sp, {}, GraspState()), std::invalid_argument);
}

namespace {

// The stick's end below where a rigid stick's would be, held level and still for 3 s.
double sagOfALevelStick(double flexural_rigidity, double l_tool) {
  DusterParams dp;
  dp.stick_flexural_rigidity = flexural_rigidity;
  DusterWorld w(dp);
  GraspState g;
  g.l_tool = l_tool;
  const Eigen::Isometry3d hand = Eigen::Isometry3d::Identity();  // the stick along x, level
  w.setGrasp(g, hand);
  for (int i = 0; i < 3000; ++i) w.step(hand, 0.001);
  EXPECT_NEAR(w.grasp().l_tool, l_tool, 1e-3) << "EI " << flexural_rigidity << ": the stick slid in the grasp";
  return -w.stickEnd().z();
}

}  // namespace

TEST(BendingStick, SagsAsACantileverUnderTheClothAndItsWeight) {
  const DusterParams dp;
  const double tip_load = dp.cloth_mass * 9.81;      // [N] the cloth hangs from the end
  const double weight = dp.stick_mass_per_m * 9.81;  // [N/m]
  const double l = 0.5, ei = 2.0;                    // a soft stick, for a sag well above ODE's compliance
  // the cantilever: P l^3 / 3EI at the tip; its own weight w l^4 / 8EI, of which the one joint at
  // mid-length gives 2/3 (w l^4 / 12EI: the outer half's weight on that joint)
  const double lumped = tip_load * std::pow(l, 3) / (3 * ei) + weight * std::pow(l, 4) / (12 * ei);
  const double beam = tip_load * std::pow(l, 3) / (3 * ei) + weight * std::pow(l, 4) / (8 * ei);
  const double sag = sagOfALevelStick(ei, l);
  RecordProperty("sag_um", static_cast<int>(1e6 * sag));
  RecordProperty("lumped_um", static_cast<int>(1e6 * lumped));
  RecordProperty("profile_sag_um", static_cast<int>(1e6 * sagOfALevelStick(18.0, l)));  // real_profile.yaml's E I
  // 10 %: the joint's small-angle spring against the sag's sine, and the joints' softness
  EXPECT_NEAR(sag, lumped, 0.1 * lumped) << "beam theory: " << beam << " m";
  EXPECT_LT(sag, beam);
  // twice as stiff: half the sag; rigid (0): none beyond the grasp's own softness
  EXPECT_NEAR(sagOfALevelStick(2 * ei, l), 0.5 * sag, 0.1 * sag);
  EXPECT_LT(sagOfALevelStick(0.0, l), 0.05 * sag);
}

TEST(BendingStick, RefusesABadRigidity) {
  DusterParams dp;
  dp.stick_flexural_rigidity = -1.0;
  EXPECT_FALSE(validateGrasp(dp, GraspState()).empty());
  dp.stick_flexural_rigidity = NAN;
  EXPECT_FALSE(validateGrasp(dp, GraspState()).empty());
  dp.stick_flexural_rigidity = 18.0;
  dp.stick_bend_damping = -0.1;
  EXPECT_FALSE(validateGrasp(dp, GraspState()).empty());
  dp.stick_bend_damping = 0.03;
  EXPECT_TRUE(validateGrasp(dp, GraspState()).empty());
}

TEST(BendingStick, SwingsAfterAMoveOfTheArmAndSettles) {
  DusterParams dp;
  dp.stick_flexural_rigidity = 18.0;  // real_profile.yaml's
  Pr2Sim sim(pr2Model(), working(), dp, GraspState());
  run(sim, 1.0);
  const double at_rest = sim.duster().bendAngle();
  std::string why;
  ASSERT_TRUE(sim.setTargets({"r_shoulder_pan_joint"}, {-0.6}, why)) << why;
  double largest = 0;
  for (int i = 0; i < 1000; ++i) {
    sim.step();
    largest = std::max(largest, sim.duster().bendAngle());
  }
  run(sim, 3.0);
  const double settled = sim.duster().bendAngle();
  RecordProperty("bend_at_rest_urad", static_cast<int>(1e6 * at_rest));
  RecordProperty("bend_largest_urad", static_cast<int>(1e6 * largest));
  // at rest at most the level stick's sag (5 mrad at the joint: 1.2 mm over the outer 0.25 m; this
  // posture points the stick down, so less); the move swings it by more, and it comes back to the
  // same sag within 1 mrad (ODE's explicit spring neither blows up nor drifts)
  EXPECT_LT(at_rest, 5e-3);
  EXPECT_GT(largest, at_rest + 2e-3);
  EXPECT_LT(largest, 0.2);
  EXPECT_NEAR(settled, at_rest, 1e-3);
  EXPECT_TRUE(sim.duster().tip().allFinite());
}
