// The lock-step gate: who is waited for, what is passed on, and that a silent node delays the
// simulation by the timeout once and then no more.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "tbnpb_common/lock_step_gate.h"

using tbnpb_common::LockStepGate;
using Clock = std::chrono::steady_clock;

namespace {
double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
}  // namespace

TEST(LockStepGate, RefusesABadTimeout) {
  EXPECT_THROW(LockStepGate(0.0), std::invalid_argument);
  EXPECT_THROW(LockStepGate(-1.0), std::invalid_argument);
}

TEST(LockStepGate, NobodyToWaitForBeforeTheFirstAcknowledgement) {
  LockStepGate g(1.0);
  g.published("joint_states", 1.0);
  EXPECT_TRUE(g.behind("joint_states").empty());
  EXPECT_TRUE(g.wait("joint_states").empty());
}

TEST(LockStepGate, WaitsForEveryNodeOfTheInputOnly) {
  LockStepGate g(5.0);
  g.ack("/controller", "joint_states", 1.00);
  g.ack("/learning", "joint_states", 1.00);
  g.ack("/detector", "cloud", 1.00);
  g.published("joint_states", 1.01);
  EXPECT_EQ(g.behind("joint_states").size(), 2u);
  EXPECT_TRUE(g.behind("cloud").empty());  // no cloud published since the detector's ack
  g.ack("/controller", "joint_states", 1.01);
  ASSERT_EQ(g.behind("joint_states").size(), 1u);
  EXPECT_EQ(g.behind("joint_states")[0], "/learning (joint_states)");
  // the last acknowledgement, from another thread, releases a waiting simulator
  std::thread late([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    g.ack("/learning", "joint_states", 1.01);
  });
  const auto t0 = Clock::now();
  EXPECT_TRUE(g.wait("joint_states").empty());
  const double waited = secondsSince(t0);
  late.join();
  EXPECT_GT(waited, 0.05);               // it waited for the acknowledgement sent after 0.1 s
  EXPECT_LT(waited, 0.5 * g.timeout());  // and was released by it, not by the timeout
}

TEST(LockStepGate, WaitsForWhatWasPassedOn) {
  LockStepGate g(5.0);
  g.ack("/detector", "cloud", 0.5);
  g.ack("/learning", "tip", 0.5);
  g.published("cloud", 1.0);
  // the frame gave a tip: the next frame waits for the learning node's acknowledgement of it too
  g.ack("/detector", "cloud", 1.0, {"tip"});
  ASSERT_EQ(g.behind("cloud").size(), 1u);
  EXPECT_EQ(g.behind("cloud")[0], "/learning (tip)");
  g.ack("/learning", "tip", 1.0);
  EXPECT_TRUE(g.behind("cloud").empty());
  // a frame without a tip waits for the detector only
  g.published("cloud", 1.1);
  g.ack("/detector", "cloud", 1.1);
  EXPECT_TRUE(g.behind("cloud").empty());
}

TEST(LockStepGate, KeepsWhatWasPassedOnWhenItsAcknowledgementCameFirst) {
  // musashi_sim: the bridge can answer a muscle state before the simulator comes back from
  // sending it; what it passed on is still waited for
  LockStepGate g(5.0);
  g.ack("/bridge", "muscle_state", 0.5);
  g.ack("/controller", "joint_states", 0.5);
  g.ack("/bridge", "muscle_state", 1.0, {"joint_states"});
  g.published("muscle_state", 1.0);
  ASSERT_EQ(g.behind("muscle_state").size(), 1u);
  EXPECT_EQ(g.behind("muscle_state")[0], "/controller (joint_states)");
  g.ack("/controller", "joint_states", 1.0);
  EXPECT_TRUE(g.behind("muscle_state").empty());
  // what was passed on from an older message is not (its wait is over)
  g.ack("/bridge", "muscle_state", 1.1, {"joint_states"});
  g.published("muscle_state", 1.2);
  EXPECT_EQ(g.behind("muscle_state"), std::vector<std::string>{"/bridge (muscle_state)"});
}

