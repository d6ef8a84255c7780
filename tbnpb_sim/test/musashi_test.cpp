// The MusashiLarm core without ROS: KDL kinematics against the ODE bodies, moment arms against
// finite differences of the path lengths, tensions, the muscle-length conversion's refusals,
// the arm reaching its commands unloaded and missing them under the duster, free grasps.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "tbnpb_kinematics/chain_kinematics.h"
#include "tbnpb_kinematics/rigid_tool.h"
#include "tbnpb_sim/musashi_sim.h"

using namespace tbnpb_sim;

namespace {

std::string urdf() {
  std::ifstream f(TBNPB_MUSASHI_URDF);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

const double kDeg = M_PI / 180.0;

// Random postures of the commanded joints within their limits (1 cm short of them).
std::vector<Eigen::VectorXd> randomPostures(const tbnpb_kinematics::TreeKinematics& kin, int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Eigen::VectorXd> out;
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(kin.joints().size()));
    for (size_t j = 0; j < kin.joints().size(); ++j) {
      const auto& jt = kin.joints()[j];
      const double u = static_cast<double>(rng() >> 11) / 9007199254740992.0;
      q[static_cast<Eigen::Index>(j)] = jt.lower + 0.01 + u * (jt.upper - jt.lower - 0.02);
    }
    out.push_back(q);
  }
  return out;
}

// Postures around the duster task's working posture (+-0.4 rad), where the arm works.
std::vector<std::map<std::string, double>> taskPostures() {
  std::vector<std::map<std::string, double>> out = {musashiWorkingPosture()};
  const double d[4][5] = {{0.3, 0.2, 0.3, -0.3, 0.4},
                          {-0.4, -0.1, -0.3, 0.3, -0.4},
                          {0.2, 0.35, -0.2, -0.4, 0.2},
                          {-0.3, 0.0, 0.4, 0.35, -0.2}};
  for (const auto& row : d) {
    auto p = musashiWorkingPosture();
    int k = 0;
    for (auto& kv : p) kv.second += row[k++];
    out.push_back(p);
  }
  return out;
}

struct Settled {
  Eigen::VectorXd commanded, measured;
};

// Commands the posture through the mapping and lets the arm settle (bounded: 4 s).
Settled settleAt(MusashiSim& sim, const std::map<std::string, double>& posture) {
  std::vector<std::string> names;
  std::vector<double> angles;
  for (const auto& kv : posture) {
    names.push_back(kv.first);
    angles.push_back(kv.second);
  }
  std::string why;
  EXPECT_TRUE(sim.commandJoints(names, angles, why)) << why;
  const int steps = static_cast<int>(std::lround(4.0 / sim.params().dt));
  for (int i = 0; i < steps; ++i) {
    sim.step();
    if (i > 1500 && sim.settled({1e-3, 1e-3})) break;
  }
  return {sim.commandedAngles(), sim.jointAngles()};
}

double jointError(const Settled& s, const tbnpb_kinematics::TreeKinematics& kin, const std::string& joint) {
  const int j = kin.jointIndex(joint);
  return s.measured[j] - s.commanded[j];
}

}  // namespace

TEST(MusashiKinematics, TreeFromUrdf) {
  tbnpb_kinematics::TreeKinematics kin(urdf());
  EXPECT_EQ(kin.rootLink(), "base_link");
  ASSERT_EQ(kin.joints().size(), 7u);
  EXPECT_EQ(kin.joints()[0].name, "l_shoulder_p_joint");
  EXPECT_GE(kin.jointIndex("l_wrist_p_joint"), 0);
  EXPECT_EQ(kin.jointIndex("head_camera_joint"), -1);  // fixed
  EXPECT_TRUE(kin.moves(kin.jointIndex("l_shoulder_p_joint"), kin.linkIndex("l_hand_tool_frame")));
  EXPECT_FALSE(kin.moves(kin.jointIndex("l_elbow_p_joint"), kin.linkIndex("l_upper_arm_link")));
  // Hanging straight down at zero: the tool frame 0.28 + 0.06 + 0.2 + 0.07 m below the shoulder.
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(7);
  const Eigen::Vector3d tool = kin.linkPose("l_hand_tool_frame", zero).translation();
  EXPECT_NEAR((tool - Eigen::Vector3d(0, 0.22, 0.25 - 0.61)).norm(), 0.0, 1e-9);
  std::vector<Eigen::Isometry3d> poses;
  EXPECT_THROW(kin.forward(Eigen::VectorXd::Zero(5), poses), std::invalid_argument);
  EXPECT_THROW(tbnpb_kinematics::TreeKinematics("<robot name='x'><link name='a'/>"), std::runtime_error);
}

