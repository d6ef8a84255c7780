// The replay's core (no ROS): the learning node's rules on recorded inputs, and its files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "tbnpb_learning/replay.h"

using namespace tbnpb;

namespace {

constexpr int64_t kS = 1000000000;  // [ns]
constexpr int64_t kT0 = 1700000000 * kS;

TbnpbModel tinyModel() {
  TbnpbModel m(3, 2, {5, 16, 3});
  m.network().initialize(2);
  m.joint_names = {"a", "b", "c"};
  return m;
}

std::vector<double> pos(double a) { return {a, -a, 0.5 * a}; }
VectorD vec(const std::vector<double>& v) { return Eigen::Map<const VectorD>(v.data(), v.size()); }
const std::vector<std::string> kNames = {"a", "b", "c"};

std::string tempDir() {
  char tmpl[] = "/tmp/replay_test_XXXXXX";
  const char* d = ::mkdtemp(tmpl);
  return d ? d : "";
}

}  // namespace

TEST(Replay, TimesAreRosSeconds) {
  // sec + 1e-9 * nsec as ros::Time::toSec() computes it (to the rounding: with FMA the compiler
  // may fuse it, here as in the node's translation unit)
  EXPECT_EQ(rosSeconds(0), 0.0);
  EXPECT_DOUBLE_EQ(rosSeconds(kS / 10), 0.1);
  EXPECT_DOUBLE_EQ(rosSeconds(kT0 + 5), 1700000000.0 + 1e-9 * 5.0);
  EXPECT_DOUBLE_EQ(rosSeconds(-kS / 2), -0.5);  // (sec -1, nsec 5e8), as ros::Duration keeps it
  EXPECT_DOUBLE_EQ(rosSeconds(-kS - kS / 4), -1.25);
  EXPECT_EQ(formatStamp(kT0 + 42), "1700000000.000000042");
  EXPECT_EQ(formatStamp(-kS / 2), "-0.500000000");
}

TEST(Replay, RefusesTipsByTheNodesRules) {
  ReplayOptions o;  // joint states, tolerance 0.1 s, tips at most 1 s old
  Replay r(tinyModel(), VectorD::Zero(2), UpdaterConfig(), o);
  // no joint state yet: unpaired
  r.tip(kT0, kT0, 0.1, 0.2, 0.3, nullptr);
  r.jointState(kT0, kT0, kNames, pos(0.0));
  r.tip(kT0 + kS / 100, kT0 + kS / 50, 0.1, 0.2, 0.3, nullptr);  // paired (10 ms off)
  r.tip(kT0 + kS / 100, kT0 + kS / 50, 0.1, 0.2, 0.3, nullptr);  // the same stamp: not newer
  r.tip(kT0 + kS / 2, kT0 + kS / 2, 0.1, 0.2, 0.3, nullptr);     // 0.5 s from the joint state: unpaired
  r.tip(kT0 + kS / 20, kT0 + 2 * kS, 0.1, 0.2, 0.3, nullptr);    // received 1.95 s after its stamp: stale
  r.tip(kT0 + kS / 20, kT0 + kS / 20, NAN, 0.2, 0.3, nullptr);   // NaN
  r.tip(kT0 + kS / 20, kT0 + kS / 20, 0.1, 0.2, 0.3, [](VectorD&, std::string& why) {
    why = "no such frame";
    return false;
  });
  ASSERT_EQ(r.tips().size(), 7u);
  const char* expected[] = {"unpaired", "", "not_newer", "unpaired", "stale", "nan", "tf"};
  for (size_t i = 0; i < 7; ++i) EXPECT_EQ(r.tips()[i].refusal, expected[i]) << "tip " << i;
  // a tip refused by tf is not accepted: a later one with the same stamp pairs
  r.tip(kT0 + kS / 20, kT0 + kS / 20, 0.1, 0.2, 0.3, nullptr);
  EXPECT_TRUE(r.tips().back().paired());
  const ReplayFigures f = r.figures(0);
  EXPECT_EQ(f.tips, 8);
  EXPECT_EQ(f.paired, 2);
  EXPECT_EQ(f.refused.at("unpaired"), 2);
  EXPECT_EQ(f.refused.at("not_newer"), 1);
  EXPECT_EQ(f.refused.at("stale"), 1);
  EXPECT_EQ(f.refused.at("nan"), 1);
  EXPECT_EQ(f.refused.at("tf"), 1);
  // both paired tips came with the same u: only the first is collected (C_collect)
  EXPECT_EQ(f.collected, 1);
}

