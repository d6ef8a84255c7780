// The learning node's /diagnostics (hardware id the node's name), one report every
// ~diagnostic_period of wall time (simulated time stops when /clock does): "tool tips" (rate, age
// of the last, paired, refused by reason), "joint states" or "commands" (the same for u), and
// "model and grasping state" (the model file and its age, the updater, the state file, refused
// service calls). Levels: tbnpb_learning/README.md.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>

#include <cstdint>

#include "tbnpb_learning/learning_options.h"
#include "tbnpb_learning/learning_outputs.h"
#include "tbnpb_learning/learning_state.h"
#include "tbnpb_learning/online_update.h"

namespace tbnpb {

class LearningDiagnostics {
 public:
  // `model_mtime`: the model file's modification time [s since the epoch] when it was loaded.
  LearningDiagnostics(ros::NodeHandle nh, ros::NodeHandle pnh, const LearningOptions& options, LearningState& state,
                      const OnlineUpdate& update, const LearningOutputs& outputs, int64_t model_mtime);

  // The modification time of a file [s since the epoch], or -1 when it cannot be read.
  static int64_t modificationTime(const std::string& path);

 private:
  // Each takes the lock; the tips' report comes first and closes the reports' window.
  void diagnoseTips(diagnostic_updater::DiagnosticStatusWrapper& stat);
  void diagnoseCommands(diagnostic_updater::DiagnosticStatusWrapper& stat);
  void diagnoseModel(diagnostic_updater::DiagnosticStatusWrapper& stat);

  const LearningOptions& options_;
  LearningState& state_;
  const OnlineUpdate& update_;
  const LearningOutputs& outputs_;
  const int64_t model_mtime_;
  diagnostic_updater::Updater diag_;
  ros::WallTimer timer_;
};

}  // namespace tbnpb
