// The learning node's parameters checked without a master: LearningOptions::validate() and
// validateFor() say what is wrong, in the node's own sentences, all problems at once.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "tbnpb_learning/learning_options.h"

namespace tbnpb {
namespace {

LearningOptions usable() {
  LearningOptions o;
  o.model_path = "/models/sim.tbnpb";
  return o;
}

// dim(u) 2, dim(p) 2, joints a and b, trained states s0 (0, 0) and s1 (1, 2).
TbnpbModel smallModel() {
  TbnpbModel m(2, 2, {4, 8, 3});
  m.joint_names = {"a", "b"};
  m.pbTable().labels = {"s0", "s1"};
  m.pbTable().values = MatrixD(2, 2);
  m.pbTable().values << 0, 1, 0, 2;
  return m;
}

bool has(const std::vector<std::string>& errors, const std::string& text) {
  for (const auto& e : errors)
    if (e.find(text) != std::string::npos) return true;
  return false;
}

TEST(LearningOptions, DefaultsWithAModelPathAreUsable) {
  const LearningOptions o = usable();
  EXPECT_TRUE(o.validate().empty()) << joinErrors(o.validate());
  EXPECT_EQ(o.source(), CommandSource::kJointStates);
  const UpdaterConfig u = o.updaterConfig();  // cfg/Updater.cfg's defaults
  EXPECT_EQ(updateModeName(u.mode), "p");
  EXPECT_NEAR(u.c_collect, o.updater.c_collect_deg * M_PI / 180.0, 1e-15);
}

TEST(LearningOptions, MissingModelPath) {
  const std::vector<std::string> e = LearningOptions().validate();
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0], "need a '~model_path' parameter (a model file written by `rosrun tbnpb_learning train`)");
}

TEST(LearningOptions, CommandSource) {
  LearningOptions o = usable();
  o.command_source = "command";
  EXPECT_TRUE(o.validate().empty());
  EXPECT_EQ(o.source(), CommandSource::kCommand);
  o.command_source = "joints";
  const std::vector<std::string> e = o.validate();
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0], "'~command_source' must be joint_states or command, not 'joints'");
}

TEST(LearningOptions, PositivePeriodsAndRates) {
  const char* sentence = "'~pairing_tolerance', '~max_tip_age', '~estimate_rate' and '~diagnostic_period' must be > 0";
  for (double LearningOptions::*field : {&LearningOptions::pairing_tolerance, &LearningOptions::max_tip_age,
                                         &LearningOptions::estimate_rate, &LearningOptions::diagnostic_period}) {
    for (double bad : {0.0, -1.0, std::nan("")}) {
      LearningOptions o = usable();
      o.*field = bad;
      const std::vector<std::string> e = o.validate();
      ASSERT_EQ(e.size(), 1u) << bad;
      EXPECT_EQ(e[0], sentence);
    }
  }
  // positive but infinite: the pairing's own rule
  LearningOptions o = usable();
  o.max_tip_age = std::numeric_limits<double>::infinity();
  const std::vector<std::string> e = o.validate();
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0], "the pairing tolerance and the maximum tip age must be finite and > 0");
}

TEST(LearningOptions, RestWindow) {
  LearningOptions o = usable();
  o.pair_at_rest_window = 0.1;
  EXPECT_TRUE(o.validate().empty());
  o.pair_at_rest_window = -0.1;
  std::vector<std::string> e = o.validate();
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0], "'~pair_at_rest_window' / '~pair_at_rest_tolerance': the rest window must be >= 0 s");
  o.pair_at_rest_window = 0.1;
  o.pair_at_rest_tolerance = 0;
  e = o.validate();
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0], "'~pair_at_rest_window' / '~pair_at_rest_tolerance': the rest tolerance must be > 0 rad");
}

TEST(LearningOptions, UpdaterParameters) {
  LearningOptions o = usable();
  o.updater.mode = "gauss_newton";
  EXPECT_TRUE(o.validate().empty());
  EXPECT_EQ(o.updaterConfig().mode, UpdateMode::kGaussNewton);
  o.updater.n_max = 0;
  std::vector<std::string> e = o.validate();
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0], "updater parameters: N_max must be >= 1");
  o = usable();
  o.updater.mode = "q";
  e = o.validate();
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].rfind("updater parameters: ", 0), 0u) << e[0];
  EXPECT_THROW(o.updaterConfig(), std::invalid_argument);
}

