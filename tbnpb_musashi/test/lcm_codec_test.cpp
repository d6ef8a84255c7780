// musashi_lcm without a master: decoding bytes that lie about their counts, checking states
// against the model, and the bridge's linear trajectory.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "tbnpb_musashi/lcm_codec.h"

namespace {

using tbnpb_musashi::JointRange;
using tbnpb_musashi::LinearTrajectory;

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kTol = 1e-12;  // interpolation is a few flops on values of order 1

tbnpb_lcm::muscle_state_t makeState(int muscles = 3) {
  tbnpb_lcm::muscle_state_t s;
  s.utime = 42;
  s.n = muscles;
  s.lengths.assign(static_cast<size_t>(muscles), 0.3);
  s.tensions.assign(static_cast<size_t>(muscles), 20.0);
  s.n_joints = 2;
  s.joint_names = {"a_joint", "b_joint"};
  s.joint_angles = {0.1, -0.2};
  return s;
}

tbnpb_lcm::muscle_command_t makeCommand() {
  tbnpb_lcm::muscle_command_t c;
  c.utime = 7;
  c.n = 2;
  c.names = {"biceps", "triceps"};
  c.lengths = {0.25, 0.31};
  return c;
}

template <class T>
std::vector<uint8_t> encode(const T& m) {
  std::vector<uint8_t> buf(static_cast<size_t>(m.getEncodedSize()));
  EXPECT_EQ(m.encode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  return buf;
}

// Overwrites the big-endian int32 at byte `at`.
void putInt32(std::vector<uint8_t>& b, size_t at, int32_t v) {
  const uint32_t u = static_cast<uint32_t>(v);
  for (int k = 0; k < 4; ++k) b[at + static_cast<size_t>(k)] = static_cast<uint8_t>(u >> (24 - 8 * k));
}

// Byte offsets in the encoded messages (fingerprint 8, utime 8, then the count).
constexpr size_t kCountAt = 16;
size_t stateJointCountAt(int muscles) { return kCountAt + 4 + 16 * static_cast<size_t>(muscles); }

}  // namespace

TEST(MusashiLcmDecode, StateRoundTrip) {
  const auto s = makeState();
  const auto buf = encode(s);
  tbnpb_lcm::muscle_state_t d;
  std::string why;
  ASSERT_TRUE(tbnpb_musashi::decodeMuscleState(buf.data(), buf.size(), d, why)) << why;
  EXPECT_EQ(d.utime, s.utime);
  EXPECT_EQ(d.lengths, s.lengths);
  EXPECT_EQ(d.tensions, s.tensions);
  EXPECT_EQ(d.joint_names, s.joint_names);
  EXPECT_EQ(d.joint_angles, s.joint_angles);
}

TEST(MusashiLcmDecode, CommandRoundTrip) {
  const auto c = makeCommand();
  const auto buf = encode(c);
  tbnpb_lcm::muscle_command_t d;
  std::string why;
  ASSERT_TRUE(tbnpb_musashi::decodeMuscleCommand(buf.data(), buf.size(), d, why)) << why;
  EXPECT_EQ(d.names, c.names);
  EXPECT_EQ(d.lengths, c.lengths);
}

TEST(MusashiLcmDecode, EveryTruncationAndTrailingBytesRefused) {
  auto state = encode(makeState());
  auto command = encode(makeCommand());
  tbnpb_lcm::muscle_state_t s;
  tbnpb_lcm::muscle_command_t c;
  std::string why;
  for (size_t n = 0; n < state.size(); ++n)
    EXPECT_FALSE(tbnpb_musashi::decodeMuscleState(state.data(), n, s, why)) << n;
  for (size_t n = 0; n < command.size(); ++n) {
    EXPECT_FALSE(tbnpb_musashi::decodeMuscleCommand(command.data(), n, c, why)) << n;
  }
  state.push_back(0);
  command.push_back(0);
  EXPECT_FALSE(tbnpb_musashi::decodeMuscleState(state.data(), state.size(), s, why));
  EXPECT_NE(why.find("after the message"), std::string::npos) << why;
  EXPECT_FALSE(tbnpb_musashi::decodeMuscleCommand(command.data(), command.size(), c, why));
}

TEST(MusashiLcmDecode, OtherTypeRefusedByFingerprint) {
  const auto command = encode(makeCommand());
  tbnpb_lcm::muscle_state_t s;
  std::string why;
  EXPECT_FALSE(tbnpb_musashi::decodeMuscleState(command.data(), command.size(), s, why));
  EXPECT_NE(why.find("fingerprint"), std::string::npos) << why;
}

// The generated decode() would throw (negative) or allocate tens of GB (huge) on these.
TEST(MusashiLcmDecode, LyingCountsRefusedWithoutDecoding) {
  const int32_t lies[] = {-1, std::numeric_limits<int32_t>::min(), std::numeric_limits<int32_t>::max(), 4, 1000};
  tbnpb_lcm::muscle_state_t s;
  tbnpb_lcm::muscle_command_t c;
  std::string why;
  for (int32_t lie : lies) {
    auto b = encode(makeState());
    putInt32(b, kCountAt, lie);
    EXPECT_FALSE(tbnpb_musashi::decodeMuscleState(b.data(), b.size(), s, why)) << "n = " << lie;
    b = encode(makeState());
    putInt32(b, stateJointCountAt(3), lie);
    EXPECT_FALSE(tbnpb_musashi::decodeMuscleState(b.data(), b.size(), s, why)) << "n_joints = " << lie;
    b = encode(makeState());
    putInt32(b, stateJointCountAt(3) + 4, lie);  // the first joint name's length
    EXPECT_FALSE(tbnpb_musashi::decodeMuscleState(b.data(), b.size(), s, why)) << "name length = " << lie;
    b = encode(makeCommand());
    putInt32(b, kCountAt, lie);
    EXPECT_FALSE(tbnpb_musashi::decodeMuscleCommand(b.data(), b.size(), c, why)) << "command n = " << lie;
    b = encode(makeCommand());
    putInt32(b, kCountAt + 4, lie);  // the first muscle name's length
    EXPECT_FALSE(tbnpb_musashi::decodeMuscleCommand(b.data(), b.size(), c, why)) << "command name length = " << lie;
  }
  // a zero-length string (no room even for its NUL) would make decode() assign SIZE_MAX chars
  auto b = encode(makeCommand());
  putInt32(b, kCountAt + 4, 0);
  EXPECT_FALSE(tbnpb_musashi::decodeMuscleCommand(b.data(), b.size(), c, why));
}

TEST(MusashiLcmDecode, RandomBytesNeverThrow) {
  std::mt19937 rng(3);
  tbnpb_lcm::muscle_state_t s;
  tbnpb_lcm::muscle_command_t c;
  std::string why;
  const auto good = encode(makeState());
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<uint8_t> b(rng() % 200);
    for (auto& v : b) v = static_cast<uint8_t>(rng());
    EXPECT_NO_THROW(tbnpb_musashi::decodeMuscleState(b.data(), b.size(), s, why));
    EXPECT_NO_THROW(tbnpb_musashi::decodeMuscleCommand(b.data(), b.size(), c, why));
    // a right fingerprint and random bytes after it: the counts are what is random
    std::vector<uint8_t> f(good.begin(), good.begin() + 8);
    f.insert(f.end(), b.begin(), b.end());
    EXPECT_NO_THROW(tbnpb_musashi::decodeMuscleState(f.data(), f.size(), s, why));
  }
}

