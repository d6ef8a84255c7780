// The controller's safety core: the trajectory's duration from the joints' and the tip's speed
// limits, the tip's path, the workspace, the trust region, the failures in a row and the inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tbnpb_control/safety.h"

using namespace tbnpb_control;

namespace {

constexpr double kEps = 1e-12;

// A small network with known normalisation: dim(u) 2, dim(p) 1 (random weights).
tbnpb::TbnpbModel smallModel() {
  tbnpb::TbnpbModel m(2, 1, {3, 8, 3});
  m.network().initialize(7);
  auto& n = m.normalization();
  n.input_mean = VectorD(3);
  n.input_mean << 0.5, -1.0, 0.0;
  n.input_std = VectorD(3);
  n.input_std << 0.2, 0.1, 1.0;
  return m;
}

}  // namespace

TEST(TrajectoryTiming, TheLargestOfTheMinimumTheJointsAndTheTip) {
  TimingLimits l;
  l.min_duration = 1.0;
  l.joint_speed = VectorD(2);
  l.joint_speed << 0.5, 2.0;
  l.tip_speed = 0.25;
  VectorD d(2);
  d << 0.2, -0.4;                          // 0.4 s and 0.2 s at the joints' limits
  Timing t = trajectoryTiming(d, 0.1, l);  // the tip: 0.4 s
  EXPECT_NEAR(t.duration, 1.0, kEps);
  EXPECT_STREQ(t.limited_by, "minimum");
  d << -1.0, 0.4;  // joint 0: 2 s
  t = trajectoryTiming(d, 0.1, l);
  EXPECT_NEAR(t.joint_duration, 2.0, kEps);
  EXPECT_NEAR(t.duration, 2.0, kEps);
  EXPECT_STREQ(t.limited_by, "joint speed");
  t = trajectoryTiming(d, 1.0, l);  // the tip 1 m at 0.25 m/s: 4 s
  EXPECT_NEAR(t.tip_duration, 4.0, kEps);
  EXPECT_NEAR(t.duration, 4.0, kEps);
  EXPECT_STREQ(t.limited_by, "tip speed");
  EXPECT_NEAR(t.tip_travel, 1.0, kEps);
  // no caps: the minimum alone; an infinite or zero joint speed caps nothing
  TimingLimits none;
  none.min_duration = 0.5;
  none.tip_speed = 0;
  none.joint_speed = VectorD(2);
  none.joint_speed << 0.0, std::numeric_limits<double>::infinity();
  EXPECT_NEAR(trajectoryTiming(d, 10.0, none).duration, 0.5, kEps);
}

TEST(TrajectoryTiming, RefusesBadInput) {
  TimingLimits l;
  l.joint_speed = VectorD::Ones(3);
  EXPECT_THROW(trajectoryTiming(VectorD::Zero(2), 0.0, l), std::invalid_argument);
  VectorD d = VectorD::Zero(3);
  d[1] = std::nan("");
  EXPECT_THROW(trajectoryTiming(d, 0.0, l), std::invalid_argument);
  EXPECT_THROW(trajectoryTiming(VectorD::Zero(3), -1.0, l), std::invalid_argument);
}

TEST(TipPath, SamplesTheStraightJointPath) {
  const tbnpb::TbnpbModel m = smallModel();
  const VectorD p = VectorD::Zero(1);
  VectorD from(2), delta(2);
  from << 0.4, -1.1;
  delta << 0.3, 0.2;
  const MatrixD path = tipPath(m, p, from, delta, 4);
  ASSERT_EQ(path.rows(), 3);
  ASSERT_EQ(path.cols(), 5);
  for (int i = 0; i <= 4; ++i) {
    const VectorD tip = m.estimate(from + 0.25 * i * delta, p);
    EXPECT_LT((path.col(i) - tip).norm(), 1e-5) << "sample " << i;  // float32 network
  }
  // the path is at least as long as its chord, and its length the sum of its segments
  const double chord = (path.col(4) - path.col(0)).norm();
  EXPECT_GE(pathLength(path) + 1e-9, chord);
  double sum = 0;
  for (int i = 1; i <= 4; ++i) sum += (path.col(i) - path.col(i - 1)).norm();
  EXPECT_NEAR(pathLength(path), sum, kEps);
  EXPECT_THROW(tipPath(m, p, from, delta, 0), std::invalid_argument);
  EXPECT_THROW(tipPath(m, p, VectorD::Zero(3), delta, 2), std::invalid_argument);
}

