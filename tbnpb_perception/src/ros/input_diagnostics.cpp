#include "tbnpb_perception/ros/input_diagnostics.h"

#include <algorithm>
#include <vector>

namespace tbnpb_perception {

namespace {

using diagnostic_msgs::DiagnosticStatus;

std::vector<std::string> refusalNames() {
  std::vector<std::string> names;
  for (int r = 0; r < InputDiagnostics::kRefusals; ++r) {
    names.emplace_back(InputDiagnostics::name(static_cast<InputDiagnostics::Refusal>(r)));
  }
  return names;
}

}  // namespace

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
    : clouds_("cloud", refusalNames()), outputs_(output, {}), updater_(nh, pnh, name), output_(output) {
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
  timer_ =
      pnh.createWallTimer(ros::WallDuration(period), [this](const ros::WallTimerEvent&) { updater_.force_update(); });
}

void InputDiagnostics::received() { clouds_.received(); }

void InputDiagnostics::refused(Refusal reason, const std::string& why) { clouds_.refused(name(reason), why); }

void InputDiagnostics::nothingFound(const std::string& why) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++nothing_;
  last_nothing_ = why;
}

void InputDiagnostics::published() { outputs_.received(); }

void InputDiagnostics::setSubscribed(bool subscribed) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (subscribed && !subscribed_) subscribed_at_ = ros::WallTime::now();  // the wait for a cloud starts now
  subscribed_ = subscribed;
}

void InputDiagnostics::setInvalidParameters(const std::string& why) {
  std::lock_guard<std::mutex> lock(mutex_);
  invalid_ = why;
}

void InputDiagnostics::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  const tbnpb_common::InputStats::Window in = clouds_.window(), out = outputs_.window();
  std::lock_guard<std::mutex> lock(mutex_);
  // the age of the last cloud, or of the subscription when that came later
  double input_age = in.age;
  if (!subscribed_at_.isZero()) {
    const double since = (ros::WallTime::now() - subscribed_at_).toSec();
    input_age = input_age < 0 ? since : std::min(input_age, since);
  }
  if (!invalid_.empty()) {
    stat.summaryf(DiagnosticStatus::ERROR, "invalid parameters (%s): nothing is published", invalid_.c_str());
  } else if (in.refused > 0) {
    stat.summaryf(DiagnosticStatus::WARN, "%llu of %llu clouds refused since the last report (last: %s)",
                  static_cast<unsigned long long>(in.refused), static_cast<unsigned long long>(in.received),
                  in.last_refusal.c_str());
  } else if (in.received > 0 && out.received == 0) {
    stat.summaryf(DiagnosticStatus::WARN, "no %s in the last %llu clouds (%s)", output_.c_str(),
                  static_cast<unsigned long long>(in.received), last_nothing_.c_str());
  } else if (subscribed_ && input_age > stale_after_) {
    stat.summaryf(DiagnosticStatus::WARN, "subscribed, but no cloud for %.1f s", input_age);
  } else if (!subscribed_) {
    stat.summary(DiagnosticStatus::OK, "idle: nobody subscribes to the output (lazy)");
  } else {
    stat.summaryf(DiagnosticStatus::OK, "clouds at %.1f Hz, a %s in %llu of %llu", in.rate, output_.c_str(),
                  static_cast<unsigned long long>(out.received), static_cast<unsigned long long>(in.received));
  }
  stat.add("subscribed", subscribed_);
  stat.add("clouds received", in.total_received);
  stat.add("input rate [Hz, wall clock]", in.rate);
  stat.add("age of the last cloud [s]", input_age);
  stat.add("published: " + output_, out.total_received);
  stat.add("output rate [Hz, wall clock]", out.rate);
  stat.add("age of the last " + output_ + " [s]", out.age);
  for (int r = 0; r < kRefusals; ++r) {
    stat.add(std::string("refused: ") + name(static_cast<Refusal>(r)), in.by_reason.at(name(static_cast<Refusal>(r))));
  }
  stat.add("last refusal", in.last_refusal);
  stat.add("nothing found", nothing_);
  stat.add("invalid parameters", invalid_);
}

}  // namespace tbnpb_perception