TEST(MusashiGrasp, LabelsWithPsi) {
  // the same labels as launch_scripts.grasps.label (test_collection.py checks these too)
  GraspState g;
  g.l_tool = 0.5;
  g.phi_tool = 30 * kDeg;
  g.psi_tool = -30 * kDeg;
  EXPECT_EQ(g.label(), "l500_phi30_psi-30");
  g.phi_tool = 60 * kDeg;
  g.psi_tool = 0.4 * kDeg;  // rounds to 0: no psi
  EXPECT_EQ(g.label(), "l500_phi60");
  g.name = "grasp2";
  EXPECT_EQ(g.label(), "grasp2");
}

// The geometric simulator's rule (musashi_geometric_sim: the chain base_link -> l_hand_tool_frame
// with every movable joint on it, the rigid tool of rigid_tool.h) on the MusashiLarm's URDF,
// against the arm's geometry written out, and against the whole tree's poses.
TEST(MusashiKinematics, GeometricSimulatorTip) {
  tbnpb_kinematics::TreeKinematics kin(urdf());
  const std::vector<std::string> joints =
      tbnpb_kinematics::ChainKinematics::movableJoints(urdf(), "base_link", "l_hand_tool_frame");
  const tbnpb_kinematics::ChainKinematics chain(urdf(), "base_link", "l_hand_tool_frame", joints);
  EXPECT_EQ(chain.dimU(), 7) << "shoulder 3, elbow 2, wrist 2";
  EXPECT_THROW(tbnpb_kinematics::ChainKinematics(urdf(), "base_link", "no_frame", {}), std::runtime_error);
  const auto tip = [&](const Eigen::VectorXd& q, double phi, double psi) {
    Eigen::VectorXd u(chain.dimU());
    for (int i = 0; i < chain.dimU(); ++i) u[i] = q[kin.jointIndex(joints[static_cast<size_t>(i)])];
    tbnpb_kinematics::RigidTool tool;
    tool.phi_tool = phi;
    tool.psi_tool = psi;
    const Eigen::Vector3d x = tbnpb_kinematics::rigidToolTip(chain, u, tool);
    // the tree's poses give the same tip (KDL's chain against the tree's own walk)
    std::vector<Eigen::Isometry3d> poses;
    kin.forward(q, poses);
    const Eigen::Vector3d y = tbnpb_kinematics::rigidToolTip(
        poses[kin.linkIndex("base_link")].inverse() * poses[kin.linkIndex("l_hand_tool_frame")], tool);
    EXPECT_LT((x - y).norm(), 1e-12);
    return x;
  };
  // The arm hanging: the tool frame 0.61 m below the shoulder (0, 0.22, 0.25), its x pointing
  // down and its z forward. A straight stick continues down; phi 90 deg turns it to -z (back),
  // psi 90 deg to +y; the tip 0.1 m below the stick's end.
  // The URDF writes pi/2 to 8 digits (1.5707963): 2.7e-8 rad, 1.3e-8 m at 0.5 m.
  const double kTol = 1e-7;
  const Eigen::VectorXd q0 = Eigen::VectorXd::Zero(7);
  const Eigen::Vector3d hand(0, 0.22, -0.36);
  EXPECT_LT((tip(q0, 0, 0) - (hand + Eigen::Vector3d(0, 0, -0.6))).norm(), kTol);
  EXPECT_LT((tip(q0, M_PI / 2, 0) - (hand + Eigen::Vector3d(-0.5, 0, -0.1))).norm(), kTol);
  EXPECT_LT((tip(q0, 0, M_PI / 2) - (hand + Eigen::Vector3d(0, 0.5, -0.1))).norm(), kTol);
  // Elbow at -90 deg: the forearm and the stick point forward (+x), phi 30 deg tilts it down.
  Eigen::VectorXd q = q0;
  q[kin.jointIndex("l_elbow_p_joint")] = -M_PI / 2;
  const Eigen::Vector3d elbow(0, 0.22, 0.25 - 0.28);
  const Eigen::Vector3d expect = elbow + Eigen::Vector3d(0.33 + 0.5 * std::cos(M_PI / 6), 0, -0.5 * 0.5 - 0.1);
  EXPECT_LT((tip(q, M_PI / 6, 0) - expect).norm(), kTol);
  // and a random posture, where only the tree comparison inside tip() checks
  for (const Eigen::VectorXd& r : randomPostures(kin, 5, 3)) tip(r, 0.4, -0.3);
}

