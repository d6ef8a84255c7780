// Lock-step simulation, the graph's side: a node that consumes an input of the simulator
// acknowledges each message once it has processed it, naming what it passed on to others, so that
// simulated time does not run on while the node is behind (tbnpb_msgs/LockStepAck;
// tbnpb_common/lock_step_gate.h for the simulator's side). It publishes only while
// /tbnpb/lock_step is true when the node starts; otherwise every wrapper below passes straight through.
//
// The layer: the node constructs its subscriptions, publishers and action server through these
// wrappers, and its callbacks and actions read the same with and without lock step.
//
//   tbnpb_common::LockStep lock_step_(nh);                          // once, in the constructor
//   sub_ = lock_step_.subscribe(nh, "cloud_in", 1, "cloud", &Node::onCloud, this);
//   tip_pub_ = tbnpb_common::PassOnPublisher(nh.advertise<geometry_msgs::PointStamped>("tip", 1), "tip");
//
//   void Node::onCloud(const sensor_msgs::PointCloud2::ConstPtr& m) {
//     ...                          // any return: "cloud" at m's stamp is acknowledged when it returns,
//     tip_pub_.publish(tip);       // with "tip" passed on when this line ran
//   }
//
// - LockStep::subscribe: each message is acknowledged as the input named, at its header stamp,
//   when the callback returns, with what the callback published through a PassOnPublisher (the
//   callback runs in a LockStepAcker::Scope, this thread's current one).
// - PassOnPublisher: a publication in a thread's current Scope is passed on as its input
//   (the simulator then also waits for that input to be acknowledged by whoever takes it).
//   PassOnPublisher::plain() publishes without that (the controller's hold).
// - LockStep::goals: an action server's execute callback as the input "<action>/goal" at the
//   stamp the node reads from the goal (zero: the goal takes no part, nothing is acknowledged). The
//   result is passed on as "<action>/result" with the acknowledgement made when execute returns.
// - HandOff: a callback hands a message's processing to a thread that waits for it (the
//   controller's goal, waiting for the arm's arrival on each joint state):
//
//     void onJointState(...) { ...; if (awaiting_) arrivals_.push(m->header.stamp); }   // not acknowledged on return
//     // in execute:
//     send(command);                 // a PassOnPublisher: "command" passed on with the goal
//     while (arrivals_.take(at, 200ms)) { if (arrived(at)) break; }
//     // take(): what this thread was processing (the goal, with "command") is acknowledged now,
//     // and from then on the thread processes the joint state `at`; it is acknowledged at the next
//     // take(), or when execute returns, with the result passed on.
//
// - LockStep::stands(stamp): simulated time stands at `stamp` until the input stamped with it
//   is processed (lock step, a stamped input): a node's waits then run on the wall clock.
//
// LockStepAcker is the layer's building block, and the older way: a node acknowledges by hand
//   tbnpb_common::LockStepAcker ack_(nh, "joint_states");          // in the node's constructor
//   void onJointState(const sensor_msgs::JointState::ConstPtr& m) {
//     tbnpb_common::LockStepAcker::Scope done(ack_, m->header.stamp);  // acknowledges on every return
//     ... done.passOn("estimated_tip");
//   }
// More in tbnpb_common/README.md; the test: tbnpb_common/test/lock_step_test.cpp (no master).
#ifndef TBNPB_COMMON_LOCK_STEP_H
#define TBNPB_COMMON_LOCK_STEP_H

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <ros/ros.h>
#include <boost/function.hpp>
#include <boost/shared_ptr.hpp>

#include "tbnpb_msgs/LockStepAck.h"

namespace tbnpb_common {

class LockStepAcker {
 public:
  // Where acknowledgements go: /lock_step/ack, or a test's recorder.
  using Sink = std::function<void(const tbnpb_msgs::LockStepAck&)>;

