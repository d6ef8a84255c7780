// The learning node's ROS-free parts: pairing a tip with its command, and the state file.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "tbnpb_core/state_file.h"
#include "tbnpb_core/tip_pairing.h"

namespace tbnpb {
namespace {

constexpr double kTol = 0.1;  // the node's default ~pairing_tolerance [s]
constexpr double kAge = 1.0;  // the node's default ~max_tip_age [s]

VectorD u(double a) { return VectorD::Constant(7, a); }

// ---- pairing with joint states ----

TEST(TipPairing, JointStatesPairTheNearestInTime) {
  TipPairing p(CommandSource::kJointStates, kTol, kAge);
  for (int k = 0; k < 10; ++k) p.addCommand(100.0 + 0.01 * k, u(k));  // 100 Hz
  const TipPairing::Result r = p.pair(100.043, 100.05);
  ASSERT_TRUE(r.ok()) << r.why;
  EXPECT_EQ(r.u, u(4));  // 100.04 is nearer than 100.05
  EXPECT_NEAR(r.dt, 0.003, 1e-9);
  // a tip after the newest joint state pairs with it as long as it is within the tolerance
  const TipPairing::Result after = p.pair(100.09 + 0.08, 100.2);
  ASSERT_TRUE(after.ok()) << after.why;
  EXPECT_EQ(after.u, u(9));
  // and a joint state after the tip serves as well (either side)
  const TipPairing::Result before = p.pair(99.95, 100.0);
  ASSERT_TRUE(before.ok()) << before.why;
  EXPECT_EQ(before.u, u(0));
}

TEST(TipPairing, JointStatesBeyondTheToleranceAreRefused) {
  TipPairing p(CommandSource::kJointStates, kTol, kAge);
  p.addCommand(100.0, u(1));
  const TipPairing::Result late = p.pair(100.0 + kTol + 0.01, 100.2);  // the last joint state is stale
  EXPECT_EQ(late.refusal, TipPairing::Refusal::kUnpaired);
  EXPECT_NE(late.why.find("no command within 0.100 s"), std::string::npos) << late.why;
  const TipPairing::Result early = p.pair(100.0 - kTol - 0.01, 100.0);
  EXPECT_EQ(early.refusal, TipPairing::Refusal::kUnpaired);
  EXPECT_TRUE(p.pair(100.0 + kTol - 0.01, 100.2).ok());
}

TEST(TipPairing, NoJointStateYetIsRefused) {
  TipPairing p(CommandSource::kJointStates, kTol, kAge);
  const TipPairing::Result r = p.pair(5.0, 5.0);
  EXPECT_EQ(r.refusal, TipPairing::Refusal::kUnpaired);
  EXPECT_NE(r.why.find("no joint state received yet"), std::string::npos) << r.why;
  EXPECT_FALSE(p.hasCommand());
}

// ---- pairing with commands (~command_source: command) ----

TEST(TipPairing, CommandsPairTheOneInEffect) {
  TipPairing p(CommandSource::kCommand, kTol, kAge);
  p.addCommand(10.0, u(1));  // due at 10 s (start + time_from_start)
  p.addCommand(12.0, u(2));
  p.addCommand(14.0, u(3));
  // a tip at 13 s: the command due at 12 s is in effect (not the nearer-in-|dt| one at 14 s)
  TipPairing::Result r = p.pair(13.7, 13.8);
  ASSERT_TRUE(r.ok()) << r.why;
  EXPECT_EQ(r.u, u(2));
  EXPECT_NEAR(r.dt, 1.7, 1e-9);
  // a command due within the tolerance after the tip counts (the arm is almost there)
  r = p.pair(13.95, 14.0);
  ASSERT_TRUE(r.ok()) << r.why;
  EXPECT_EQ(r.u, u(3));
  // the last command stays in effect however old (unlike a joint state)
  r = p.pair(14.9, 15.0);
  ASSERT_TRUE(r.ok()) << r.why;
  EXPECT_EQ(r.u, u(3));
  EXPECT_NEAR(r.dt, 0.9, 1e-9);
}

TEST(TipPairing, CommandsDueOnlyAfterTheTipAreRefused) {
  TipPairing p(CommandSource::kCommand, kTol, kAge);
  p.addCommand(20.0, u(1));
  const TipPairing::Result r = p.pair(20.0 - kTol - 0.05, 20.0);  // seen before the command was due
  EXPECT_EQ(r.refusal, TipPairing::Refusal::kUnpaired);
  EXPECT_NE(r.why.find("no command within"), std::string::npos) << r.why;
  EXPECT_TRUE(p.pair(20.0 - kTol + 0.01, 20.0).ok());
}

TEST(TipPairing, NoCommandYetIsRefused) {
  TipPairing p(CommandSource::kCommand, kTol, kAge);
  const TipPairing::Result r = p.pair(1.0, 1.0);
  EXPECT_EQ(r.refusal, TipPairing::Refusal::kUnpaired);
  EXPECT_NE(r.why.find("no command received yet"), std::string::npos) << r.why;
}

// ---- the tip itself ----

TEST(TipPairing, StaleTipsAreRefused) {
  for (CommandSource s : {CommandSource::kJointStates, CommandSource::kCommand}) {
    TipPairing p(s, kTol, kAge);
    p.addCommand(50.0, u(1));
    const TipPairing::Result r = p.pair(50.0, 50.0 + kAge + 0.01);
    EXPECT_EQ(r.refusal, TipPairing::Refusal::kStale) << commandSourceName(s);
    EXPECT_NE(r.why.find("stale"), std::string::npos) << r.why;
    EXPECT_TRUE(p.pair(50.0, 50.0 + kAge - 0.01).ok()) << commandSourceName(s);
  }
}

TEST(TipPairing, TipsNotNewerThanTheLastAcceptedAreRefused) {
  TipPairing p(CommandSource::kJointStates, kTol, kAge);
  p.addCommand(30.0, u(1));
  ASSERT_TRUE(p.pair(30.01, 30.02).ok());
  EXPECT_TRUE(p.pair(30.01, 30.02).ok()) << "pair() alone changes nothing";
  p.accept(30.01);
  EXPECT_EQ(p.pair(30.01, 30.02).refusal, TipPairing::Refusal::kNotNewer);
  EXPECT_EQ(p.pair(30.0, 30.02).refusal, TipPairing::Refusal::kNotNewer);
  EXPECT_TRUE(p.pair(30.02, 30.03).ok());
  p.clear();
  EXPECT_FALSE(p.hasTip());
  EXPECT_EQ(p.pair(30.02, 30.03).refusal, TipPairing::Refusal::kUnpaired) << "the commands went too";
}

TEST(TipPairing, OldCommandsAreDropped) {
  TipPairing p(CommandSource::kJointStates, kTol, kAge);
  for (int k = 0; k <= 150; ++k) p.addCommand(0.1 * k, u(k));  // 15 s at 10 Hz
  EXPECT_LE(p.commands(), 102u);                               // 10 s behind the newest
  EXPECT_EQ(p.lastCommand(), u(150));
  EXPECT_DOUBLE_EQ(p.lastCommandStamp(), 15.0);
  for (int k = 0; k < 3000; ++k) p.addCommand(15.0 + 1e-4 * k, u(0));
  EXPECT_EQ(p.commands(), 2000u);
  TipPairing sparse(CommandSource::kCommand, kTol, kAge);
  sparse.addCommand(0.0, u(1));
  sparse.addCommand(100.0, u(2));  // 100 s later: both kept (at least the last two)
  EXPECT_EQ(sparse.commands(), 2u);
}

TEST(TipPairing, BadConfigurationIsRefused) {
  EXPECT_THROW(TipPairing(CommandSource::kJointStates, 0.0, kAge), std::invalid_argument);
  EXPECT_THROW(TipPairing(CommandSource::kJointStates, kTol, -1.0), std::invalid_argument);
  EXPECT_THROW(TipPairing(CommandSource::kCommand, std::nan(""), kAge), std::invalid_argument);
  EXPECT_EQ(commandSourceFromName("joint_states"), CommandSource::kJointStates);
  EXPECT_EQ(commandSourceFromName("command"), CommandSource::kCommand);
  EXPECT_THROW(commandSourceFromName("tf"), std::invalid_argument);
}

// ---- pairing at rest (a camera that stamps on arrival) ----

// The arm moves at 0.2 rad/s until 100.5 s, then stands (joint states at 100 Hz); the window is
// 0.1 s and the tolerance 8 mrad, as pr2_robot.launch sets them.
TipPairing movingThenAtRest() {
  TipPairing p(CommandSource::kJointStates, kTol, kAge);
  p.setRestWindow(0.1, 0.008);
  for (int k = 0; k <= 100; ++k) {
    const double t = 100.0 + 0.01 * k;
    p.addCommand(t, u(0.2 * std::min(t - 100.0, 0.5)));
  }
  return p;
}

TEST(TipPairing, AtRestATipSeenWhileTheArmMovesIsRefused) {
  const TipPairing p = movingThenAtRest();
  const TipPairing::Result r = p.pair(100.3, 101.0);  // 0.02 rad over the window before it
  EXPECT_EQ(r.refusal, TipPairing::Refusal::kMoving);
  EXPECT_NE(r.why.find("moving"), std::string::npos) << r.why;
  // just after the arm stopped the window still holds the motion
  EXPECT_EQ(p.pair(100.55, 101.0).refusal, TipPairing::Refusal::kMoving);
  // a window's length after it stopped, the tip pairs
  const TipPairing::Result rest = p.pair(100.62, 101.0);
  ASSERT_TRUE(rest.ok()) << rest.why;
  EXPECT_EQ(rest.u, u(0.1));
}

TEST(TipPairing, AtRestOffPairsTipsInMotion) {
  TipPairing p = movingThenAtRest();
  p.setRestWindow(0.0, 0.008);  // the default: off
  EXPECT_TRUE(p.pair(100.3, 101.0).ok());
}

TEST(TipPairing, AtRestNoiseWithinTheToleranceStillPairs) {
  TipPairing p(CommandSource::kJointStates, kTol, kAge);
  p.setRestWindow(0.1, 0.008);
  for (int k = 0; k < 30; ++k) p.addCommand(100.0 + 0.01 * k, u((k % 2 ? 1 : -1) * 0.003));  // +-3 mrad
  EXPECT_TRUE(p.pair(100.25, 100.3).ok());
}

TEST(TipPairing, AtRestATipWithoutTheWholeWindowBehindItIsRefused) {
  TipPairing p(CommandSource::kJointStates, kTol, kAge);
  p.setRestWindow(0.1, 0.008);
  for (int k = 0; k < 5; ++k) p.addCommand(100.0 + 0.01 * k, u(0.0));  // 40 ms of joint states
  const TipPairing::Result r = p.pair(100.04, 100.1);
  EXPECT_EQ(r.refusal, TipPairing::Refusal::kMoving);
  EXPECT_NE(r.why.find("not known to be at rest"), std::string::npos) << r.why;
}

TEST(TipPairing, AtRestContinuousJointsCompareTheShortestAngle) {
  // joint 0 continuous, centred on 0: readings on either side of the wrap (pi - 1 mrad and
  // -pi + 1 mrad, after wrapping) are 2 mrad apart, not 2 pi
  std::vector<bool> continuous(7, false);
  continuous[0] = true;
  const JointWrap wrap(continuous, VectorD::Zero(7));
  auto acrossTheWrap = [&wrap](const JointWrap& rest_wrap) {
    TipPairing p(CommandSource::kJointStates, kTol, kAge);
    p.setRestWindow(0.1, 0.008, rest_wrap);
    for (int k = 0; k < 30; ++k) {
      VectorD q = VectorD::Zero(7);
      q[0] = wrap.wrap(VectorD::Constant(7, k % 2 ? M_PI - 0.001 : M_PI + 0.001))[0];
      p.addCommand(100.0 + 0.01 * k, q);
    }
    return p.pair(100.25, 100.3);
  };
  EXPECT_TRUE(acrossTheWrap(wrap).ok());
  EXPECT_EQ(acrossTheWrap(JointWrap()).refusal, TipPairing::Refusal::kMoving);  // the same without the wrap
}

TEST(TipPairing, AtRestCommandsCountTheOneInEffectAtTheWindowsStart) {
  TipPairing p(CommandSource::kCommand, kTol, kAge);
  p.setRestWindow(0.1, 0.008);
  p.addCommand(10.0, u(0.0));
  p.addCommand(12.0, u(0.3));                                            // due at 12 s
  EXPECT_EQ(p.pair(12.05, 12.1).refusal, TipPairing::Refusal::kMoving);  // the command changed within the window
  EXPECT_TRUE(p.pair(12.2, 12.3).ok());
}

TEST(TipPairing, AtRestBadConfigurationIsRefused) {
  TipPairing p(CommandSource::kJointStates, kTol, kAge);
  EXPECT_THROW(p.setRestWindow(-0.1, 0.008), std::invalid_argument);
  EXPECT_THROW(p.setRestWindow(0.1, 0.0), std::invalid_argument);
  EXPECT_THROW(p.setRestWindow(std::nan(""), 0.008), std::invalid_argument);
}

// ---- the state file ----

class StateFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char dir[] = "/tmp/tbnpb_state_file_test.XXXXXX";
    ASSERT_NE(mkdtemp(dir), nullptr);
    dir_ = dir;
    path_ = dir_ + "/p.state";
  }
  void TearDown() override {
    std::remove(path_.c_str());
    std::remove((path_ + ".tmp." + std::to_string(getpid())).c_str());
    rmdir(dir_.c_str());
  }
  void write(const std::string& text) {
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out << text;
  }
  std::string read() const {
    std::ifstream in(path_, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  // Loads and expects a refusal whose reason contains `reason`.
  void expectRefused(const std::string& text, const std::string& reason, int dim_p = 2) {
    write(text);
    const StateFile::Loaded l = StateFile(path_).load(dim_p);
    EXPECT_EQ(l.status, StateFile::Status::kRefused) << "accepted: " << text;
    EXPECT_NE(l.why.find(reason), std::string::npos) << "why: " << l.why << "\nfile: " << text;
    EXPECT_NE(l.why.find(path_), std::string::npos) << "the reason names the file: " << l.why;
  }

  std::string dir_, path_;
};

TEST_F(StateFileTest, RoundTripIsExact) {
  GraspingStateRecord rec;
  rec.model_path = "/models/sim.tbnpb";
  rec.p = VectorD(3);
  rec.p << 0.1, -1.0 / 3.0, 12345.678901234567;
  const StateFile f(path_);
  f.save(rec);
  const StateFile::Loaded l = f.load(3);
  ASSERT_EQ(l.status, StateFile::Status::kLoaded) << l.why;
  EXPECT_EQ(l.record.model_path, rec.model_path);
  EXPECT_EQ(l.record.p, rec.p);  // 17 digits: bit-exact
  EXPECT_EQ(read().rfind("# tbnpb learning node state", 0), 0u);
  // the temporary file of the atomic write is gone
  EXPECT_NE(access((path_ + ".tmp." + std::to_string(getpid())).c_str(), F_OK), 0);
}

TEST_F(StateFileTest, AbsentFileIsNotAnError) {
  const StateFile::Loaded l = StateFile(path_).load(2);
  EXPECT_EQ(l.status, StateFile::Status::kAbsent);
}

TEST_F(StateFileTest, EveryTruncationIsRefusedOrComplete) {
  GraspingStateRecord rec;
  rec.model_path = "/models/sim.tbnpb";
  rec.p = VectorD(2);
  rec.p << 0.25, -0.75;
  const std::string full = StateFile::serialize(rec);
  for (size_t n = 0; n < full.size(); ++n) {
    write(full.substr(0, n));
    const StateFile::Loaded l = StateFile(path_).load(2);
    if (l.status == StateFile::Status::kLoaded) {
      // only a file cut after the closing ']' (the newline lost) is whole
      EXPECT_GT(n, full.rfind(']')) << "cut at " << n << " accepted: " << full.substr(0, n);
      EXPECT_EQ(l.record.p, rec.p);
    } else {
      EXPECT_EQ(l.status, StateFile::Status::kRefused) << "cut at " << n;
      EXPECT_FALSE(l.why.empty());
    }
  }
  expectRefused("", "no 'p: [...]' line");
  expectRefused("model_path: /m\np: [0.25, -0.7", "cut short");
  expectRefused("model_path: /m\np: [0.25,", "cut short");
}

TEST_F(StateFileTest, CorruptFilesAreRefusedWithTheReason) {
  expectRefused("p: [0.25, abc]\n", "'abc' is not a number");
  expectRefused("p: [0.25, 1.5x]\n", "'1.5x' is not a number");
  expectRefused("p: [0.25,, 1]\n", "p[1] '' is not a number", 3);
  expectRefused("p: [0.25, 1,]\n", "a value is missing");
  expectRefused("p: 0.25, 1\n", "no '['");
  expectRefused("p: [0.25, 1] trailing\n", "text after");
  expectRefused("p: [0.25, 1]\np: [0.5, 1]\n", "a second p line");
  expectRefused("p: []\n", "p is empty");
  const char binary[] = "p: [0.25, \0\x01\x02]\n";
  expectRefused(std::string(binary, sizeof(binary) - 1), "is not a number");
}

TEST_F(StateFileTest, NonFiniteValuesAreRefused) {
  expectRefused("p: [0.25, nan]\n", "NaN or Inf");
  expectRefused("p: [inf, 0.25]\n", "NaN or Inf");
  expectRefused("p: [1e999, 0.25]\n", "NaN or Inf");
  // and never written
  GraspingStateRecord rec;
  rec.p = VectorD(2);
  rec.p << 0.5, std::numeric_limits<double>::quiet_NaN();
  write("p: [0.1, 0.2]\n");
  EXPECT_THROW(StateFile(path_).save(rec), std::invalid_argument);
  EXPECT_EQ(read(), "p: [0.1, 0.2]\n") << "the old file stays";
}

TEST_F(StateFileTest, WrongSizeIsRefused) {
  write("model_path: /m\np: [0.25, 1, 2]\n");
  const StateFile::Loaded l = StateFile(path_).load(2);
  EXPECT_EQ(l.status, StateFile::Status::kRefused);
  EXPECT_NE(l.why.find("p has 3 values, the model's dim(p) is 2"), std::string::npos) << l.why;
  EXPECT_EQ(StateFile(path_).load(3).status, StateFile::Status::kLoaded);
  EXPECT_EQ(StateFile(path_).load().status, StateFile::Status::kLoaded) << "any size when none is asked for";
}

TEST_F(StateFileTest, UnwritablePathThrows) {
  GraspingStateRecord rec;
  rec.p = VectorD::Zero(2);
  EXPECT_THROW(StateFile(dir_ + "/no/such/dir/p.state").save(rec), std::runtime_error);
}

TEST_F(StateFileTest, UnreadableFileIsRefused) {
  ASSERT_EQ(mkdir(path_.c_str(), 0755), 0);
  StateFile::Loaded l = StateFile(path_).load(2);
  EXPECT_EQ(l.status, StateFile::Status::kRefused);
  EXPECT_NE(l.why.find("is a directory"), std::string::npos) << l.why;
  ASSERT_EQ(rmdir(path_.c_str()), 0);
  if (geteuid() != 0) {  // root reads any file
    write("p: [0.1, 0.2]\n");
    ASSERT_EQ(chmod(path_.c_str(), 0), 0);
    l = StateFile(path_).load(2);
    EXPECT_EQ(l.status, StateFile::Status::kRefused);
    EXPECT_NE(l.why.find("cannot read"), std::string::npos) << l.why;
  }
}

TEST(JointWrap, WrapsContinuousJointsToWithinPiOfTheirCentre) {
  // a real PR2 reports its rolls unwrapped: any multiple of 2 pi from the trained range
  const double two_pi = 2 * M_PI;
  for (double centre : {0.0, 0.04, -2.5, 3.0}) {
    for (double a : {0.0, 0.3, -3.1, 3.1, 7.0, -20.0, 1e3}) {
      const double w = JointWrap::wrapTo(a, centre);
      EXPECT_GE(w, centre - M_PI) << a << " about " << centre;
      EXPECT_LT(w, centre + M_PI) << a << " about " << centre;
      const double turns = (a - w) / two_pi;
      EXPECT_NEAR(turns, std::round(turns), 1e-9) << "a multiple of 2 pi away";
    }
  }
  EXPECT_NEAR(JointWrap::wrapTo(0.3 + 3 * two_pi, 0.0), 0.3, 1e-12);
  EXPECT_NEAR(JointWrap::wrapTo(-0.3 - two_pi, 0.04), -0.3, 1e-12);
  // the shortest difference: across the cut at pi
  EXPECT_NEAR(JointWrap::shortestDifference(3.1, -3.1), 3.1 - (-3.1) - two_pi, 1e-12);
  EXPECT_NEAR(JointWrap::shortestDifference(0.2 + two_pi, 0.1), 0.1, 1e-12);

  const std::vector<std::string> names = {"pan", "r_forearm_roll_joint", "flex", "r_wrist_roll_joint"};
  VectorD mean(6);  // dim(u) 4, then 2 of p
  mean << 0.1, 0.04, -1.7, 0.5, 0.0, 0.0;
  const JointWrap wrap = JointWrap::fromNames(names, {"r_wrist_roll_joint", "r_forearm_roll_joint"}, mean);
  ASSERT_EQ(wrap.size(), 4);
  EXPECT_FALSE(wrap.continuous(0));
  EXPECT_TRUE(wrap.continuous(1));
  EXPECT_TRUE(wrap.continuous(3));
  EXPECT_EQ(wrap.centre(3), 0.5);
  VectorD u(4);
  u << 4.0, 0.3 + two_pi, -1.7, 0.5 - 2 * two_pi;
  const VectorD w = wrap.wrap(u);
  EXPECT_EQ(w[0], 4.0) << "a revolute joint is never wrapped";
  EXPECT_NEAR(w[1], 0.3, 1e-12);
  EXPECT_EQ(w[2], -1.7);
  EXPECT_NEAR(w[3], 0.5, 1e-12);
  const VectorD d = wrap.difference(u, w);
  EXPECT_NEAR(d.cwiseAbs().maxCoeff(), 0.0, 1e-12) << "the same posture";
  VectorD v = w;
  v[0] += 0.1;
  EXPECT_NEAR(wrap.difference(v, u)[0], 0.1, 1e-12);
  // an empty wrap passes any posture through
  EXPECT_EQ(JointWrap().wrap(u), u);
  EXPECT_THROW(wrap.wrap(VectorD::Zero(3)), std::invalid_argument);
  EXPECT_THROW(JointWrap::fromNames(names, {}, VectorD::Zero(3)), std::invalid_argument);
  VectorD bad = mean.head(4);
  bad[1] = std::nan("");
  EXPECT_THROW(JointWrap({false, true, false, false}, bad), std::invalid_argument);
}

}  // namespace
}  // namespace tbnpb

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