TEST(LearningOptions, ReadErrorsAreReported) {
  LearningOptions o = usable();
  o.read_errors.push_back("'~continuous_joints' must be a list of joint names");
  const std::vector<std::string> e = o.validate();
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0], "'~continuous_joints' must be a list of joint names");
}

TEST(LearningOptions, EveryProblemAtOnce) {
  LearningOptions o;
  o.command_source = "x";
  o.estimate_rate = 0;
  o.pair_at_rest_tolerance = -1;
  o.updater.n_epoch = 0;
  const std::vector<std::string> e = o.validate();
  ASSERT_EQ(e.size(), 5u) << joinErrors(e);
  EXPECT_TRUE(has({e[0]}, "'~model_path'"));
  EXPECT_TRUE(has({e[1]}, "'~command_source'"));
  EXPECT_TRUE(has({e[2]}, "must be > 0"));
  EXPECT_TRUE(has({e[3]}, "rest tolerance"));
  EXPECT_TRUE(has({e[4]}, "N_epoch"));
  EXPECT_EQ(joinErrors({"a", "b"}), "a; b");
  EXPECT_EQ(joinErrors({}), "");
}

TEST(LearningOptions, FitsTheModel) {
  const TbnpbModel m = smallModel();
  LearningOptions o = usable();
  EXPECT_TRUE(o.validateFor(m).empty());
  EXPECT_EQ(o.named(m).joint_names, m.joint_names);
  // no hint: the centre of the trained states
  EXPECT_TRUE(o.initialP(m).isApprox((VectorD(2) << 0.5, 1.0).finished()));
  o.initial_label = "s1";
  EXPECT_TRUE(o.validateFor(m).empty());
  EXPECT_TRUE(o.initialP(m).isApprox((VectorD(2) << 1.0, 2.0).finished()));
  o.initial_p = std::vector<double>{0.25, -0.5};  // over the label
  EXPECT_TRUE(o.validateFor(m).empty());
  EXPECT_TRUE(o.initialP(m).isApprox((VectorD(2) << 0.25, -0.5).finished()));
  o.joint_names = std::vector<std::string>{"c", "d"};
  o.continuous_joints = {"d"};
  EXPECT_TRUE(o.validateFor(m).empty()) << joinErrors(o.validateFor(m));
  EXPECT_EQ(o.named(m).joint_names, (std::vector<std::string>{"c", "d"}));
}

TEST(LearningOptions, DoesNotFitTheModel) {
  const TbnpbModel m = smallModel();
  LearningOptions o = usable();
  o.joint_names = std::vector<std::string>{"a"};
  std::vector<std::string> e = o.validateFor(m);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0], "'~joint_names' has 1 names, the model's dim(u) is 2");

  o = usable();
  o.continuous_joints = {"b", "wrist"};
  e = o.validateFor(m);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0], "'~continuous_joints': wrist is not a joint of the model");

  o = usable();
  o.initial_label = "s9";
  e = o.validateFor(m);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0], "'~initial_label' s9 is not a trained state of the model");

  for (const std::vector<double>& p : {std::vector<double>{1.0}, std::vector<double>{1.0, std::nan("")}}) {
    o = usable();
    o.initial_p = p;
    e = o.validateFor(m);
    ASSERT_EQ(e.size(), 1u);
    EXPECT_EQ(e[0], "'~initial_p' needs 2 finite values");
  }

  TbnpbModel nameless = m;
  nameless.joint_names.clear();
  o = usable();
  e = o.validateFor(nameless);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0], "model /models/sim.tbnpb has no joint names: set '~joint_names' (or train with --joint-names)");
  o.joint_names = std::vector<std::string>{"a", "b"};  // named by the parameter instead
  EXPECT_TRUE(o.validateFor(nameless).empty());

  // all at once
  o = usable();
  o.continuous_joints = {"x"};
  o.initial_label = "s9";
  EXPECT_EQ(o.validateFor(m).size(), 2u);
}

}  // namespace
}  // namespace tbnpb

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