TEST(MusashiLcmCheck, StateAgainstTheModel) {
  tbnpb_musashi::StateExpectation e;
  e.muscles = 3;
  e.joints = {"b_joint", "a_joint"};
  std::string why;
  EXPECT_TRUE(tbnpb_musashi::checkMuscleState(makeState(), e, why)) << why;

  EXPECT_FALSE(tbnpb_musashi::checkMuscleState(makeState(4), e, why));
  EXPECT_NE(why.find("model has 3"), std::string::npos) << why;
  auto s = makeState();
  s.joint_names[1] = "c_joint";
  EXPECT_FALSE(tbnpb_musashi::checkMuscleState(s, e, why));
  EXPECT_NE(why.find("c_joint"), std::string::npos) << why;
  s = makeState();
  s.joint_names[1] = "a_joint";
  EXPECT_FALSE(tbnpb_musashi::checkMuscleState(s, e, why)) << "a joint twice";
  s = makeState();
  s.n_joints = 1;
  s.joint_names.resize(1);
  s.joint_angles.resize(1);
  EXPECT_FALSE(tbnpb_musashi::checkMuscleState(s, e, why)) << "a joint missing";
  s = makeState();
  s.n_joints = 3;  // the count disagrees with the arrays (a message built in memory)
  EXPECT_FALSE(tbnpb_musashi::checkMuscleState(s, e, why));
  for (int field = 0; field < 3; ++field) {
    s = makeState();
    (field == 0 ? s.lengths : field == 1 ? s.tensions : s.joint_angles)[1] = kNaN;
    EXPECT_FALSE(tbnpb_musashi::checkMuscleState(s, e, why)) << "NaN in field " << field;
    EXPECT_NE(why.find("NaN"), std::string::npos) << why;
  }
  s = makeState();
  s.tensions[0] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(tbnpb_musashi::checkMuscleState(s, e, why));

  // while the model's muscle count is unknown any n >= 1 passes, the rest is still checked
  tbnpb_musashi::StateExpectation unknown;
  unknown.joints = e.joints;
  EXPECT_TRUE(tbnpb_musashi::checkMuscleState(makeState(5), unknown, why)) << why;
  EXPECT_FALSE(tbnpb_musashi::checkMuscleState(makeState(0), unknown, why)) << "no muscle";
}