TEST(Replay, JointStatesOfOtherJointsAreIgnoredNotRefused) {
  Replay r(tinyModel(), VectorD::Zero(2), UpdaterConfig(), ReplayOptions());
  r.jointState(kT0, kT0, {"head_pan", "head_tilt"}, {0.0, 0.0});          // none of ours: foreign
  r.jointState(kT0, kT0, {"a", "b"}, {0.0, 0.0});                         // some of ours, one missing: refused
  r.jointState(kT0, kT0, kNames, {0.0, NAN, 0.0});                        // NaN: refused
  r.jointState(kT0, kT0, kNames, {0.0, 0.0});                             // sizes: refused
  r.jointState(kT0, kT0, {"c", "head", "b", "a"}, {3.0, 9.0, 2.0, 1.0});  // any order, extra joints
  EXPECT_EQ(r.commandsForeign(), 1);
  EXPECT_EQ(r.commandsRefused(), 3);
  EXPECT_EQ(r.commandsUsed(), 1);
  r.tip(kT0, kT0, 0.1, 0.2, 0.3, nullptr);
  ASSERT_TRUE(r.tips().back().paired());
  EXPECT_EQ(r.tips().back().u, vec({1.0, 2.0, 3.0}));
}

TEST(Replay, WrapsTheContinuousJointsOfJointStates) {
  ReplayOptions o;
  o.continuous_joints = {"c"};
  TbnpbModel m = tinyModel();
  m.normalization().input_mean[2] = 1.0;  // the training mean of c: wrapped into [1 - pi, 1 + pi)
  Replay r(m, VectorD::Zero(2), UpdaterConfig(), o);
  r.jointState(kT0, kT0, kNames, {0.5, 7.0, 1.0 + 4 * M_PI + 0.25});
  r.tip(kT0, kT0, 0.1, 0.2, 0.3, nullptr);
  ASSERT_TRUE(r.tips().back().paired());
  EXPECT_DOUBLE_EQ(r.tips().back().u[0], 0.5);
  EXPECT_DOUBLE_EQ(r.tips().back().u[1], 7.0);  // not continuous: as it came
  EXPECT_NEAR(r.tips().back().u[2], 1.25, 1e-12);
  o.continuous_joints = {"r_forearm_roll_joint"};
  EXPECT_THROW(Replay(m, VectorD::Zero(2), UpdaterConfig(), o), std::invalid_argument);
}

TEST(Replay, PairsAtRestOnlyWithARestWindow) {
  ReplayOptions o;
  o.pair_at_rest_window = 0.1;  // as pr2_robot.launch
  Replay r(tinyModel(), VectorD::Zero(2), UpdaterConfig(), o);
  // the arm moves at 1 rad/s for 0.2 s, then stands; joint states at 100 Hz
  for (int k = 0; k <= 50; ++k)
    r.jointState(kT0 + k * kS / 100, kT0 + k * kS / 100, kNames, pos(std::min(k, 20) * 0.01));
  r.tip(kT0 + kS / 10, kT0 + kS / 2, 0.1, 0.2, 0.3, nullptr);        // at 0.1 s, moving
  r.tip(kT0 + 35 * kS / 100, kT0 + kS / 2, 0.1, 0.2, 0.3, nullptr);  // at 0.35 s, 0.15 s after it stopped
  ASSERT_EQ(r.tips().size(), 2u);
  EXPECT_EQ(r.tips()[0].refusal, "moving");
  EXPECT_TRUE(r.tips()[1].paired()) << r.tips()[1].why;
  EXPECT_EQ(r.figures(0).refused.at("moving"), 1);
  o.pair_at_rest_window = -1.0;
  EXPECT_THROW(Replay(tinyModel(), VectorD::Zero(2), UpdaterConfig(), o), std::invalid_argument);
}

TEST(Replay, EstimatesAreThrottledByTheJointStatesStamps) {
  ReplayOptions o;
  o.estimate_rate = 10.0;
  Replay r(tinyModel(), VectorD::Zero(2), UpdaterConfig(), o);
  // received whenever: the node throttles by the stamps
  const int64_t stamps[] = {0, 50, 99, 100, 150, 201, 180};  // [ms]
  for (int64_t ms : stamps) r.jointState(kT0 + ms * kS / 1000, kT0 + 7 * kS, kNames, pos(0.001 * ms));
  ASSERT_EQ(r.estimates().size(), 4u);
  // 0, 100 (exactly the period after), 201; 180 is before the last one: published
  EXPECT_EQ(r.estimates()[0].stamp, kT0);
  EXPECT_EQ(r.estimates()[1].stamp, kT0 + kS / 10);
  EXPECT_EQ(r.estimates()[2].stamp, kT0 + 201 * kS / 1000);
  EXPECT_EQ(r.estimates()[3].stamp, kT0 + 180 * kS / 1000);
  const VectorD u = vec(pos(0.1));
  EXPECT_EQ(r.estimates()[1].x, r.model().estimate(u, VectorD::Zero(2)));
}