TEST(MusashiMuscles, MomentArmsAreTheFiniteDifferenceOfPathLengths) {
  tbnpb_kinematics::TreeKinematics kin(urdf());
  tbnpb_musashi::MuscleGeometry g(kin, tbnpb_musashi::musashiMuscleRoutes());
  ASSERT_GE(g.size(), 10u);
  const double h = 1e-6;  // central differences: error O(h^2 * L''') << the 1e-7 m tolerance
  for (const Eigen::VectorXd& q : randomPostures(kin, 20, 7)) {
    const Eigen::MatrixXd r = g.momentArms(q);
    for (Eigen::Index j = 0; j < q.size(); ++j) {
      Eigen::VectorXd qp = q, qm = q, lp, lm;
      qp[j] += h;
      qm[j] -= h;
      g.lengths(qp, lp);
      g.lengths(qm, lm);
      const Eigen::VectorXd fd = -(lp - lm) / (2 * h);
      for (Eigen::Index m = 0; m < fd.size(); ++m)
        EXPECT_NEAR(r(m, j), fd[m], 1e-7) << g.names()[m] << " about " << kin.joints()[j].name;
    }
  }
}

TEST(MusashiMuscles, EveryCommandedJointIsPulledBothWays) {
  tbnpb_kinematics::TreeKinematics kin(urdf());
  tbnpb_musashi::MuscleGeometry g(kin, tbnpb_musashi::musashiMuscleRoutes());
  const MusashiParams p;
  // At least one muscle spans shoulder and elbow.
  const Eigen::MatrixXd r0 = g.momentArms(Eigen::VectorXd::Zero(7));
  bool biarticular = false;
  for (Eigen::Index m = 0; m < r0.rows(); ++m)
    if (std::abs(r0(m, kin.jointIndex("l_shoulder_p_joint"))) > 0.01 &&
        std::abs(r0(m, kin.jointIndex("l_elbow_p_joint"))) > 0.01)
      biarticular = true;
  EXPECT_TRUE(biarticular);
  // Over the task's postures, each commanded joint has a muscle with a moment arm beyond +5 mm
  // and one beyond -5 mm (an antagonistic set), none beyond 12 cm.
  for (const auto& posture : taskPostures()) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
    for (const auto& kv : posture) q[kin.jointIndex(kv.first)] = kv.second;
    const Eigen::MatrixXd r = g.momentArms(q);
    for (const auto& name : p.commanded_joints) {
      const int j = kin.jointIndex(name);
      EXPECT_GT(r.col(j).maxCoeff(), 0.005) << name;
      EXPECT_LT(r.col(j).minCoeff(), -0.005) << name;
      EXPECT_LT(r.col(j).cwiseAbs().maxCoeff(), 0.12) << name;
    }
  }
}

