// Counts of what a node receives, uses and refuses (messages, service calls), for its
// /diagnostics (the simulators, the controller): totals, by reason, the rate and the age of the
// last one over each report's window of wall time (wall: simulated time stops when the simulator
// does, exactly when it matters).
// Thread-safe, and never taken under the simulation's own lock, which a synchronous move holds
// for seconds.
#pragma once

#include <diagnostic_updater/DiagnosticStatusWrapper.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace tbnpb_common {

class InputStats {
 public:
  using Clock = std::chrono::steady_clock;

  // What came in during one report's window, and the totals.
  struct Window {
    uint64_t received = 0, refused = 0;              // in the window
    uint64_t total_received = 0, total_refused = 0;  // since the start
    double rate = 0;                                 // [Hz] received in the window
    double age = -1;                                 // [s] since the last one; -1: none yet
    std::string last_refusal;                        // "reason: why" of the last refusal, ever
    // What used() counted (a node that tells which inputs it took; 0 and -1 otherwise):
    uint64_t used = 0, total_used = 0;  // in the window, since the start
    double used_rate = 0;               // [Hz] used in the window
    double used_age = -1;               // [s] since the last one used; -1: none yet
    // (for a node that reports them by keys of its own)
    double period = 0;                          // [s] the window's length (at least 1 ms): rate = received / period
    std::string last_why;                       // the why alone of the last refusal, ever
    std::map<std::string, uint64_t> by_reason;  // refusals since the start, by reason (every reason named)
  };

  // `noun`: what is counted ("arm command"); `reasons`: the refusal reasons, each reported from
  // the start (at 0), so that a reader sees a counter rise.
  InputStats(std::string noun, const std::vector<std::string>& reasons) : noun_(std::move(noun)) {
    for (const auto& r : reasons) by_reason_[r] = 0;
    window_start_ = Clock::now();
  }

  void received() {
    std::lock_guard<std::mutex> lock(mutex_);
    ++received_;
    last_ = Clock::now();
  }

  // A refusal (of something received() counted): by reason, with the sentence that went back.
  void refused(const std::string& reason, const std::string& why) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++refused_;
    ++by_reason_[reason];
    last_refusal_ = reason + ": " + why;
    last_why_ = why;
  }

  // One input received() counted was used (taken, not refused): for a node whose rate and age of
  // its inputs count only the ones it could use (Window's used, used_rate, used_age).
  void used() {
    std::lock_guard<std::mutex> lock(mutex_);
    ++used_;
    last_used_ = Clock::now();
  }

  // [s] since the last used() without closing the window; -1 when none yet.
  double usedAge() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return used_ > 0 ? seconds(Clock::now() - last_used_) : -1;
  }

  // Closes the window: what came since the last call.
  Window window() {
    std::lock_guard<std::mutex> lock(mutex_);
    const Clock::time_point now = Clock::now();
    Window w;
    w.received = received_ - reported_received_;
    w.refused = refused_ - reported_refused_;
    w.total_received = received_;
    w.total_refused = refused_;
    w.period = std::max(1e-3, seconds(now - window_start_));
    w.rate = static_cast<double>(w.received) / w.period;
    w.age = received_ > 0 ? seconds(now - last_) : -1;
    w.last_refusal = last_refusal_;
    w.used = used_ - reported_used_;
    w.total_used = used_;
    w.used_rate = static_cast<double>(w.used) / w.period;
    w.used_age = used_ > 0 ? seconds(now - last_used_) : -1;
    reported_used_ = used_;
    w.last_why = last_why_;
    w.by_reason = by_reason_;
    reported_received_ = received_;
    reported_refused_ = refused_;
    window_start_ = now;
    return w;
  }

  // The counters as key-values: received, rate, age, refused, "refused: <reason>", last refusal.
  void add(diagnostic_updater::DiagnosticStatusWrapper& stat, const Window& w) const {
    std::lock_guard<std::mutex> lock(mutex_);
    stat.add(noun_ + "s received", w.total_received);
    stat.add(noun_ + " rate [Hz]", w.rate);
    stat.add("age of the last " + noun_ + " [s]", w.age);
    stat.add(noun_ + "s refused", w.total_refused);
    for (const auto& kv : by_reason_) stat.add(noun_ + "s refused: " + kv.first, kv.second);
    stat.add("last refused " + noun_, w.last_refusal);
  }

  // The WARN summary of a window that refused any: "<n> of <m> <noun>s since the last report <verb>
  // (last: <reason>: <why>)"; true when it set it, false (nothing set) when the window refused none.
  bool summarizeRefusals(diagnostic_updater::DiagnosticStatusWrapper& stat, const Window& w,
                         const char* verb = "refused") const {
    if (w.refused == 0) return false;
    stat.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "%llu of %llu %ss since the last report %s (last: %s)",
                  static_cast<unsigned long long>(w.refused), static_cast<unsigned long long>(w.received),
                  noun_.c_str(), verb, w.last_refusal.c_str());
    return true;
  }

  const std::string& noun() const { return noun_; }

 private:
  static double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

  const std::string noun_;
  mutable std::mutex mutex_;
  uint64_t received_ = 0, refused_ = 0, reported_received_ = 0, reported_refused_ = 0;
  uint64_t used_ = 0, reported_used_ = 0;
  std::map<std::string, uint64_t> by_reason_;
  std::string last_refusal_, last_why_;
  Clock::time_point last_, window_start_, last_used_;
};

}  // namespace tbnpb_common