TEST(Replay, CommandsInEffectAndTheLockStepThrottle) {
  ReplayOptions o;
  o.source = CommandSource::kCommand;
  Replay r(tinyModel(), VectorD::Zero(2), UpdaterConfig(), o);
  r.jointState(kT0, kT0, kNames, pos(0.5));  // not the source: ignored
  EXPECT_EQ(r.commandsUsed(), 0);
  r.command(kT0, kT0, kNames, nullptr, 0);  // no points: refused
  EXPECT_EQ(r.commandsRefused(), 1);
  const std::vector<double> p1 = pos(0.2), p2 = pos(0.6);
  r.command(kT0, kT0, kNames, &p1, kS);                 // due at T0 + 1 s
  r.command(kT0 + kS, kT0 + kS / 20, kNames, &p2, kS);  // due at T0 + 2 s, received 50 ms after the first
  // without lock step the throttle runs on the receipt times: the second estimate is held back
  EXPECT_EQ(r.estimates().size(), 1u);
  EXPECT_EQ(r.estimates()[0].stamp, kT0 + kS);
  // a tip at T0 + 1.5 s: the first command is in effect
  r.tip(kT0 + 3 * kS / 2, kT0 + 3 * kS / 2, 0.1, 0.2, 0.3, nullptr);
  ASSERT_TRUE(r.tips().back().paired());
  EXPECT_EQ(r.tips().back().u, vec(p1));
  // at T0 + 1.95 s the second, due within the tolerance after it
  r.tip(kT0 + 1950 * kS / 1000, kT0 + 1950 * kS / 1000, 0.1, 0.2, 0.3, nullptr);
  EXPECT_EQ(r.tips().back().u, vec(p2));

  o.lock_step = true;  // throttled by the commands' stamps: both estimates go out
  Replay l(tinyModel(), VectorD::Zero(2), UpdaterConfig(), o);
  l.command(kT0, kT0, kNames, &p1, kS);
  l.command(kT0 + kS, kT0 + kS / 20, kNames, &p2, kS);
  EXPECT_EQ(l.estimates().size(), 2u);
}

TEST(Replay, RunsTheNodesUpdaterSampleBySample) {
  // the replay's p after each tip is the updater's own, fed the same samples
  UpdaterConfig cfg;
  cfg.n_thre = 3;
  const VectorD p0 = VectorD::Constant(2, 0.1);
  Replay r(tinyModel(), p0, cfg, ReplayOptions());
  GraspingStateUpdater reference(tinyModel(), p0, cfg);
  int updates = 0;
  for (int i = 0; i < 12; ++i) {
    const int64_t t = kT0 + i * kS / 5;
    const std::vector<double> q = pos(0.3 * i);
    r.jointState(t, t, kNames, q);
    const double x = 0.3 + 0.01 * i, y = -0.2, z = 0.1 * std::sin(i);
    r.tip(t + kS / 100, t + kS / 50, x, y, z, nullptr);
    VectorD m(3);
    m << x, y, z;
    const VectorD before = reference.model().estimate(vec(q), reference.p());
    const auto out = reference.offer(vec(q), m);
    updates += out.updated;
    const ReplayTip& tip = r.tips().back();
    ASSERT_TRUE(tip.paired()) << tip.why;
    EXPECT_EQ(tip.collected, out.collected);
    EXPECT_EQ(tip.updated, out.updated);
    EXPECT_EQ(tip.p, reference.p()) << "tip " << i;
    EXPECT_EQ(tip.estimate, before);
    EXPECT_EQ(tip.buffered, reference.buffered());
  }
  EXPECT_GT(updates, 5);
  EXPECT_NE(r.updater().p(), p0);
  const ReplayFigures f = r.figures(4);
  EXPECT_EQ(f.collected, 12);
  EXPECT_EQ(f.updates, reference.updateCount());
  EXPECT_EQ(f.paired_after, 8);  // the tips after the 4th collected sample: the 5th to the 12th
  double sum = 0;
  for (size_t i = 4; i < r.tips().size(); ++i) sum += r.tips()[i].error();
  EXPECT_NEAR(f.mean_error_after, sum / 8, 1e-15);
  EXPECT_TRUE(std::isnan(r.figures(100).mean_error_after));
}