namespace {

const std::vector<std::string> kJoints = {"j0", "j1", "j2"};
const std::vector<JointRange> kLimits = {{-1, 1}, {-2, 0}, {-1, 1}};

LinearTrajectory makeOrFail(double t0, const std::vector<double>& start, const std::vector<std::string>& names,
                            const std::vector<double>& times, const std::vector<std::vector<double>>& positions) {
  LinearTrajectory t;
  std::string why;
  EXPECT_TRUE(LinearTrajectory::make(kJoints, kLimits, t0, start, names, times, positions, t, why)) << why;
  return t;
}

bool refused(const std::vector<std::string>& names, const std::vector<double>& times,
             const std::vector<std::vector<double>>& positions, std::string& why) {
  LinearTrajectory t;
  return !LinearTrajectory::make(kJoints, kLimits, 10.0, {0, -1, 0}, names, times, positions, t, why) && t.empty();
}

void expectNear(const std::vector<double>& a, const std::vector<double>& b, const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(a[k], b[k], kTol) << what << " [" << k << "]";
}

}  // namespace

TEST(MusashiTrajectory, LinearFromTheStartPostureAndHolds) {
  // names out of order and a subset: j2 keeps its start angle
  const auto t = makeOrFail(10.0, {0, -1, 0.5}, {"j1", "j0"}, {1.0, 3.0}, {{-2, 1}, {0, -1}});
  EXPECT_DOUBLE_EQ(t.startTime(), 10.0);
  EXPECT_DOUBLE_EQ(t.endTime(), 13.0);
  expectNear(t.at(9.0), {0, -1, 0.5}, "before the start: the start posture");
  expectNear(t.at(10.5), {0.5, -1.5, 0.5}, "half way to the first point");
  expectNear(t.at(11.0), {1, -2, 0.5}, "at the first point");
  expectNear(t.at(12.5), {-0.5, -0.5, 0.5}, "three quarters to the second");
  expectNear(t.at(100.0), {-1, 0, 0.5}, "after the end: the last point");
  expectNear(t.finalPosture(), {-1, 0, 0.5}, "final posture");
}

TEST(MusashiTrajectory, FirstPointAtZeroJumpsAndStartIsClamped) {
  const auto t = makeOrFail(5.0, {0, 0.01, 0}, {"j0", "j1", "j2"}, {0.0, 2.0}, {{0.4, -0.4, 0.2}, {0, 0, 0}});
  expectNear(t.at(5.0), {0.4, -0.4, 0.2}, "a point at 0 replaces the start");
  expectNear(t.at(6.0), {0.2, -0.2, 0.1}, "then linear");
  // a measured start just beyond a limit (j1 <= 0) is clamped, so every sample is within the limits
  const auto c = makeOrFail(5.0, {0, 0.01, 0}, {"j0"}, {1.0}, {{0.5}});
  expectNear(c.at(5.0), {0, 0, 0}, "clamped start");
}

TEST(MusashiTrajectory, BadTrajectoriesRefused) {
  std::string why;
  EXPECT_TRUE(refused({}, {1.0}, {{}}, why)) << "no names";
  EXPECT_TRUE(refused({"j0", "nope"}, {1.0}, {{0, 0}}, why));
  EXPECT_NE(why.find("unknown joint 'nope'"), std::string::npos) << why;
  EXPECT_TRUE(refused({"j0", "j0"}, {1.0}, {{0, 0}}, why)) << "repeated joint";
  EXPECT_TRUE(refused({"j0"}, {}, {}, why)) << "no points";
  EXPECT_TRUE(refused({"j0", "j1"}, {1.0}, {{0}}, why)) << "sizes";
  EXPECT_TRUE(refused({"j0"}, {1.0}, {{kNaN}}, why)) << "NaN";
  EXPECT_NE(why.find("NaN"), std::string::npos) << why;
  EXPECT_TRUE(refused({"j0"}, {1.0, 1.0}, {{0}, {0.1}}, why)) << "equal times";
  EXPECT_TRUE(refused({"j0"}, {2.0, 1.0}, {{0}, {0.1}}, why)) << "decreasing times";
  EXPECT_TRUE(refused({"j0"}, {-1.0}, {{0}}, why)) << "negative time";
  EXPECT_TRUE(refused({"j1"}, {1.0}, {{0.2}}, why)) << "beyond the upper limit";
  EXPECT_NE(why.find("outside its limits"), std::string::npos) << why;
  EXPECT_TRUE(refused({"j0"}, {1.0}, {{-1.5}}, why)) << "beyond the lower limit";
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
