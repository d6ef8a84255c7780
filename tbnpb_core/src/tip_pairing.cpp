#include "tbnpb_core/tip_pairing.h"

#include <algorithm>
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

JointWrap::JointWrap(const std::vector<bool>& continuous, const VectorD& centre)
    : continuous_(continuous), centre_(centre) {
  if (centre.size() != static_cast<Eigen::Index>(continuous.size())) {
    throw std::invalid_argument("joint wrap: " + std::to_string(centre.size()) + " centres for " +
                                std::to_string(continuous.size()) + " joints");
  }
  for (size_t j = 0; j < continuous.size(); ++j) {
    if (continuous[j] && !std::isfinite(centre[static_cast<Eigen::Index>(j)])) {
      throw std::invalid_argument("joint wrap: the centre of continuous joint " + std::to_string(j) + " is not finite");
    }
  }
}

JointWrap JointWrap::fromNames(const std::vector<std::string>& names, const std::vector<std::string>& continuous_names,
                               const VectorD& input_mean) {
  if (input_mean.size() < static_cast<Eigen::Index>(names.size())) {
    throw std::invalid_argument("joint wrap: " + std::to_string(input_mean.size()) + " mean values for " +
                                std::to_string(names.size()) + " joints");
  }
  std::vector<bool> continuous(names.size(), false);
  for (size_t j = 0; j < names.size(); ++j) {
    for (const auto& c : continuous_names) continuous[j] = continuous[j] || c == names[j];
  }
  return JointWrap(continuous, input_mean.head(static_cast<Eigen::Index>(names.size())));
}

double JointWrap::wrapTo(double angle, double centre) {
  if (!std::isfinite(angle)) return angle;
  const double two_pi = 2 * M_PI;
  double d = std::fmod(angle - centre + M_PI, two_pi);
  if (d < 0) d += two_pi;
  // (fmod's rounding can land on 2 pi itself)
  if (d >= two_pi) d -= two_pi;
  return centre - M_PI + d;
}

double JointWrap::shortestDifference(double a, double b) { return wrapTo(a - b, 0.0); }

void JointWrap::checkSize(const VectorD& u) const {
  if (u.size() != size()) {
    throw std::invalid_argument("joint wrap: " + std::to_string(u.size()) + " positions for " + std::to_string(size()) +
                                " joints");
  }
}

VectorD JointWrap::wrap(const VectorD& u) const {
  if (empty()) return u;
  checkSize(u);
  VectorD w = u;
  for (int j = 0; j < size(); ++j)
    if (continuous_[static_cast<size_t>(j)]) w[j] = wrapTo(u[j], centre_[j]);
  return w;
}

VectorD JointWrap::difference(const VectorD& a, const VectorD& b) const {
  if (a.size() != b.size()) throw std::invalid_argument("joint wrap: the two postures differ in size");
  if (empty()) return a - b;
  checkSize(a);
  VectorD d = a - b;
  for (int j = 0; j < size(); ++j)
    if (continuous_[static_cast<size_t>(j)]) d[j] = shortestDifference(a[j], b[j]);
  return d;
}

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

void TipPairing::setRestWindow(double window, double tolerance, const JointWrap& wrap) {
  if (!(std::isfinite(window) && window >= 0)) throw std::invalid_argument("the rest window must be >= 0 s");
  if (!(std::isfinite(tolerance) && tolerance > 0)) throw std::invalid_argument("the rest tolerance must be > 0 rad");
  rest_window_ = window;
  rest_tolerance_ = tolerance;
  rest_wrap_ = wrap;
}

double TipPairing::motionOver(double stamp, const VectorD& u) const {
  const double start = stamp - rest_window_;
  const Timed* before = nullptr;  // the newest command at or before the window's start
  double largest = 0;
  for (const Timed& c : commands_) {
    if (c.stamp > stamp) continue;
    if (c.u.size() != u.size()) return -1;
    if (c.stamp <= start) {
      if (!before || c.stamp >= before->stamp) before = &c;
      continue;
    }
    largest = std::max(largest, jointDifference(c.u, u));
  }
  return before ? std::max(largest, jointDifference(before->u, u)) : -1;
}

double TipPairing::jointDifference(const VectorD& a, const VectorD& b) const {
  const bool wrapped = !rest_wrap_.empty() && rest_wrap_.size() == a.size();
  return (wrapped ? rest_wrap_.difference(a, b) : VectorD(a - b)).cwiseAbs().maxCoeff();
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
  if (rest_window_ > 0) {
    const double moved = motionOver(stamp, best->u);
    if (moved < 0 || moved > rest_tolerance_) {
      r.refusal = Refusal::kMoving;
      r.why =
          moved < 0
              ? format("not known to be at rest: no command %.3f s before its stamp %.3f", rest_window_, stamp)
              : format("seen with the arm moving: %.4f rad within the rest window before its stamp %.3f", moved, stamp);
      return r;
    }
  }
  r.u = best->u;
  r.dt = stamp - best->stamp;
  return r;
}

}  // namespace tbnpb
