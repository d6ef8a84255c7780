#include "tbnpb_common/lock_step_gate.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace tbnpb_common {

namespace {
// stamps travel as ros::Time (nanoseconds): equal within this
constexpr double kStampEps = 1e-7;
}  // namespace

LockStepGate::LockStepGate(double timeout) : timeout_(timeout) {
  if (!(timeout > 0 && std::isfinite(timeout))) throw std::invalid_argument("lock-step timeout must be > 0 s");
}

void LockStepGate::ack(const std::string& node, const std::string& input, double stamp,
                       const std::vector<std::string>& passed_on) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    nodes_[input][node] = Node{stamp, true};
    unconsumed_.erase(input);
    const auto o = origin_.find(input);
    const std::string& root = o == origin_.end() ? input : o->second;
    for (const auto& p : passed_on) {
      origin_[p] = root;
      pending_[root].emplace_back(p, stamp);
    }
  }
  cv_.notify_all();
}

void LockStepGate::published(const std::string& input, double stamp) {
  std::lock_guard<std::mutex> lock(mutex_);
  // what was passed on from this very message is kept: its acknowledgement can overtake this call
  // (the node answered before the simulator came back from sending it)
  std::vector<std::pair<std::string, double>> pending = {{input, stamp}};
  for (const auto& p : pending_[input]) {
    if (p.first != input && p.second >= stamp - kStampEps) pending.push_back(p);
  }
  pending_[input] = std::move(pending);
}

std::vector<std::string> LockStepGate::behindLocked(const std::string& input, bool give_up) {
  std::vector<std::string> out;
  const auto p = pending_.find(input);
  if (p == pending_.end()) return out;
  for (const auto& need : p->second) {
    const auto n = nodes_.find(need.first);
    if (n == nodes_.end()) {
      // passed on to a node not heard from yet (or to nobody): its first acknowledgement is
      // waited for once, then the input counts as consumed by nobody
      if (need.first == input || unconsumed_.count(need.first)) continue;
      out.push_back("nobody yet (" + need.first + ")");
      if (give_up) unconsumed_.insert(need.first);
      continue;
    }
    for (auto& kv : n->second) {
      if (!kv.second.active || kv.second.acked >= need.second - kStampEps) continue;
      out.push_back(kv.first + " (" + need.first + ")");
      if (give_up) kv.second.active = false;  // until it acknowledges again
    }
  }
  return out;
}

std::vector<std::string> LockStepGate::behind(const std::string& input) {
  std::lock_guard<std::mutex> lock(mutex_);
  return behindLocked(input, false);
}

std::vector<std::string> LockStepGate::wait(const std::string& input) {
  std::unique_lock<std::mutex> lock(mutex_);
  const Clock::time_point deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_));
  while (!behindLocked(input, false).empty()) {
    if (cv_.wait_until(lock, deadline) == std::cv_status::timeout) return behindLocked(input, true);
  }
  return {};
}

void LockStepGate::reset() {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& in : nodes_) {
    for (auto& kv : in.second) kv.second.acked = -std::numeric_limits<double>::infinity();
  }
  pending_.clear();
  unconsumed_.clear();
}

std::vector<std::string> LockStepGate::nodes(const std::string& input) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> out;
  const auto n = nodes_.find(input);
  if (n == nodes_.end()) return out;
  for (const auto& kv : n->second) {
    if (kv.second.active) out.push_back(kv.first);
  }
  return out;
}

}  // namespace tbnpb_common
