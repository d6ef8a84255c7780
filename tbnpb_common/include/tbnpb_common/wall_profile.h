// Where a loop's wall time goes: named parts, each the wall seconds spent in it and how often it
// ran, summed since the start (cumulative, so that a reader takes the difference of two reports
// over any stretch of a run: launch_scripts' lock_step_profile does). The simulator node times its
// loop with it (physics, each part's publishing, each lock-step wait, pacing) and reports the sums
// on /diagnostics. Header only, the STL alone; thread-safe.
//
//   tbnpb_common::WallProfile profile({"physics", "publish cloud", "wait cloud"});
//   { tbnpb_common::WallProfile::Section s(profile, 0); sim.step(); }
//   for (const auto& part : profile.totals()) ...  // name, seconds, count
#ifndef TBNPB_COMMON_WALL_PROFILE_H
#define TBNPB_COMMON_WALL_PROFILE_H

#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace tbnpb_common {

class WallProfile {
 public:
  using Clock = std::chrono::steady_clock;

  struct Part {
    std::string name;
    double seconds = 0;  // [s, wall] spent in it since the start
    uint64_t count = 0;  // times it ran
  };

  explicit WallProfile(const std::vector<std::string>& names) {
    for (const auto& n : names) parts_.push_back(Part{n, 0.0, 0});
  }

  // Adds `seconds` of wall time to part `index` (one run of it).
  void add(size_t index, double seconds) {
    std::lock_guard<std::mutex> lock(mutex_);
    Part& p = parts_.at(index);
    p.seconds += seconds;
    ++p.count;
  }

  // The sums so far, in the order of the names.
  std::vector<Part> totals() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return parts_;
  }

  // Times its own life into part `index`.
  class Section {
   public:
    Section(WallProfile& profile, size_t index) : profile_(profile), index_(index), start_(Clock::now()) {}
    ~Section() { profile_.add(index_, std::chrono::duration<double>(Clock::now() - start_).count()); }
    Section(const Section&) = delete;
    Section& operator=(const Section&) = delete;

   private:
    WallProfile& profile_;
    size_t index_;
    Clock::time_point start_;
  };

 private:
  mutable std::mutex mutex_;
  std::vector<Part> parts_;
};

}  // namespace tbnpb_common

#endif  // TBNPB_COMMON_WALL_PROFILE_H
