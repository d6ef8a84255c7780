// The simulators' service waits without ROS (settle.h): ~move_and_settle's run to the bound and
// its report, and the wait after a push while another thread steps the simulation.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "pr2_test_support.h"
#include "tbnpb_sim/pr2_sim.h"
#include "tbnpb_sim/settle.h"

using namespace tbnpb_sim;

namespace {

using tbnpb_sim_test::pr2Model;

SimParams armParams() {
  SimParams p;
  p.initial["torso_lift_joint"] = 0.0;
  return p;
}

// A move of the shoulder and elbow over `move_time` [s].
void command(Pr2Sim& sim, double move_time) {
  Trajectory t;
  t.joints = {"r_shoulder_pan_joint", "r_shoulder_lift_joint", "r_elbow_flex_joint"};
  t.times = {move_time};
  t.positions = {{-0.6, 0.3, -1.2}};
  std::string why;
  ASSERT_TRUE(sim.setTrajectory(t, why)) << why;
}

constexpr double kSettled = 1e-3;  // [m] over the last 0.1 s: SettleOptions' default

}  // namespace

TEST(Settle, SettlesWithinTheBound) {
  Pr2Sim sim(pr2Model(), armParams(), {}, GraspState());
  command(sim, 1.0);
  std::vector<Eigen::Vector3d> tips;  // after every step, to check the report against
  const SettleReport r = stepAndSettle(sim, 1.0 + 4.0, [&] {
    tips.push_back(sim.tipInModelFrame());
    return true;
  });
  EXPECT_TRUE(r.completed);
  EXPECT_EQ(r.steps, 5000);
  EXPECT_NEAR(r.duration, 5.0, 1e-9);
  EXPECT_NEAR(sim.time(), 5.0, 1e-9);
  ASSERT_EQ(tips.size(), 5000u);
  EXPECT_TRUE(r.settled) << "still moved " << r.residual_motion << " m in the last 0.1 s";
  EXPECT_LT(r.residual_motion, kSettled);
  EXPECT_TRUE(sim.settled({2e-3, 2e-2})) << "the arm at its targets, not moving";
  EXPECT_EQ(r.tip, tips.back());
  // the residual motion is over the last 0.1 s: from the tip 100 steps before the end
  EXPECT_NEAR(r.residual_motion, (tips.back() - tips[tips.size() - 101]).norm(), 1e-12);
  EXPECT_EQ(settleMessage(r), "settled after 5.000000 s");
}

TEST(Settle, ReportsNotSettledWhenTheBoundIsHit) {
  Pr2Sim sim(pr2Model(), armParams(), {}, GraspState());
  const Eigen::Vector3d start = sim.tipInModelFrame();
  command(sim, 0.3);
  const SettleReport r = stepAndSettle(sim, 0.3);  // no wait after a fast move: the cloth swings
  EXPECT_TRUE(r.completed);
  EXPECT_EQ(r.steps, 300);
  EXPECT_FALSE(r.settled) << "settled " << r.residual_motion << " m after a 0.3 s move";
  EXPECT_GT(r.residual_motion, 10 * kSettled);
  EXPECT_GT((r.tip - start).norm(), 0.1) << "the tip moved with the arm";
  EXPECT_FALSE(sim.settled({2e-3, 2e-2}));
  EXPECT_EQ(settleMessage(r).rfind("not settled after 0.300000 s: the tip still moved ", 0), 0u) << settleMessage(r);
  // the same bound with a looser tolerance counts as settled only if the motion is within it
  Pr2Sim again(pr2Model(), armParams(), {}, GraspState());
  command(again, 0.3);
  SettleOptions loose;
  loose.tolerance = 10.0;
  EXPECT_TRUE(stepAndSettle(again, 0.3, {}, loose).settled);
}

