#include "tbnpb_learning/tip_pairing.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace tbnpb {
namespace {

constexpr double kKeepFor = 10.0;      // [s] commands kept behind the newest
constexpr size_t kMaxCommands = 2000;  // and at most this many
constexpr double kNone = 1e9;          // no candidate

std::string format(const char* fmt, double a, double b) {
  char buf[160];
  std::snprintf(buf, sizeof(buf), fmt, a, b);
  return buf;
}

}  // namespace

CommandSource commandSourceFromName(const std::string& name) {
  if (name == "joint_states") return CommandSource::kJointStates;
  if (name == "command") return CommandSource::kCommand;
  throw std::invalid_argument("'~command_source' must be joint_states or command, not '" + name + "'");
}

const char* commandSourceName(CommandSource source) {
  return source == CommandSource::kJointStates ? "joint_states" : "command";
}

TipPairing::TipPairing(CommandSource source, double tolerance, double max_tip_age)
    : source_(source), tolerance_(tolerance), max_tip_age_(max_tip_age) {
  if (!(std::isfinite(tolerance) && tolerance > 0) || !(std::isfinite(max_tip_age) && max_tip_age > 0)) {
    throw std::invalid_argument("the pairing tolerance and the maximum tip age must be finite and > 0");
  }
}

void TipPairing::addCommand(double stamp, const VectorD& u) {
  commands_.push_back({stamp, u});
  while (commands_.size() > 2 && stamp - commands_.front().stamp > kKeepFor) commands_.pop_front();
  while (commands_.size() > kMaxCommands) commands_.pop_front();
  last_u_ = u;
  last_command_stamp_ = stamp;
}

void TipPairing::clear() {
  commands_.clear();
  last_u_ = VectorD();
  last_command_stamp_ = 0;
  last_tip_ = 0;
  has_tip_ = false;
}

TipPairing::Result TipPairing::pair(double stamp, double now) const {
  Result r;
  if (has_tip_ && stamp <= last_tip_) {
    r.refusal = Refusal::kNotNewer;
    r.why = format("stamped %.3f: not newer than the last (%.3f)", stamp, last_tip_);
    return r;
  }
  if (now - stamp > max_tip_age_) {
    r.refusal = Refusal::kStale;
    r.why = format("stale: %.2f s old (~max_tip_age %.2f s)", now - stamp, max_tip_age_);
    return r;
  }
  // Joint states: the nearest in time. Commands: the smallest tip - command time, over the
  // commands due at most the tolerance after the tip.
  const Timed* best = nullptr;
  double best_cost = kNone;
  for (const Timed& c : commands_) {
    const double dt = stamp - c.stamp;
    const double cost = source_ == CommandSource::kJointStates ? std::abs(dt) : (dt >= -tolerance_ ? dt : kNone);
    if (cost < best_cost) {
      best_cost = cost;
      best = &c;
    }
  }
  if (!best || (source_ == CommandSource::kJointStates && best_cost > tolerance_)) {
    r.refusal = Refusal::kUnpaired;
    if (commands_.empty()) {
      char buf[96];
      std::snprintf(buf, sizeof(buf), "no %s received yet (tip stamped %.3f)",
                    source_ == CommandSource::kJointStates ? "joint state" : "command", stamp);
      r.why = buf;
    } else {
      r.why = format("no command within %.3f s of its stamp %.3f", tolerance_, stamp);
    }
    return r;
  }
  r.u = best->u;
  r.dt = stamp - best->stamp;
  return r;
}

}  // namespace tbnpb