  LockStepAcker() = default;
  // `node`: the name the simulator reports a late node by (a nodelet passes getName(); empty:
  // this process's node name).
  LockStepAcker(ros::NodeHandle nh, const std::string& input, const std::string& node = std::string()) {
    bool on = false;
    nh.param("/tbnpb/lock_step", on, false);
    if (!on) return;
    pub_ = nh.advertise<tbnpb_msgs::LockStepAck>("/lock_step/ack", 100);
    msg_.node = node.empty() ? ros::this_node::getName() : node;
    msg_.input = input;
  }
  // Acknowledges through `sink` (a LockStep's publisher; a test's); does nothing when it is empty.
  LockStepAcker(Sink sink, const std::string& input, const std::string& node) : sink_(std::move(sink)) {
    msg_.node = node;
    msg_.input = input;
  }

  bool enabled() const { return static_cast<bool>(pub_) || static_cast<bool>(sink_); }
  const std::string& input() const { return msg_.input; }

  // `processing` [s, wall]: how long the input took (LockStepAck.processing; 0: not measured).
  void ack(const ros::Time& stamp, std::vector<std::string> passed_on = {}, double processing = 0.0) const {
    if (!enabled()) return;
    tbnpb_msgs::LockStepAck m = msg_;
    m.stamp = stamp;
    m.passed_on = std::move(passed_on);
    m.processing = processing;
    if (sink_) {
      sink_(m);
    } else {
      pub_.publish(m);
    }
  }

  // Acknowledges `stamp` when it goes out of scope, on every path out of a callback; what the
  // callback passed on is added with passOn(); handOver() leaves the acknowledgement to someone
  // else (the end then acknowledges nothing). While it lives it is this thread's current scope
  // (current()), which PassOnPublisher and HandOff act on. Each acknowledgement carries the wall
  // time since the scope began standing for its input (the profile's processing time).
  class Scope {
   public:
    Scope(const LockStepAcker& acker, const ros::Time& stamp)
        : acker_(&acker), stamp_(stamp), start_(std::chrono::steady_clock::now()), outer_(current_) {
      current_ = this;
    }
    ~Scope() {
      if (!handed_over_) {
        passed_on_.insert(passed_on_.end(), at_end_.begin(), at_end_.end());
        acker_->ack(stamp_, std::move(passed_on_), elapsed());
      }
      current_ = outer_;
    }
    void passOn(const std::string& input) { passed_on_.push_back(input); }
    void handOver() { handed_over_ = true; }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

    // ---- for the layer's wrappers ----
    // The innermost Scope alive on this thread, or null.
    static Scope* current() { return current_; }
    // passOn() unless passed on already.
    void passOnOnce(const std::string& input) {
      if (std::find(passed_on_.begin(), passed_on_.end(), input) == passed_on_.end()) passed_on_.push_back(input);
    }
    // Passed on with the acknowledgement the scope's end makes, whatever input it stands for then
    // (an action's result), not with one finish() makes.
    void passOnAtEnd(const std::string& input) { at_end_.push_back(input); }
    // Acknowledges now, with what was passed on so far; the end then acknowledges nothing, unless
    // the scope goes on with another input (resume()).
    void finish() {
      if (!handed_over_) acker_->ack(stamp_, std::move(passed_on_), elapsed());
      passed_on_.clear();
      handed_over_ = true;
    }
    // What it stands for is acknowledged (finish()); from now on it stands for `acker`'s input at
    // `stamp` (which must outlive the scope).
    void resume(const LockStepAcker& acker, const ros::Time& stamp) {
      finish();
      acker_ = &acker;
      stamp_ = stamp;
      start_ = std::chrono::steady_clock::now();
      handed_over_ = false;
    }

   private:
    double elapsed() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

    const LockStepAcker* acker_;
    ros::Time stamp_;
    std::chrono::steady_clock::time_point start_;
    std::vector<std::string> passed_on_, at_end_;
    bool handed_over_ = false;
    Scope* outer_;
    static inline thread_local Scope* current_ = nullptr;
  };

