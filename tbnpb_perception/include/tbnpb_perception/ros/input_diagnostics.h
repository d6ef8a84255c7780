// The diagnostics of a perception nodelet on /diagnostics (diagnostic_updater, hardware id = the nodelet's name,
// one status "<name>: input"): clouds received and their rate, outputs published and the age of the last one (the
// tip, for the nodelets that publish one), the clouds refused by reason, and clouds processed with nothing to
// publish (counted by tbnpb_common::InputStats, as every node's inputs are). Reported every ~diagnostic_period s (1.0)
// on a wall timer: ROS time stands still with a stopped simulator, exactly when an input going quiet must be reported.
//
// Levels: ERROR while the parameters are invalid (nothing is published until they are fixed); WARN when clouds
// were refused since the last report, when every cloud since then gave nothing to publish, or when the nodelet is
// subscribed but no cloud came for ~diagnostic_stale_after s (2.0, wall clock); OK otherwise (also while nobody
// listens and the lazy nodelet is not subscribed).
#pragma once

#include <cstdint>
#include <mutex>
#include <string>

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>
#include <tbnpb_common/input_stats.h>

namespace tbnpb_perception {

class InputDiagnostics {
 public:
  enum class Refusal {
    kBadFormat,      // no x, y, z (or rgb), sizes that do not add up, big-endian
    kEmptyCloud,     // no points at all
    kNoFinitePoint,  // every point NaN
    kNoTransform,    // no frame_id, an unknown frame, a stamp tf cannot reach
    kInvalidParameters,
  };
  static constexpr int kRefusals = 5;

  /// `output`: what the nodelet publishes ("tip" or "cloud"), for the status' texts.
  InputDiagnostics(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name, const std::string& output);

  void received();
  void refused(Refusal reason, const std::string& why);
  /// Processed, nothing to publish (nothing passed the filter, no cluster within the size limits).
  void nothingFound(const std::string& why);
  void published();
  void setSubscribed(bool subscribed);
  /// Empty: valid; otherwise why the parameters were rejected.
  void setInvalidParameters(const std::string& why);

  static const char* name(Refusal reason);

 private:
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);

  // The clouds (received, refused by reason) and the outputs (received: published) are counted
  // by the stack's one input counter; the rest under mutex_ (callbacks run on the manager's
  // threads, the report on the timer's).
  tbnpb_common::InputStats clouds_, outputs_;
  std::mutex mutex_;
  diagnostic_updater::Updater updater_;
  ros::WallTimer timer_;
  std::string output_;
  double stale_after_ = 2.0;
  bool subscribed_ = false;
  std::string invalid_, last_nothing_;
  uint64_t nothing_ = 0;
  ros::WallTime subscribed_at_;  // the wait for a cloud starts when the nodelet subscribes
};

}  // namespace tbnpb_perception
