#include "tbnpb_perception/ros/input_diagnostics.h"

#include <algorithm>
#include <numeric>

namespace tbnpb_perception {

namespace {

using diagnostic_msgs::DiagnosticStatus;

double age(const ros::WallTime& t, const ros::WallTime& now) { return t.isZero() ? -1.0 : (now - t).toSec(); }

}  // namespace

uint64_t InputDiagnostics::Counts::refusedTotal() const {
  return std::accumulate(refused.begin(), refused.end(), uint64_t{0});
}

const char* InputDiagnostics::name(Refusal reason) {
  switch (reason) {
    case Refusal::kBadFormat:
      return "bad format";
    case Refusal::kEmptyCloud:
      return "empty cloud";
    case Refusal::kNoFinitePoint:
      return "no finite point";
    case Refusal::kNoTransform:
      return "no transform";
    case Refusal::kInvalidParameters:
      return "invalid parameters";
  }
  return "?";
}

InputDiagnostics::InputDiagnostics(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name,
                                   const std::string& output)
    : updater_(nh, pnh, name), output_(output) {
  pnh.param("diagnostic_stale_after", stale_after_, 2.0);
  double period = updater_.getPeriod();
  if (!(period > 0) || !(stale_after_ > 0)) {
    ROS_ERROR_NAMED(name, "%s: ~diagnostic_period and ~diagnostic_stale_after must be > 0 (got %g, %g); using 1, 2",
                    name.c_str(), period, stale_after_);
    period = 1.0;
    stale_after_ = 2.0;
  }
  updater_.setHardwareID(name);
  updater_.add("input", this, &InputDiagnostics::diagnose);
  last_report_ = ros::WallTime::now();
  timer_ =
      pnh.createWallTimer(ros::WallDuration(period), [this](const ros::WallTimerEvent&) { updater_.force_update(); });
}

void InputDiagnostics::received() {
  std::lock_guard<std::mutex> lock(mutex_);
  ++counts_.received;
  last_received_ = ros::WallTime::now();
}

void InputDiagnostics::refused(Refusal reason, const std::string& why) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++counts_.refused[static_cast<size_t>(reason)];
  last_refusal_ = std::string(name(reason)) + ": " + why;
}

void InputDiagnostics::nothingFound(const std::string& why) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++counts_.nothing;
  last_nothing_ = why;
}

void InputDiagnostics::published() {
  std::lock_guard<std::mutex> lock(mutex_);
  ++counts_.published;
  last_published_ = ros::WallTime::now();
}

void InputDiagnostics::setSubscribed(bool subscribed) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (subscribed && !subscribed_) last_received_ = ros::WallTime::now();  // the wait for a cloud starts now
  subscribed_ = subscribed;
}

void InputDiagnostics::setInvalidParameters(const std::string& why) {
  std::lock_guard<std::mutex> lock(mutex_);
  invalid_ = why;
}

void InputDiagnostics::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  std::lock_guard<std::mutex> lock(mutex_);
  const ros::WallTime now = ros::WallTime::now();
  const double period = std::max(1e-3, (now - last_report_).toSec());
  const uint64_t received = counts_.received - reported_.received;
  const uint64_t published = counts_.published - reported_.published;
  const uint64_t refused = counts_.refusedTotal() - reported_.refusedTotal();
  const double input_age = age(last_received_, now);
  if (!invalid_.empty()) {
    stat.summaryf(DiagnosticStatus::ERROR, "invalid parameters (%s): nothing is published", invalid_.c_str());
  } else if (refused > 0) {
    stat.summaryf(DiagnosticStatus::WARN, "%llu of %llu clouds refused since the last report (last: %s)",
                  static_cast<unsigned long long>(refused), static_cast<unsigned long long>(received),
                  last_refusal_.c_str());
  } else if (received > 0 && published == 0) {
    stat.summaryf(DiagnosticStatus::WARN, "no %s in the last %llu clouds (%s)", output_.c_str(),
                  static_cast<unsigned long long>(received), last_nothing_.c_str());
  } else if (subscribed_ && input_age > stale_after_) {
    stat.summaryf(DiagnosticStatus::WARN, "subscribed, but no cloud for %.1f s", input_age);
  } else if (!subscribed_) {
    stat.summary(DiagnosticStatus::OK, "idle: nobody subscribes to the output (lazy)");
  } else {
    stat.summaryf(DiagnosticStatus::OK, "clouds at %.1f Hz, a %s in %llu of %llu", received / period, output_.c_str(),
                  static_cast<unsigned long long>(published), static_cast<unsigned long long>(received));
  }
  stat.add("subscribed", subscribed_);
  stat.add("clouds received", counts_.received);
  stat.add("input rate [Hz, wall clock]", received / period);
  stat.add("age of the last cloud [s]", input_age);
  stat.add("published: " + output_, counts_.published);
  stat.add("output rate [Hz, wall clock]", published / period);
  stat.add("age of the last " + output_ + " [s]", age(last_published_, now));
  for (int r = 0; r < kRefusals; ++r) {
    stat.add(std::string("refused: ") + name(static_cast<Refusal>(r)), counts_.refused[static_cast<size_t>(r)]);
  }
  stat.add("last refusal", last_refusal_);
  stat.add("nothing found", counts_.nothing);
  stat.add("invalid parameters", invalid_);
  reported_ = counts_;
  last_report_ = now;
}

}  // namespace tbnpb_perception
