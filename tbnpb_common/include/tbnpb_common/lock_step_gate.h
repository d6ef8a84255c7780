// Lock-step simulation, the simulator's side (ROS-free): simulated time advances only as fast as
// the graph consumes what it is given. The simulator asks wait(input) before it publishes the
// next message of an input ("joint_states", "cloud") and tells published() after; the graph's
// nodes acknowledge each message they processed (tbnpb_common/lock_step.h), and what they passed on
// (the detector's tip, acknowledged by the learning node). A node is waited for from its first
// acknowledgement on; one that stays silent for `timeout` wall seconds is given up until it
// acknowledges again, so a dead or restarted node delays the simulation once, never freezes it.
// An input passed on that no node has acknowledged yet is waited for once, up to `timeout`, for
// its first acknowledgement (the node that takes it may be on its way); if none comes it is
// taken for an input nobody consumes, until a node acknowledges it. A node announces itself
// without a message to acknowledge by acknowledging stamp 0 (which never satisfies a wait).
#pragma once

#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace tbnpb_common {

class LockStepGate {
 public:
  using Clock = std::chrono::steady_clock;

  explicit LockStepGate(double timeout);  // [s] of wall time to wait for a node, > 0

  // `node` has processed `input` stamped `stamp` [s] and gave others `passed_on` with the same stamp.
  void ack(const std::string& node, const std::string& input, double stamp,
           const std::vector<std::string>& passed_on = {});
  // The simulator published `input` stamped `stamp`.
  void published(const std::string& input, double stamp);
  // Blocks until the next message of `input` may go out: every node that acknowledges `input`
  // (or what was passed on from its last message) has caught up with the last one. Returns the
  // nodes given up on after the timeout ("node (input)"), empty when all caught up.
  std::vector<std::string> wait(const std::string& input);
  // The same test without waiting: the nodes still behind.
  std::vector<std::string> behind(const std::string& input);
  // The simulation restarted at an earlier time: every node's acknowledgement is forgotten
  // (the nodes are still waited for) and nothing is pending.
  void reset();

  double timeout() const { return timeout_; }
  // The nodes waited for on `input` (given-up ones excluded).
  std::vector<std::string> nodes(const std::string& input) const;

 private:
  struct Node {
    double acked;
    bool active;
  };
  // The nodes behind on `input`; with give_up, they are no longer waited for.
  std::vector<std::string> behindLocked(const std::string& input, bool give_up);

  double timeout_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::map<std::string, std::map<std::string, Node>> nodes_;                    // input -> node -> state
  std::map<std::string, std::vector<std::pair<std::string, double>>> pending_;  // published input -> (input, stamp)
  std::map<std::string, std::string> origin_;                                   // passed-on input -> published input
  std::set<std::string> unconsumed_;  // passed-on inputs waited for once and acknowledged by nobody
};

}  // namespace tbnpb_common