TEST(Settle, TheCallerCanStopIt) {
  Pr2Sim sim(pr2Model(), armParams(), {}, GraspState());
  command(sim, 1.0);
  int calls = 0;
  const SettleReport r = stepAndSettle(sim, 2.0, [&] { return ++calls < 10; });
  EXPECT_FALSE(r.completed);
  EXPECT_FALSE(r.settled);
  EXPECT_EQ(r.steps, 10);
  EXPECT_EQ(settleMessage(r).rfind("stopped after", 0), 0u) << settleMessage(r);
  EXPECT_NEAR(sim.time(), 0.01, 1e-12);
  EXPECT_THROW(stepAndSettle(sim, -1.0), std::invalid_argument);
  EXPECT_THROW(stepAndSettle(sim, NAN), std::invalid_argument);
  const SettleReport none = stepAndSettle(sim, 0.0);
  EXPECT_EQ(none.steps, 0);
  EXPECT_DOUBLE_EQ(none.residual_motion, 0.0);
}

// The node's situation: a run loop steps the simulation under a mutex in its own thread, the
// service thread pushes and waits until the push is over.
class PushWait : public ::testing::Test {
 protected:
  void SetUp() override {
    sim_ = std::make_unique<Pr2Sim>(pr2Model(), armParams(), DusterParams(), GraspState());
    for (int i = 0; i < 500; ++i) sim_->step();  // the cloth hangs
    loop_ = std::thread([this] {
      while (!stop_) {
        {
          std::lock_guard<std::mutex> lock(mutex_);
          if (!paused_) sim_->step();
        }
        std::this_thread::sleep_for(std::chrono::microseconds(200));  // a few times real time
      }
    });
  }
  void TearDown() override {
    stop_ = true;
    loop_.join();
  }
  // Pushes (down at the stick end, as the demo's push) and returns the simulated time it began.
  double push(double duration) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::string why;
    EXPECT_TRUE(sim_->push({0, 0, -8.0}, duration, why)) << why;
    return sim_->time();
  }
  bool over() const { return pushOver(*sim_, paused_); }

  std::unique_ptr<Pr2Sim> sim_;
  std::mutex mutex_;
  bool paused_ = false;  // guarded by mutex_
  std::atomic<bool> stop_{false};
  std::thread loop_;
};

TEST_F(PushWait, EndsWhenThePushIsOver) {
  const double t0 = push(0.2);
  const auto wall0 = std::chrono::steady_clock::now();
  const WaitOutcome w = waitUntil(
      mutex_, [this] { return over(); }, pushWaitTimeout(0.2, 1.0));
  EXPECT_EQ(w, WaitOutcome::kDone);
  std::lock_guard<std::mutex> lock(mutex_);
  EXPECT_FALSE(sim_->duster().pushing());
  // not before the push's simulated duration, and within a few steps of its end
  EXPECT_GE(sim_->time() - t0, 0.2 - 1e-9);
  EXPECT_LT(sim_->time() - t0, 0.2 + 0.1);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count(), 5.0);
}

TEST_F(PushWait, APausedSimulationTimesOut) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    paused_ = true;
  }
  const double t0 = push(0.2);
  const auto wall0 = std::chrono::steady_clock::now();
  EXPECT_EQ(waitUntil(
                mutex_, [this] { return over(); }, 0.3),
            WaitOutcome::kTimedOut);
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  EXPECT_GE(waited, 0.3);
  EXPECT_LT(waited, 2.0);
  std::lock_guard<std::mutex> lock(mutex_);
  EXPECT_TRUE(sim_->duster().pushing());
  EXPECT_DOUBLE_EQ(sim_->time(), t0);
  // a push that has ended with the simulation paused is not over yet either (the node answers
  // once the simulation runs again)
  const Pr2Sim idle(pr2Model(), armParams(), {}, GraspState());
  EXPECT_TRUE(pushOver(idle, false));
  EXPECT_FALSE(pushOver(idle, true));
}

TEST_F(PushWait, TheCallerCanStopIt) {
  push(5.0);
  int checks = 0;
  const auto wall0 = std::chrono::steady_clock::now();
  EXPECT_EQ(waitUntil(
                mutex_, [this] { return over(); }, 10.0, [&] { return ++checks < 3; }),
            WaitOutcome::kStopped);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count(), 1.0);
  EXPECT_DOUBLE_EQ(pushWaitTimeout(0.3, 1.0), 5.3);
  EXPECT_DOUBLE_EQ(pushWaitTimeout(0.3, 0.0), 8.0) << "as fast as possible: as if at 0.1x";
}