TEST(MusashiMuscles, TensionNeverNegative) {
  const tbnpb_musashi::MuscleParams p;
  for (double s = -0.01; s <= 0.01; s += 1e-4) {
    for (double rate : {-10.0, -1.0, -0.01, 0.0, 0.01, 1.0, 10.0}) {
      const double f = p.tension(s, rate);
      EXPECT_GE(f, 0.0) << "stretch " << s << " rate " << rate;
      EXPECT_LE(f, p.max_tension);
      if (s <= 0) {
        EXPECT_EQ(f, 0.0) << "a slack muscle pulls nothing";
      }
    }
  }
  EXPECT_NEAR(p.tension(0.001, 0), p.stiffness * 1e-6, 1e-9);  // quadratic
}

TEST(MusashiMuscles, ConversionRefusesBadInput) {
  tbnpb_kinematics::TreeKinematics kin(urdf());
  tbnpb_musashi::MuscleGeometry g(kin, tbnpb_musashi::musashiMuscleRoutes());
  tbnpb_musashi::JointMuscleMapping map(g, 0.001);
  Eigen::VectorXd l = Eigen::VectorXd::Constant(3, 42.0), ok;
  std::string why;
  const std::vector<std::string> j = {"l_shoulder_p_joint", "l_elbow_p_joint"};
  EXPECT_FALSE(map.convert(j, {0.1, std::nan("")}, l, why));
  EXPECT_NE(why.find("NaN"), std::string::npos) << why;
  EXPECT_FALSE(map.convert({"l_shoulder_p_joint", "no_such_joint"}, {0.1, 0.1}, l, why));
  EXPECT_NE(why.find("unknown joint 'no_such_joint'"), std::string::npos) << why;
  EXPECT_FALSE(map.convert(j, {0.1}, l, why));
  EXPECT_NE(why.find("2 joint names but 1 angles"), std::string::npos) << why;
  EXPECT_FALSE(map.convert(j, {0.0, 0.5}, l, why));  // the elbow's upper limit is 0
  EXPECT_NE(why.find("outside its limits"), std::string::npos) << why;
  EXPECT_FALSE(map.convert({"l_elbow_p_joint", "l_elbow_p_joint"}, {-0.1, -0.1}, l, why));
  EXPECT_FALSE(map.convert({}, {}, l, why));
  EXPECT_EQ(l.size(), 3) << "a refused conversion leaves the output untouched";
  EXPECT_EQ(l[0], 42.0);
  // A good one: the path lengths less the margin, in the model's order.
  ASSERT_TRUE(map.convert(j, {-0.5, -1.0}, ok, why)) << why;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7), path;
  q[kin.jointIndex("l_shoulder_p_joint")] = -0.5;
  q[kin.jointIndex("l_elbow_p_joint")] = -1.0;
  g.lengths(q, path);
  ASSERT_EQ(ok.size(), static_cast<Eigen::Index>(g.size()));
  EXPECT_LT((ok - (path.array() - 0.001).matrix()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(MusashiSim, OdeBodiesFollowTheKdlKinematics) {
  MusashiParams p;
  p.initial = musashiWorkingPosture();
  MusashiSim sim(urdf(), p);
  for (int i = 0; i < 500; ++i) sim.step();
  // Wherever the bodies are, KDL at the hinges' measured angles puts every link there too.
  std::vector<Eigen::Isometry3d> fk;
  sim.kinematics().forward(sim.jointAngles(), fk);
  for (size_t i = 0; i < fk.size(); ++i) {
    const Eigen::Isometry3d ode = sim.linkPose(sim.kinematics().linkNames()[i]);
    EXPECT_LT((ode.translation() - fk[i].translation()).norm(), 2e-4) << sim.kinematics().linkNames()[i];
    EXPECT_LT((ode.linear() - fk[i].linear()).norm(), 2e-3) << sim.kinematics().linkNames()[i];
  }
  // And the measured angles are near the commanded working posture.
  for (const auto& kv : musashiWorkingPosture())
    EXPECT_NEAR(sim.jointAngles()[sim.kinematics().jointIndex(kv.first)], kv.second, 0.1) << kv.first;
}

TEST(MusashiSim, UnloadedReachesTheCommandWithinOneDegree) {
  MusashiParams p;
  p.with_tool = false;
  p.initial = musashiWorkingPosture();
  MusashiSim sim(urdf(), p);
  for (const auto& posture : taskPostures()) {
    const Settled s = settleAt(sim, posture);
    for (const auto& name : p.commanded_joints) {
      const double e = jointError(s, sim.kinematics(), name);
      EXPECT_LT(std::abs(e), 1.0 * kDeg) << name << ": " << e / kDeg << " deg";
    }
    for (Eigen::Index m = 0; m < sim.tensions().size(); ++m) EXPECT_GE(sim.tensions()[m], 0.0);
  }
}

TEST(MusashiSim, TheDusterMovesTheJointsMeasurably) {
  // The same postures unloaded and holding the duster short (l 0.3 m) and long (0.7 m): the
  // tool's weight moves the realised angles away from the command. Printed per joint; asserted
  // beyond 0.05 deg on some joint for the long tool (settling leaves < 0.005 deg of noise).
  MusashiParams p;
  p.initial = musashiWorkingPosture();
  p.with_tool = false;
  MusashiSim unloaded(urdf(), p);
  const Settled u = settleAt(unloaded, musashiWorkingPosture());
  p.with_tool = true;
  for (double l : {0.3, 0.7}) {
    GraspState g;
    g.l_tool = l;
    g.phi_tool = 30 * kDeg;
    MusashiSim loaded(urdf(), p, musashiDusterParams(), g);
    const Settled s = settleAt(loaded, musashiWorkingPosture());
    double worst = 0;
    std::printf("[ musashi ] duster l %.1f m at the working posture, realised - commanded [deg]:", l);
    for (const auto& name : p.commanded_joints) {
      const double e = jointError(s, loaded.kinematics(), name), e0 = jointError(u, unloaded.kinematics(), name);
      std::printf(" %s %+.3f (unloaded %+.3f)", name.c_str(), e / kDeg, e0 / kDeg);
      worst = std::max(worst, std::abs(e - e0));
    }
    for (const auto& name : p.spring_joints) {  // not commanded: held at 0 by springs
      std::printf(" %s %+.3f (unloaded %+.3f)", name.c_str(), jointError(s, loaded.kinematics(), name) / kDeg,
                  jointError(u, unloaded.kinematics(), name) / kDeg);
    }
    std::printf("\n");
    if (l > 0.5) {
      EXPECT_GT(worst, 0.05 * kDeg);
    }
  }
}

TEST(MusashiSim, FreeGraspsAreReproducibleFromTheirSeed) {
  for (const char* name : kFreeGraspNames) {
    const FreeGrasp a = freeGrasp(name, 5), b = freeGrasp(name, 5), c = freeGrasp(name, 6);
    EXPECT_EQ(a.grasp.l_tool, b.grasp.l_tool);
    EXPECT_EQ(a.grasp.phi_tool, b.grasp.phi_tool);
    EXPECT_EQ(a.grasp.psi_tool, b.grasp.psi_tool);
    EXPECT_EQ(a.stiffness_phi, b.stiffness_phi);
    EXPECT_NE(a.grasp.phi_tool, c.grasp.phi_tool) << "another seed, another grasp";
    EXPECT_EQ(a.grasp.label(), name);
  }
  EXPECT_THROW(freeGrasp("grasp5", 1), std::invalid_argument);
  // In the simulator: the same seed gives the same tip to the bit.
  MusashiParams p;
  p.initial = musashiWorkingPosture();
  p.free_grasp_seed = 3;
  MusashiSim s1(urdf(), p), s2(urdf(), p);
  std::string why;
  ASSERT_TRUE(s1.setFreeGrasp("grasp2", why)) << why;
  ASSERT_TRUE(s2.setFreeGrasp("grasp2", why)) << why;
  EXPECT_FALSE(s1.setFreeGrasp("grasp9", why));
  for (int i = 0; i < 300; ++i) {
    s1.step();
    s2.step();
  }
  EXPECT_EQ(s1.tipInModelFrame(), s2.tipInModelFrame());
  EXPECT_EQ(s1.grasp().label(), "grasp2");
}

TEST(MusashiSim, TheFlexibleHandSagsAndAPushSlipsIt) {
  MusashiParams p;
  p.initial = musashiWorkingPosture();
  GraspState g;
  g.phi_tool = 0.0;
  MusashiSim sim(urdf(), p, musashiDusterParams(), g);
  for (int i = 0; i < 2000; ++i) sim.step();
  const GraspState sag = sim.grasp();
  // The stick held level sags under its own weight (k = 4 N m/rad, ~0.4 N m of load: ~5 deg).
  EXPECT_GT(sag.phi_tool, 2 * kDeg) << "the stick should sag in the hand of springs";
  EXPECT_LT(sag.phi_tool, 15 * kDeg);
  std::string why;
  ASSERT_TRUE(sim.push(Eigen::Vector3d(0, 0, -15), 0.2, why)) << why;  // deflects the grip beyond its 26 deg
  for (int i = 0; i < 3000; ++i) sim.step();
  const GraspState after = sim.grasp();
  EXPECT_GT(after.phi_tool - sag.phi_tool, 5 * kDeg) << "a hard push down should leave the stick further down";
  EXPECT_FALSE(sim.push(Eigen::Vector3d(0, std::nan(""), 0), 0.2, why));
}

TEST(MusashiSim, TheGraspHoldsThroughOrdinaryMoves) {
  // Moves between postures of the task's range (the motors' full speed): the hand of springs
  // swings but its rest angles stay (a grip that slipped here made the stage-2 data of a free
  // grasp drift 30 deg over 30 moves). Less than 2 deg over 20 moves.
  MusashiParams p;
  p.initial = musashiWorkingPosture();
  MusashiSim sim(urdf(), p);
  std::string why;
  ASSERT_TRUE(sim.setFreeGrasp("grasp3", why)) << why;
  for (int i = 0; i < 1500; ++i) sim.step();
  const GraspState g0 = sim.grasp();
  for (int k = 0; k < 20; ++k) {
    const std::vector<double> q = {-0.6 + 0.3 * (k % 3 - 1), 0.15 + 0.2 * (k % 2), 0.1 * (k % 4 - 1.5),
                                   -0.9 - 0.3 * (k % 5) / 4.0, 0.2 * (k % 3 - 1)};
    ASSERT_TRUE(sim.commandJoints(p.commanded_joints, q, why)) << why;
    for (int i = 0; i < 1900; ++i) sim.step();
  }
  const GraspState g = sim.grasp();
  EXPECT_LT(std::abs(g.phi_tool - g0.phi_tool), 2 * kDeg) << "phi drifted " << (g.phi_tool - g0.phi_tool) / kDeg;
  EXPECT_LT(std::abs(g.psi_tool - g0.psi_tool), 2 * kDeg) << "psi drifted " << (g.psi_tool - g0.psi_tool) / kDeg;
}

TEST(MusashiSim, TheHeadCameraSeesTheCloth) {
  MusashiParams p;
  p.initial = musashiWorkingPosture();
  MusashiSim sim(urdf(), p);
  for (int i = 0; i < 1000; ++i) sim.step();
  DepthCamera cam(astraSCamera());
  DepthImage img;
  sim.render(cam, img, false);
  // The cloth's pink (r high, g low) in view, within the Astra's 0.4-2 m, near the true tip.
  const Eigen::Isometry3d camera = sim.linkPose(p.camera_frame);
  const Eigen::Vector3d tip = camera.inverse() * sim.linkPose(p.model_frame) * sim.tipInModelFrame();
  int pink = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int k = 0; k < img.width * img.height; ++k) {
    if (img.rgb[3 * k] > 200 && img.rgb[3 * k + 1] < 60 && std::isfinite(img.xyz[3 * k + 2])) {
      ++pink;
      sum += Eigen::Vector3d(img.xyz[3 * k], img.xyz[3 * k + 1], img.xyz[3 * k + 2]);
    }
  }
  ASSERT_GT(pink, 100) << "the cloth should fill more than 100 pixels at the working posture";
  EXPECT_GT(tip.z(), 0.4);
  EXPECT_LT(tip.z(), 2.0);
  // The visible surface's centre lies within a cloth ball's radius or two of the centroid.
  EXPECT_LT((sum / pink - tip).norm(), 0.06);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
