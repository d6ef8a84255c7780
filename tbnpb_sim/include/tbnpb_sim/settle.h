// The two waits of the simulators' services, without ROS (SimNode runs them for pr2_sim and
// musashi_sim, over the simulators' one API, simulation.h):
//  - stepAndSettle: ~move_and_settle's synchronous run. The caller has commanded the move; the
//    simulation is stepped for the move and the wait after it (the bound: move_time +
//    settle_time of simulated time, in whole steps), and the report says where the tip came to
//    rest, how far it still moved over the last `window` and whether that is within `tolerance`.
//  - waitUntil: the wait after a push (~apply_disturbance). The service thread waits on the wall
//    clock while the node's run loop steps the simulation, until the push is over (pushOver: the
//    force no longer applied and the simulation running), the time-out passes or the caller stops.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include "tbnpb_sim/simulation.h"

namespace tbnpb_sim {

struct SettleOptions {
  double window = 0.1;      // [s] the residual motion is the tip's displacement over the last window
  double tolerance = 1e-3;  // [m] settled: the tip moved at most this over the window
};

struct SettleReport {
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();  // at the end, in the simulator's model frame
  double residual_motion = 0;                     // [m] over the last window (or the whole run if shorter)
  double duration = 0;                            // [s] of simulated time stepped
  long steps = 0;
  bool completed = false;  // false: the caller stopped it before the bound
  bool settled = false;    // residual_motion <= tolerance
};

// Steps `sim` for `duration` seconds of simulated time, rounded to whole steps; after_step() runs
// after every step (publishing on the way) and stops the run when it returns false. Throws
// std::invalid_argument for a duration that is negative or not finite.
inline SettleReport stepAndSettle(Simulation& sim, double duration, const std::function<bool()>& after_step = {},
                                  const SettleOptions& options = {}) {
  if (!(std::isfinite(duration) && duration >= 0)) throw std::invalid_argument("the settle duration must be >= 0");
  const double dt = sim.dt();
  const long steps = std::lround(duration / dt);
  const long last = std::max(0L, steps - std::lround(options.window / dt));  // the window's first step
  SettleReport r;
  r.completed = true;
  Eigen::Vector3d before = sim.tipInModelFrame();
  for (long k = 0; k < steps; ++k) {
    if (k == last) before = sim.tipInModelFrame();
    sim.step();
    ++r.steps;
    if (after_step && !after_step()) {
      r.completed = r.steps == steps;
      break;
    }
  }
  r.duration = static_cast<double>(r.steps) * dt;
  r.tip = sim.tipInModelFrame();
  r.residual_motion = (r.tip - before).norm();
  r.settled = r.completed && r.residual_motion <= options.tolerance;
  return r;
}

// The service's message for a report: "settled after 5.000000 s", or why not.
inline std::string settleMessage(const SettleReport& r, const SettleOptions& options = {}) {
  char buf[160];
  if (!r.completed) {
    std::snprintf(buf, sizeof(buf), "stopped after %f s of the move (shutting down)", r.duration);
  } else if (!r.settled) {
    std::snprintf(buf, sizeof(buf), "not settled after %f s: the tip still moved %.1f mm in the last %.2f s",
                  r.duration, 1e3 * r.residual_motion, options.window);
  } else {
    std::snprintf(buf, sizeof(buf), "settled after %f s", r.duration);
  }
  return buf;
}

// What the push wait waits for: the push's force no longer applied and the simulation not paused
// (a paused simulation would never end the push).
inline bool pushOver(const Simulation& sim, bool paused) { return !sim.pushing() && !paused; }

// The wall-clock time-out of the push wait [s]: the push's simulated duration at the real-time
// factor (as if at 0.1x when faster: 0 = as fast as possible), and 5 s more.
inline double pushWaitTimeout(double push_duration, double real_time_factor) {
  return push_duration / std::max(real_time_factor, 0.1) + 5.0;
}

enum class WaitOutcome { kDone, kTimedOut, kStopped };

// Checks done() under `mutex` every `poll` seconds of wall time until it holds (kDone), `timeout`
// seconds have passed (kTimedOut) or keep_going() returns false (kStopped). The mutex is free
// between checks, so that the thread stepping the simulation can make progress.
inline WaitOutcome waitUntil(std::mutex& mutex, const std::function<bool()>& done, double timeout,
                             const std::function<bool()>& keep_going = {}, double poll = 0.01) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout));
  while (true) {
    if (keep_going && !keep_going()) return WaitOutcome::kStopped;
    if (Clock::now() >= deadline) return WaitOutcome::kTimedOut;
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (done()) return WaitOutcome::kDone;
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(poll));
  }
}

}  // namespace tbnpb_sim