TEST(Replay, RefusesABadStart) {
  TbnpbModel unnamed = tinyModel();
  unnamed.joint_names.clear();
  EXPECT_THROW(Replay(unnamed, VectorD::Zero(2), UpdaterConfig(), ReplayOptions()), std::invalid_argument);
  EXPECT_THROW(Replay(tinyModel(), VectorD::Zero(3), UpdaterConfig(), ReplayOptions()), std::invalid_argument);
  ReplayOptions o;
  o.max_tip_age = 0;
  EXPECT_THROW(Replay(tinyModel(), VectorD::Zero(2), UpdaterConfig(), o), std::invalid_argument);
  UpdaterConfig c;
  c.n_max = 0;
  EXPECT_THROW(Replay(tinyModel(), VectorD::Zero(2), c, ReplayOptions()), std::invalid_argument);
}

TEST(Replay, FilesHoldEveryPairedTipAndEstimate) {
  Replay r(tinyModel(), VectorD::Zero(2), UpdaterConfig(), ReplayOptions());
  r.jointState(kT0, kT0, kNames, pos(0.0));
  r.tip(kT0, kT0, 0.1, 0.2, 0.3, nullptr);
  r.tip(kT0, kT0, 0.1, 0.2, 0.3, nullptr);  // not newer: not in the trajectory
  r.jointState(kT0 + kS, kT0 + kS, kNames, pos(1.0));
  r.tip(kT0 + kS, kT0 + kS, 0.1, 0.2, 0.3, nullptr);
  const std::string csv = replayTrajectoryCsv(r);
  std::istringstream lines(csv);
  std::string header, row;
  std::getline(lines, header);
  EXPECT_EQ(header.rfind("stamp,received,p0,p1,update_count,buffered_samples,", 0), 0u) << header;
  int rows = 0;
  while (std::getline(lines, row)) ++rows;
  EXPECT_EQ(rows, 2);
  EXPECT_NE(csv.find("\n1700000001.000000000,1700000001.000000000,"), std::string::npos) << csv;
  const std::string est = replayEstimatesCsv(r);
  EXPECT_EQ(std::count(est.begin(), est.end(), '\n'), 3) << est;  // header + 2 estimates
  const std::string json = replaySummaryJson(r.figures(0), "b.bag", "m.tbnpb", 60.0, 1.5);
  EXPECT_NE(json.find("\"samples_collected\": 2"), std::string::npos) << json;
  EXPECT_NE(json.find("\"tips_refused\": {\"not_newer\": 1}"), std::string::npos) << json;
  EXPECT_NE(json.find("\"wall_time_per_recorded_minute_s\": 1.5"), std::string::npos) << json;
  // no tip after 5 samples: null, not NaN (JSON)
  EXPECT_NE(replaySummaryJson(r.figures(5), "b", "m", 1, 1).find("\"error_mean_after_m\": null"), std::string::npos);
}

TEST(Replay, ReadsTheNodesFlatYaml) {
  const auto m = parseFlatYaml(
      "# the updater\nenabled: true\nc_collect_deg: 10.0   # [deg]\n\nmode: 'gauss_newton'\n"
      "initial_p: [0.5, -1]\njoint_names: [\"a\", b]\nlabel: \"x # not a comment\"\n---\n",
      "t.yaml");
  EXPECT_EQ(m.size(), 6u);
  EXPECT_EQ(m.at("enabled"), "true");
  EXPECT_EQ(m.at("c_collect_deg"), "10.0");
  EXPECT_EQ(m.at("mode"), "gauss_newton");
  EXPECT_EQ(m.at("initial_p"), "[0.5, -1]");
  EXPECT_EQ(m.at("label"), "x # not a comment");
  EXPECT_THROW(parseFlatYaml("a: 1\na: 2\n", "t"), std::invalid_argument);
  EXPECT_THROW(parseFlatYaml("group:\n  a: 1\n", "t"), std::invalid_argument);
  EXPECT_THROW(parseFlatYaml("- a\n", "t"), std::invalid_argument);
  EXPECT_THROW(parseFlatYaml("just words\n", "t"), std::invalid_argument);
  EXPECT_THROW(parseFlatYaml("a: [1, 2\n", "t"), std::invalid_argument);
  EXPECT_THROW(parseFlatYaml("a: 'open\n", "t"), std::invalid_argument);
  try {
    parseFlatYaml("a: 1\nb\n", "f.yaml");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("f.yaml:2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(readFlatYaml("/nonexistent/updater.yaml"), std::invalid_argument);
}

TEST(Replay, WritesFilesWholeOrNotAtAll) {
  const std::string dir = tempDir();
  ASSERT_FALSE(dir.empty());
  const std::string path = dir + "/out.csv";
  writeFileAtomically(path, "old\n");
  writeFileAtomically(path, "new\n");
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  EXPECT_EQ(s.str(), "new\n");
  EXPECT_THROW(writeFileAtomically(dir + "/no/such/dir/out.csv", "x"), std::runtime_error);
  std::remove(path.c_str());
  EXPECT_EQ(::rmdir(dir.c_str()), 0) << "a temporary file was left in " << dir;
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