 private:
  ros::Publisher pub_;
  Sink sink_;
  tbnpb_msgs::LockStepAck msg_;
};

// `input` is passed on by what this thread is processing (its current Scope), if anything.
inline void passedOn(const std::string& input) {
  if (LockStepAcker::Scope* s = LockStepAcker::Scope::current()) s->passOnOnce(input);
}

// A publisher whose every publication is passed on, as `input`, with the acknowledgement of what
// the publishing thread is processing (nothing outside a Scope, or outside lock step).
class PassOnPublisher {
 public:
  PassOnPublisher() = default;
  PassOnPublisher(ros::Publisher pub, std::string input) : pub_(std::move(pub)), input_(std::move(input)) {}

  template <class M>
  void publish(const M& m) const {
    pub_.publish(m);
    passedOn(input_);
  }
  uint32_t getNumSubscribers() const { return pub_.getNumSubscribers(); }
  // The same publisher without the passing on (what the simulator need not wait for).
  const ros::Publisher& plain() const { return pub_; }
  const std::string& input() const { return input_; }

 private:
  ros::Publisher pub_;
  std::string input_;
};

// A message's processing handed by its callback to a thread that waits for it. Only the stamps
// travel; the data is the node's own (the state the callback updated).
class HandOff {
 public:
  HandOff() = default;
  // `acker`: the input's (LockStep::acker), which acknowledges the messages handed off.
  explicit HandOff(LockStepAcker acker) : acker_(std::move(acker)) {}
  HandOff(const HandOff&) = delete;
  HandOff& operator=(const HandOff&) = delete;
  HandOff(HandOff&& o) noexcept : acker_(std::move(o.acker_)) {}
  HandOff& operator=(HandOff&& o) noexcept {
    acker_ = std::move(o.acker_);
    return *this;
  }

  // In the message's callback: its acknowledgement is left to take() (the callback's Scope
  // acknowledges nothing).
  void push(const ros::Time& stamp) {
    if (LockStepAcker::Scope* s = LockStepAcker::Scope::current()) s->handOver();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      queue_.push_back(stamp);
    }
    cv_.notify_all();
  }

  // In the waiting thread: acknowledges what it was processing (its current Scope: the goal with
  // what it passed on, or the message it took last), then waits up to `timeout` (wall time) for
  // the next message, which it processes from then on (acknowledged at the next take() or at its
  // Scope's end). False, with nothing taken, when none came.
  bool take(ros::Time& stamp, std::chrono::milliseconds timeout) {
    LockStepAcker::Scope* s = LockStepAcker::Scope::current();
    if (s) s->finish();
    std::unique_lock<std::mutex> lock(mutex_);
    if (!s && held_) {
      acker_.ack(*held_);
      held_.reset();
    }
    if (!cv_.wait_for(lock, timeout, [&] { return !queue_.empty(); })) return false;
    stamp = queue_.front();
    queue_.pop_front();
    if (s) {
      s->resume(acker_, stamp);
    } else {
      held_ = stamp;  // no Scope to go on in: acknowledged at the next take() or clear()
    }
    return true;
  }

  // The wait decided without a new message: the waiting thread goes on with the message at
  // `stamp` again (acknowledged again at its Scope's end, with what it passes on).
  void takeAgain(const ros::Time& stamp) {
    if (LockStepAcker::Scope* s = LockStepAcker::Scope::current()) s->resume(acker_, stamp);
  }

  // Acknowledges one taken outside a Scope, then the messages handed off and not taken.
  void clear() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (held_) acker_.ack(*held_);
    held_.reset();
    for (const ros::Time& t : queue_) acker_.ack(t);
    queue_.clear();
  }

 private:
  LockStepAcker acker_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<ros::Time> queue_;
  std::optional<ros::Time> held_;
};