TEST(Workspace, TheBoxAndTheKeepOut) {
  Workspace w;
  w.min << 0.3, -0.5, 1.0;
  w.max << 1.2, 0.5, 2.0;
  w.keep_out.push_back({"head", Eigen::Vector3d(0.3, 0.0, 1.5), 0.25});
  ASSERT_EQ(w.validate(), "");
  EXPECT_EQ(w.violation(Eigen::Vector3d(0.8, 0.1, 1.5), "the target"), "");
  const std::string out = w.violation(Eigen::Vector3d(0.8, 0.1, 2.1), "the target");
  EXPECT_NE(out.find("the target"), std::string::npos) << out;
  EXPECT_NE(out.find("outside the workspace box"), std::string::npos) << out;
  const std::string in = w.violation(Eigen::Vector3d(0.4, 0.1, 1.5), "the planned tip");
  EXPECT_NE(in.find("the planned tip"), std::string::npos) << in;
  EXPECT_NE(in.find("keep-out 'head'"), std::string::npos) << in;
  EXPECT_EQ(w.violation(Eigen::Vector3d(0.56, 0.0, 1.5), "x"), "") << "just outside the sphere";
  EXPECT_NE(w.violation(Eigen::Vector3d(std::nan(""), 0, 1.5), "x"), "");
  Workspace bad = w;
  bad.min.x() = 1.5;
  EXPECT_NE(bad.validate(), "");
  bad = w;
  bad.keep_out[0].radius = -1;
  EXPECT_NE(bad.validate(), "");
}

TEST(TrustRegion, MeanPlusMinusKStdPlusAMargin) {
  const tbnpb::TbnpbModel m = smallModel();
  const TrustRegion t = TrustRegion::fromModel(m, 2.0, 0.1);
  ASSERT_EQ(t.lower.size(), 2);
  EXPECT_NEAR(t.lower[0], 0.5 - 0.4 - 0.1, kEps);
  EXPECT_NEAR(t.upper[0], 0.5 + 0.4 + 0.1, kEps);
  EXPECT_NEAR(t.lower[1], -1.0 - 0.2 - 0.1, kEps);
  EXPECT_NEAR(t.upper[1], -1.0 + 0.2 + 0.1, kEps);
  VectorD u(2);
  u << 0.95, -1.25;
  EXPECT_EQ(t.violation(u, {"a", "b"}), "");
  u[1] = -0.6;  // 0.1 rad above b's upper bound
  const std::string why = t.violation(u, {"a", "b"});
  EXPECT_NE(why.find("b at -0.600 rad is 0.100 rad outside"), std::string::npos) << why;
  EXPECT_EQ(TrustRegion().violation(u, {}), "");
  EXPECT_THROW(TrustRegion::fromModel(m, 0.0, 0.1), std::invalid_argument);
  EXPECT_THROW(TrustRegion::fromModel(m, 2.0, -0.1), std::invalid_argument);
}

TEST(FailureGuard, TripsAfterMaxInARowUntilResetOrSuccess) {
  FailureGuard g(2);
  EXPECT_FALSE(g.tripped());
  g.failure();
  EXPECT_FALSE(g.tripped());
  g.success();
  g.failure();
  EXPECT_FALSE(g.tripped()) << "a success in between: not in a row";
  g.failure();
  EXPECT_TRUE(g.tripped());
  EXPECT_EQ(g.consecutive(), 2);
  g.reset();
  EXPECT_FALSE(g.tripped());
  EXPECT_THROW(FailureGuard(0), std::invalid_argument);
}

TEST(InputFault, HaltedStaleAndFresh) {
  InputLimits l;  // 0.5 s, and 5 s for p (0 by default: not checked)
  l.grasping_state_timeout = 5.0;
  InputState in;
  in.joint_state_age = 0.1;
  in.grasping_state_age = 1.0;
  EXPECT_EQ(inputFault(in, l, true), "");
  in.motors_halted = true;
  EXPECT_NE(inputFault(in, l, true).find("halted"), std::string::npos);
  in.motors_halted = false;
  in.joint_state_age = 0.7;
  EXPECT_NE(inputFault(in, l, true).find("stale joint states"), std::string::npos);
  in.joint_state_age = -1;
  EXPECT_NE(inputFault(in, l, true).find("no joint states"), std::string::npos);
  in.joint_state_age = 0.1;
  in.grasping_state_age = 6.0;
  EXPECT_NE(inputFault(in, l, true).find("stale grasping state"), std::string::npos);
  EXPECT_EQ(inputFault(in, l, false), "") << "the geometric mode needs no p";
  in.grasping_state_age = -1;
  EXPECT_EQ(inputFault(in, l, true), "") << "p never received: the goal's own check refuses it";
  InputLimits off;
  off.joint_state_timeout = 0;
  in.grasping_state_age = 100;
  EXPECT_EQ(off.grasping_state_timeout, 0.0) << "p's age is not checked by default";
  in.joint_state_age = 100;
  EXPECT_EQ(inputFault(in, off, true), "");
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