TEST(LockStepGate, GivesUpOnASilentNodeOnceUntilItComesBack) {
  LockStepGate g(0.2);
  g.ack("/detector", "cloud", 1.0);
  g.published("cloud", 2.0);
  const auto t0 = Clock::now();
  const auto late = g.wait("cloud");
  EXPECT_GE(secondsSince(t0), 0.19);
  ASSERT_EQ(late.size(), 1u);
  EXPECT_EQ(late[0], "/detector (cloud)");
  EXPECT_TRUE(g.nodes("cloud").empty());
  // given up: nobody holds the next frames
  g.published("cloud", 3.0);
  EXPECT_TRUE(g.behind("cloud").empty());
  EXPECT_TRUE(g.wait("cloud").empty());
  // it acknowledges again (a restarted detector): waited for again
  g.ack("/detector", "cloud", 3.0);
  EXPECT_EQ(g.nodes("cloud").size(), 1u);
  g.published("cloud", 4.0);
  EXPECT_EQ(g.behind("cloud").size(), 1u);
}

TEST(LockStepGate, WaitsForTheFirstTakerOfWhatWasPassedOn) {
  LockStepGate g(5.0);
  g.ack("/experiment", "ground_truth", 0.0);  // announced: waited for from now on
  g.published("ground_truth", 1.0);
  // the experiment sent a goal: nobody has acknowledged "goal" yet, but the controller may be
  // on its way with it; waited for, and released by its first acknowledgement
  g.ack("/experiment", "ground_truth", 1.0, {"goal"});
  ASSERT_EQ(g.behind("ground_truth").size(), 1u);
  EXPECT_EQ(g.behind("ground_truth")[0], "nobody yet (goal)");
  std::thread controller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    g.ack("/controller", "goal", 1.0, {"command"});
    g.ack("/pr2_sim", "command", 1.0);
  });
  const auto t0 = Clock::now();
  EXPECT_TRUE(g.wait("ground_truth").empty());  // nobody late: released by the acknowledgements
  const double waited = secondsSince(t0);
  controller.join();
  EXPECT_LT(waited, 0.5 * g.timeout());  // and not by the timeout
}

TEST(LockStepGate, WaitsOnceForWhatNobodyTakes) {
  LockStepGate g(0.2);
  g.ack("/experiment", "ground_truth", 0.0);
  // something passed on that nobody takes: waited for once, up to the timeout, then not again
  g.published("ground_truth", 2.0);
  g.ack("/experiment", "ground_truth", 2.0, {"remark"});
  const auto t0 = Clock::now();
  const auto late = g.wait("ground_truth");
  EXPECT_GE(secondsSince(t0), 0.19);
  ASSERT_EQ(late.size(), 1u);
  EXPECT_EQ(late[0], "nobody yet (remark)");
  g.published("ground_truth", 3.0);
  g.ack("/experiment", "ground_truth", 3.0, {"remark"});
  EXPECT_TRUE(g.behind("ground_truth").empty());
  // until someone takes it
  g.ack("/listener", "remark", 0.0);
  g.published("ground_truth", 4.0);
  g.ack("/experiment", "ground_truth", 4.0, {"remark"});
  ASSERT_EQ(g.behind("ground_truth").size(), 1u);
  EXPECT_EQ(g.behind("ground_truth")[0], "/listener (remark)");
}

TEST(LockStepGate, ResetForgetsTheAcknowledgements) {
  LockStepGate g(5.0);
  g.ack("/controller", "joint_states", 100.0);
  g.reset();
  EXPECT_TRUE(g.behind("joint_states").empty());   // nothing pending after a reset
  g.published("joint_states", 1.0);                // simulated time started again
  EXPECT_EQ(g.behind("joint_states").size(), 1u);  // the old acknowledgement of 100 s does not count
  g.ack("/controller", "joint_states", 1.0);
  EXPECT_TRUE(g.behind("joint_states").empty());
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
