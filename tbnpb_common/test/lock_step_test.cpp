// The lock-step layer of tbnpb_common/lock_step.h without a master: the acknowledgements go to a
// recorder instead of /lock_step/ack.
#include <gtest/gtest.h>
#include <std_msgs/Header.h>

#include <chrono>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "tbnpb_common/lock_step.h"

namespace tbnpb_common {
namespace {

using std::chrono::milliseconds;

struct Ack {
  std::string input;
  double stamp;
  std::vector<std::string> passed_on;
  bool operator==(const Ack& o) const { return input == o.input && stamp == o.stamp && passed_on == o.passed_on; }
};

std::ostream& operator<<(std::ostream& os, const Ack& a) {
  os << a.input << "@" << a.stamp << " [";
  for (const auto& p : a.passed_on) os << p << " ";
  return os << "]";
}

class Recorder {
 public:
  LockStepAcker::Sink sink() {
    return [this](const tbnpb_msgs::LockStepAck& m) {
      std::lock_guard<std::mutex> lock(mutex_);
      EXPECT_EQ(m.node, "/test_node");
      acks_.push_back({m.input, m.stamp.toSec(), m.passed_on});
      processing_.push_back(m.processing);
    };
  }
  std::vector<Ack> acks() {
    std::lock_guard<std::mutex> lock(mutex_);
    return acks_;
  }
  std::vector<double> processing() {  // [s, wall] each acknowledgement's
    std::lock_guard<std::mutex> lock(mutex_);
    return processing_;
  }