// A node's (or nodelet's) lock step: whether it is on, and the wrappers that acknowledge for it.
class LockStep {
 public:
  LockStep() = default;  // off: the wrappers pass straight through
  // On when /tbnpb/lock_step is true. `node`: the name its acknowledgements carry (a nodelet's
  // getName(); empty: this process's node name).
  explicit LockStep(ros::NodeHandle nh, const std::string& node = std::string()) {
    if (!enabledIn(nh)) return;
    ros::Publisher pub = nh.advertise<tbnpb_msgs::LockStepAck>("/lock_step/ack", 100);
    sink_ = [pub](const tbnpb_msgs::LockStepAck& m) { pub.publish(m); };
    node_ = node.empty() ? ros::this_node::getName() : node;
  }
  // On, acknowledging through `sink` (tests, without a master).
  LockStep(LockStepAcker::Sink sink, std::string node) : sink_(std::move(sink)), node_(std::move(node)) {}

  // /tbnpb/lock_step, as the nodes read it when they start.
  static bool enabledIn(const ros::NodeHandle& nh) {
    bool on = false;
    nh.param("/tbnpb/lock_step", on, false);
    return on;
  }

  bool enabled() const { return static_cast<bool>(sink_); }
  // Simulated time stands at `stamp` until the input stamped with it has been processed: in lock
  // step, for a stamped input.
  bool stands(const ros::Time& stamp) const { return enabled() && !stamp.isZero(); }
  // The acknowledgements of `input` (one that does nothing when off).
  LockStepAcker acker(const std::string& input) const {
    return enabled() ? LockStepAcker(sink_, input, node_) : LockStepAcker();
  }

  // `callback` with each message acknowledged as `input` at its header stamp when it returns.
  template <class M>
  boost::function<void(const boost::shared_ptr<M const>&)> acknowledged(
      const std::string& input, boost::function<void(const boost::shared_ptr<M const>&)> callback) const {
    if (!enabled()) return callback;
    auto acker = std::make_shared<const LockStepAcker>(this->acker(input));
    return [acker, callback](const boost::shared_ptr<M const>& m) {
      LockStepAcker::Scope processed(*acker, m->header.stamp);
      callback(m);
    };
  }

  // nh.subscribe(topic, queue_size, callback, obj, hints), each message acknowledged as `input`.
  template <class M, class T>
  ros::Subscriber subscribe(ros::NodeHandle nh, const std::string& topic, uint32_t queue_size, const std::string& input,
                            void (T::*callback)(const boost::shared_ptr<M const>&), T* obj,
                            const ros::TransportHints& hints = ros::TransportHints()) const {
    boost::function<void(const boost::shared_ptr<M const>&)> f = [callback, obj](const boost::shared_ptr<M const>& m) {
      (obj->*callback)(m);
    };
    return nh.subscribe<M>(topic, queue_size, acknowledged<M>(input, f), ros::VoidConstPtr(), hints);
  }

  // An action server's execute callback, each goal stamped `stamp(goal)` (not zero) processed as
  // the input "<action>/goal" (`action`: the server's resolved name), its result passed on as
  // "<action>/result" with the acknowledgement made when `execute` returns.
  template <class Goal>
  boost::function<void(const boost::shared_ptr<const Goal>&)> goals(
      const std::string& action, std::function<ros::Time(const Goal&)> stamp,
      boost::function<void(const boost::shared_ptr<const Goal>&)> execute) const {
    if (!enabled()) return execute;
    auto acker = std::make_shared<const LockStepAcker>(this->acker(action + "/goal"));
    const std::string result = action + "/result";
    return [acker, result, stamp, execute](const boost::shared_ptr<const Goal>& goal) {
      const ros::Time t = stamp(*goal);
      if (t.isZero()) return execute(goal);
      LockStepAcker::Scope processing(*acker, t);
      processing.passOnAtEnd(result);
      execute(goal);
    };
  }

 private:
  LockStepAcker::Sink sink_;
  std::string node_;
};

}  // namespace tbnpb_common

#endif  // TBNPB_COMMON_LOCK_STEP_H
