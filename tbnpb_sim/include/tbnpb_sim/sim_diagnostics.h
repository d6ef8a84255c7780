// What the simulator nodes' /diagnostics share: the "simulation" status of the physical
// simulators (pr2_sim, musashi_sim), each of which states only its own warning and values.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>

#include "tbnpb_common/input_stats.h"
#include "tbnpb_common/wall_diagnostics.h"

namespace tbnpb_sim {

// The physical simulators' "simulation" status: simulated time and the real-time factor reached
// over each report's window of wall time, whether paused, refused service calls by service,
// moves that did not settle, push waits timed out. Counted from any thread without the
// simulation's lock (a synchronous move holds it for seconds); reported from the diagnostics'
// thread only.
class SimulationStats {
 public:
  using Clock = std::chrono::steady_clock;
  using Status = diagnostic_updater::DiagnosticStatusWrapper;
  // A node's own warning, checked after the refused calls and the push time-outs: true when it
  // set the summary.
  using Warning = std::function<bool(Status&)>;
  // A node's own key-values (after "paused"), with the report's window [s, wall].
  using Values = std::function<void(Status&, double wall)>;

  // The first report's window starts now.
  void start() { last_ = Clock::now(); }

  void setTime(double t) { sim_seconds_ = t; }  // [s] simulated
  void setPaused(bool paused) { paused_ = paused; }
  bool paused() const { return paused_.load(); }
  void moveNotSettled() { ++not_settled_; }
  void pushTimedOut() { ++push_timeouts_; }
  // A service call answered with success false.
  void refuseCall(const char* service, const std::string& why) {
    calls_.received();
    calls_.refused(service, why);
  }

  // A call of one of the simulator's services by the node `caller` (its ROS name), answered or
  // not: reported per caller, so a test can see that no node of the stack used the simulator.
  void called(const std::string& service, const std::string& caller) {
    std::lock_guard<std::mutex> lock(callers_mutex_);
    ++callers_[caller][service];
  }

  void report(Status& stat, double real_time_factor, const Warning& warning, const Values& values) {
    const tbnpb_common::InputStats::Window calls = calls_.window();
    const Clock::time_point now = Clock::now();
    const double wall = std::max(1e-3, std::chrono::duration<double>(now - last_).count());
    const double t = sim_seconds_.load();
    const double factor = (t - last_sim_) / wall;
    const uint64_t unsettled = not_settled_.load(), push_timeouts = push_timeouts_.load();
    const bool paused = paused_.load();
    using diagnostic_msgs::DiagnosticStatus;
    if (calls.refused > 0) {
      stat.summaryf(DiagnosticStatus::WARN, "%llu service calls since the last report refused (last: %s)",
                    static_cast<unsigned long long>(calls.refused), calls.last_refusal.c_str());
    } else if (push_timeouts > last_push_timeouts_) {
      stat.summary(DiagnosticStatus::WARN, "a push was not over within its wall-clock time-out");
    } else if (!(warning && warning(stat))) {
      if (paused) {
        stat.summaryf(DiagnosticStatus::OK, "paused at %.3f s of simulated time", t);
      } else {
        stat.summaryf(DiagnosticStatus::OK, "running at %.2fx real time", factor);
      }
    }
    stat.add("simulated time [s]", t);
    stat.add("real-time factor", factor);
    stat.add("~real_time_factor", real_time_factor);
    stat.add("paused", paused);
    if (values) values(stat, wall);
    stat.add("moves not settled", unsettled);
    stat.add("push waits timed out", push_timeouts);
    calls_.add(stat, calls);
    {
      // "service calls by /test_operator": "set_grasp_state 2, apply_disturbance 1"
      std::lock_guard<std::mutex> lock(callers_mutex_);
      for (const auto& [caller, services] : callers_) {
        std::string counts;
        for (const auto& [service, n] : services) {
          counts += (counts.empty() ? "" : ", ") + service + " " + std::to_string(n);
        }
        stat.add("service calls by " + caller, counts);
      }
    }
    last_ = now;
    last_sim_ = t;
    last_push_timeouts_ = push_timeouts;
  }

 private:
  tbnpb_common::InputStats calls_{"service call", {"set_grasp_state", "apply_disturbance", "move_and_settle", "step"}};
  std::atomic<uint64_t> not_settled_{0}, push_timeouts_{0};
  std::atomic<double> sim_seconds_{0};  // the simulation's time, readable without its lock
  std::atomic<bool> paused_{false};
  std::mutex callers_mutex_;
  std::map<std::string, std::map<std::string, uint64_t>> callers_;  // caller -> service -> calls
  // at the last report (the diagnostics' thread only)
  Clock::time_point last_ = Clock::now();
  double last_sim_ = 0;
  uint64_t last_push_timeouts_ = 0;
};

}  // namespace tbnpb_sim