 private:
  std::mutex mutex_;
  std::vector<Ack> acks_;
  std::vector<double> processing_;
};

// A message with a header, as the subscriptions deliver it.
struct Msg {
  std_msgs::Header header;
};
using MsgPtr = boost::shared_ptr<const Msg>;
MsgPtr msgAt(double t) {
  auto m = boost::make_shared<Msg>();
  m->header.stamp = ros::Time(t);
  return m;
}

// A goal stamped like ReachToolTip's (its target's stamp).
struct Goal {
  double sent = 0;
};
using GoalPtr = boost::shared_ptr<const Goal>;
ros::Time goalStamp(const Goal& g) { return g.sent > 0 ? ros::Time(g.sent) : ros::Time(); }

TEST(LockStep, AcknowledgesEachMessageWhenTheCallbackReturns) {
  Recorder rec;
  const LockStep ls(rec.sink(), "/test_node");
  int calls = 0;
  auto cb = ls.acknowledged<Msg>("cloud", [&](const MsgPtr& m) {
    ++calls;
    if (m->header.stamp.toSec() < 2.0) return;  // an early return: acknowledged, nothing passed on
    passedOn("tip");                            // what a PassOnPublisher does after publishing
    passedOn("tip");                            // once only
  });
  cb(msgAt(1.0));
  cb(msgAt(2.0));
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(rec.acks(), (std::vector<Ack>{{"cloud", 1.0, {}}, {"cloud", 2.0, {"tip"}}}));
  // outside a callback a publication is passed on by nobody
  passedOn("tip");
  EXPECT_EQ(rec.acks().size(), 2u);
  EXPECT_EQ(LockStepAcker::Scope::current(), nullptr);
}

// Each acknowledgement carries the wall time its input took (LockStepAck.processing): the
// callback's, and with a hand-off each message's own stretch, not the wait before it.
TEST(LockStep, AcknowledgementsCarryTheProcessingTime) {
  Recorder rec;
  const LockStep ls(rec.sink(), "/test_node");
  auto cb = ls.acknowledged<Msg>("cloud", [&](const MsgPtr&) { std::this_thread::sleep_for(milliseconds(30)); });
  cb(msgAt(1.0));
  ASSERT_EQ(rec.processing().size(), 1u);
  EXPECT_GE(rec.processing()[0], 0.030);
  EXPECT_LT(rec.processing()[0], 5.0);  // (a loaded machine's scheduling, far below a test's bound)
  HandOff states(ls.acker("joint_states"));
  using Clock = std::chrono::steady_clock;
  Clock::time_point pushed;
  std::thread feeder([&] {
    std::this_thread::sleep_for(milliseconds(100));  // the wait in take(): not the state's processing
    pushed = Clock::now();
    states.push(ros::Time(2.0));
  });
  {
    LockStepAcker goal = ls.acker("goal");
    LockStepAcker::Scope processing(goal, ros::Time(1.5));
    ros::Time at;
    ASSERT_TRUE(states.take(at, milliseconds(5000)));  // "goal" acknowledged before the wait
    std::this_thread::sleep_for(milliseconds(20));
  }  // joint_states at 2.0: its own 20 ms, from its taking on, not the 100 ms waited for it
  const double since_push = std::chrono::duration<double>(Clock::now() - pushed).count();
  feeder.join();
  const std::vector<Ack> acks = rec.acks();
  ASSERT_EQ(acks.size(), 3u);
  EXPECT_EQ(acks[1], (Ack{"goal", 1.5, {}}));
  EXPECT_LT(rec.processing()[1], 0.100) << "the goal was acknowledged before the wait";
  EXPECT_EQ(acks[2], (Ack{"joint_states", 2.0, {}}));
  EXPECT_GE(rec.processing()[2], 0.020);
  EXPECT_LE(rec.processing()[2], since_push) << "the wait before the message is not its processing";
}

TEST(LockStep, OffPassesStraightThrough) {
  const LockStep off;
  EXPECT_FALSE(off.enabled());
  EXPECT_FALSE(off.stands(ros::Time(1.0)));
  EXPECT_FALSE(off.acker("cloud").enabled());
  int calls = 0;
  auto cb = off.acknowledged<Msg>("cloud", [&](const MsgPtr&) {
    ++calls;
    EXPECT_EQ(LockStepAcker::Scope::current(), nullptr);
  });
  cb(msgAt(1.0));
  EXPECT_EQ(calls, 1);
  Recorder rec;
  const LockStep on(rec.sink(), "/test_node");
  EXPECT_TRUE(on.stands(ros::Time(1.0)));
  EXPECT_FALSE(on.stands(ros::Time()));  // an unstamped input: time does not stand for it
}

TEST(LockStep, NestedScopesRestoreTheOuterOne) {
  Recorder rec;
  const LockStep ls(rec.sink(), "/test_node");
  auto inner = ls.acknowledged<Msg>("inner", [&](const MsgPtr&) { passedOn("b"); });
  auto outer = ls.acknowledged<Msg>("outer", [&](const MsgPtr&) {
    inner(msgAt(2.0));
    passedOn("a");
  });
  outer(msgAt(1.0));
  EXPECT_EQ(rec.acks(), (std::vector<Ack>{{"inner", 2.0, {"b"}}, {"outer", 1.0, {"a"}}}));
}

TEST(LockStep, AGoalEndingWithoutMovingPassesOnItsResult) {
  Recorder rec;
  const LockStep ls(rec.sink(), "/test_node");
  auto execute = ls.goals<Goal>("/c/reach", goalStamp, [](const GoalPtr&) {});
  auto g = boost::make_shared<Goal>();
  g->sent = 3.0;
  execute(g);
  g->sent = 0;  // unstamped: takes no part
  execute(g);
  EXPECT_EQ(rec.acks(), (std::vector<Ack>{{"/c/reach/goal", 3.0, {"/c/reach/result"}}}));
}

// The controller's pattern: the command goes out with the goal, the joint states go to the
// waiting goal, the one that decides carries the result.
TEST(LockStep, AHandOffCarriesTheResultWithTheDecidingMessage) {
  Recorder rec;
  const LockStep ls(rec.sink(), "/test_node");
  HandOff arrivals(ls.acker("joint_states"));
  std::mutex m;
  bool awaiting = false;
  auto on_joint_state = ls.acknowledged<Msg>("joint_states", [&](const MsgPtr& msg) {
    std::lock_guard<std::mutex> lock(m);
    if (awaiting) arrivals.push(msg->header.stamp);
  });
  std::vector<double> tested;
  auto execute = ls.goals<Goal>("/c/reach", goalStamp, [&](const GoalPtr&) {
    {
      std::lock_guard<std::mutex> lock(m);
      awaiting = true;
    }
    passedOn("command");
    ros::Time at;
    while (arrivals.take(at, milliseconds(2000))) {
      tested.push_back(at.toSec());
      if (at.toSec() >= 5.0) break;  // arrived
    }
    std::lock_guard<std::mutex> lock(m);
    awaiting = false;
    arrivals.clear();
  });
  on_joint_state(msgAt(3.5));  // before the goal: acknowledged on return
  auto g = boost::make_shared<Goal>();
  g->sent = 4.0;
  std::thread server([&] { execute(g); });
  // the simulator's side: the next joint state only once the last was acknowledged
  auto wait_for_acks = [&](size_t n) {
    for (int i = 0; i < 400 && rec.acks().size() < n; ++i) std::this_thread::sleep_for(milliseconds(5));
    return rec.acks().size();
  };
  ASSERT_EQ(wait_for_acks(2), 2u);  // the goal, with its command, before any joint state
  on_joint_state(msgAt(4.5));
  ASSERT_EQ(wait_for_acks(3), 3u);
  on_joint_state(msgAt(5.0));
  server.join();
  EXPECT_EQ(tested, (std::vector<double>{4.5, 5.0}));
  EXPECT_EQ(rec.acks(), (std::vector<Ack>{{"joint_states", 3.5, {}},
                                          {"/c/reach/goal", 4.0, {"command"}},
                                          {"joint_states", 4.5, {}},
                                          {"joint_states", 5.0, {"/c/reach/result"}}}));
  // after the goal: acknowledged on return again
  on_joint_state(msgAt(5.5));
  EXPECT_EQ(rec.acks().back(), (Ack{"joint_states", 5.5, {}}));
}

TEST(LockStep, AHandOffDecidedWithoutANewMessageGoesOnWithTheLastAgain) {
  Recorder rec;
  const LockStep ls(rec.sink(), "/test_node");
  HandOff arrivals(ls.acker("joint_states"));
  auto execute = ls.goals<Goal>("/c/reach", goalStamp, [&](const GoalPtr&) {
    ros::Time at;
    EXPECT_FALSE(arrivals.take(at, milliseconds(10)));  // none came (the simulator stands)
    arrivals.takeAgain(ros::Time(3.5));                 // preempted: with the last joint state
    arrivals.clear();
  });
  auto g = boost::make_shared<Goal>();
  g->sent = 4.0;
  execute(g);
  EXPECT_EQ(rec.acks(), (std::vector<Ack>{{"/c/reach/goal", 4.0, {}}, {"joint_states", 3.5, {"/c/reach/result"}}}));
}

TEST(LockStep, AHandOffOutsideAScopeAcknowledgesWhatItTookAtTheNextTake) {
  Recorder rec;
  const LockStep ls(rec.sink(), "/test_node");
  HandOff arrivals(ls.acker("joint_states"));
  arrivals.push(ros::Time(1.0));
  arrivals.push(ros::Time(2.0));
  arrivals.push(ros::Time(3.0));
  ros::Time at;
  ASSERT_TRUE(arrivals.take(at, milliseconds(10)));
  EXPECT_EQ(at.toSec(), 1.0);
  EXPECT_TRUE(rec.acks().empty());
  ASSERT_TRUE(arrivals.take(at, milliseconds(10)));
  EXPECT_EQ(rec.acks(), (std::vector<Ack>{{"joint_states", 1.0, {}}}));
  arrivals.clear();  // the one taken, then the one never taken
  EXPECT_EQ(rec.acks(),
            (std::vector<Ack>{{"joint_states", 1.0, {}}, {"joint_states", 2.0, {}}, {"joint_states", 3.0, {}}}));
}

TEST(LockStepAcker, TheOlderWayStillWorks) {
  Recorder rec;
  const LockStepAcker ack(rec.sink(), "joint_states", "/test_node");
  {
    LockStepAcker::Scope done(ack, ros::Time(1.0));
    done.passOn("estimated_tip");
  }
  {
    LockStepAcker::Scope done(ack, ros::Time(2.0));
    done.handOver();
  }
  ack.ack(ros::Time(2.0), {"grasping_state"});
  EXPECT_EQ(rec.acks(),
            (std::vector<Ack>{{"joint_states", 1.0, {"estimated_tip"}}, {"joint_states", 2.0, {"grasping_state"}}}));
  EXPECT_FALSE(LockStepAcker().enabled());
}

}  // namespace
}  // namespace tbnpb_common

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
