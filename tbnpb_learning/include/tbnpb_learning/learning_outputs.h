// What the learning node sends out: the grasping state (grasping_state, latched), the estimated
// tip (estimated_tool_tip, at most once per 1 / ~estimate_rate) with its rviz markers (markers),
// p in the state file (~state_path, and the ~save_state service) and, in mode W, the adapted
// model (~adapted_model_path). The caller of every method but saveState holds state.mutex.
#pragma once

#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <tbnpb_common/lock_step.h>

#include <string>

#include "tbnpb_learning/learning_options.h"
#include "tbnpb_learning/learning_state.h"

namespace tbnpb {

class LearningOutputs {
 public:
  // Advertises the topics and reads the state file (logging what it found).
  LearningOutputs(ros::NodeHandle nh, const LearningOptions& options, LearningState& state);

  // p as the state file had it at the start, or null when there was none to resume from.
  const VectorD* resumed() const { return resumed_ ? &resumed_p_ : nullptr; }

  // Stamped `stamp` (a tip's, that it follows from), or now when zero.
  void publishState(const ros::Time& stamp = ros::Time());
  // The estimate h(u, p) of the tip for a command u of time `stamp`, unless one went out less than
  // 1 / ~estimate_rate before `now`; true when it went out.
  bool publishEstimate(const ros::Time& stamp, const VectorD& u, const ros::Time& now);
  // Writes p to the state file (if any); false (saveError() says why) when the write failed.
  bool persist();
  // In mode W the updater changes the weights: the model with them goes to ~adapted_model_path
  // (atomically), so a controller reading that file follows the adapted network.
  void saveAdaptedModel();

  // ~save_state (takes the lock)
  bool saveState(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);

  // For /diagnostics: how p started ("resumed from ...", "refused at start-up (...)", ...), whether
  // the state file was refused (until a good one is written), and the last save's error.
  const std::string& stateFileStatus() const { return state_file_status_; }
  // The same as values: none (no ~state_path), resumed, absent or refused, and why it was refused.
  const std::string& stateFileOutcome() const { return state_file_outcome_; }
  const std::string& stateFileRefusal() const { return state_file_refusal_; }
  bool stateFileRefused() const { return state_file_refused_; }
  const std::string& saveError() const { return state_save_error_; }

 private:
  const LearningOptions& options_;
  LearningState& state_;
  VectorD resumed_p_;
  bool resumed_ = false;
  std::string state_file_status_, state_file_outcome_, state_file_refusal_;
  bool state_file_refused_ = false;
  std::string state_save_error_;  // of the last save, empty when it went through
  ros::Time last_estimate_pub_;
  double estimate_period_;  // [s]
  tbnpb_common::PassOnPublisher state_pub_, estimate_pub_;
  ros::Publisher marker_pub_;
};

}  // namespace tbnpb
