// "Record once, study offline": the learning node's pairing, estimates and online update run
// over recorded inputs (no ROS). The shell (`rosrun tbnpb_learning replay`, src/replay_main.cpp)
// reads a bag and feeds its messages here in the bag's order; this class applies the node's
// rules to them with the bag's receipt times standing for the node's clock:
//
//  - a joint state (or command) names the model's joints -> u (a joint state's continuous joints
//    wrapped, JointWrap); it goes to the pairing
//    (TipPairing, the node's) and an estimate h(u, p) is published at most once per
//    1 / estimate_rate by the joint states' stamps (commands: by the receipt time, or by their
//    stamps when the node ran in lock step);
//  - a tip is refused when it holds NaN, when TipPairing refuses it (not newer, stale against
//    its receipt time, unpaired) or when it cannot be put in the model frame; otherwise it is
//    accepted and offered to the updater (GraspingStateUpdater, the node's).
//
// Times are int64 nanoseconds (ros::Time::toNSec()), turned into seconds as ros::Time does, so
// that the estimates' throttle decides as the node's does to the nanosecond.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "tbnpb_core/model.h"
#include "tbnpb_core/tip_pairing.h"
#include "tbnpb_core/updater.h"

namespace tbnpb {

// Seconds of a time in nanoseconds, as ros::Time::toSec() and ros::Duration::toSec() give them.
double rosSeconds(int64_t ns);

// The node's parameters besides the updater's (its ~names).
struct ReplayOptions {
  CommandSource source = CommandSource::kJointStates;
  double pairing_tolerance = 0.1;         // [s]
  double max_tip_age = 1.0;               // [s]
  double pair_at_rest_window = 0.0;       // [s] (TipPairing::setRestWindow; 0: off)
  double pair_at_rest_tolerance = 0.008;  // [rad]
  double estimate_rate = 10.0;            // [Hz]
  // ~command_source command in lock step: the node throttles its estimates by the commands'
  // stamps instead of its clock (it cannot tell from the bag).
  bool lock_step = false;
  // ~continuous_joints: the model's joints whose joint-state angles are wrapped to within pi of
  // the model's training mean (JointWrap, the node's) before they become u.
  std::vector<std::string> continuous_joints;
  std::string validate() const;  // empty when usable
};

// One tool tip of the bag and what the node did with it.
struct ReplayTip {
  int64_t stamp = 0;     // [ns] the tip's stamp (the receipt time when it had none)
  int64_t received = 0;  // [ns] the bag's receipt time
  std::string refusal;   // empty when paired: "nan", "not_newer", "stale", "unpaired", "moving" or "tf"
  std::string why;       // the refusal's sentence
  bool collected = false, updated = false, change_detected = false;
  VectorD u;         // the paired command
  VectorD estimate;  // h(u, p) with p as it was before this tip: the prediction [m]
  VectorD measured;  // in the model frame [m]
  VectorD p;         // after the tip
  int update_count = 0, buffered = 0, samples_collected = 0;
  double mean_residual = 0;  // over the buffer after the tip [m]
  bool paired() const { return refusal.empty(); }
  double error() const { return (estimate - measured).norm(); }
};

// One estimate the node would have published on estimated_tool_tip.
struct ReplayEstimate {
  int64_t stamp = 0;  // [ns] of the command it is for
  VectorD x;          // [m] in the model frame
  VectorD p;          // the p it was computed with
};

// The estimation figures of a run.
struct ReplayFigures {
  int tips = 0, paired = 0, collected = 0, updates = 0, grasp_changes = 0, estimates = 0;
  int commands = 0, commands_refused = 0, commands_foreign = 0;
  std::map<std::string, int> refused;  // tips, by reason
  int after_n = 0;                     // the figures "after" are over the tips paired after this many collected samples
  int paired_after = 0;
  double mean_error = 0, median_error = 0;              // [m] |h(u, p) - measured| over the paired tips (NaN: none)
  double mean_error_after = 0, median_error_after = 0;  // the same after after_n collected samples
};

class Replay {
 public:
  // The node's start: the updater on `model` from p0 with `config` (throws std::invalid_argument
  // on a bad configuration, a p0 of the wrong size, a model without joint names).
  Replay(const TbnpbModel& model, const VectorD& p0, const UpdaterConfig& config, const ReplayOptions& options);

  // A sensor_msgs/JointState: stamp 0 stands for "none" (the receipt time is used, as the node
  // uses its clock).
  void jointState(int64_t stamp, int64_t received, const std::vector<std::string>& names,
                  const std::vector<double>& positions);
  // A trajectory_msgs/JointTrajectory: the last point's positions and time from start [ns];
  // last_positions null when it has no points.
  void command(int64_t stamp, int64_t received, const std::vector<std::string>& names,
               const std::vector<double>* last_positions, int64_t last_time_from_start);
  // Puts a tip into the model frame: false and why when it cannot.
  using ToModelFrame = std::function<bool(VectorD& x, std::string& why)>;
  // A geometry_msgs/PointStamped at (x, y, z); to_model_frame is called once the tip paired
  // (null: it is in the model frame already).
  void tip(int64_t stamp, int64_t received, double x, double y, double z, const ToModelFrame& to_model_frame);

  const std::vector<ReplayTip>& tips() const { return tips_; }
  const std::vector<ReplayEstimate>& estimates() const { return estimates_; }
  const GraspingStateUpdater& updater() const { return updater_; }
  const TbnpbModel& model() const { return model_; }
  // Joint states (commands) that named the model's joints / were refused / named none of them.
  int commandsUsed() const { return commands_used_; }
  int commandsRefused() const { return commands_refused_; }
  int commandsForeign() const { return commands_foreign_; }
  const std::string& lastCommandRefusal() const { return last_command_refusal_; }

  // The figures over the tips so far; after_n >= 0.
  ReplayFigures figures(int after_n) const;

 private:
  // The model's u from named positions; false and why otherwise (kind: 1 a joint missing, 2 another error).
  bool commandFromNames(const std::vector<std::string>& names, const std::vector<double>& positions, VectorD& u,
                        std::string& why, int& kind) const;
  void commandVector(int64_t stamp, const VectorD& u, int64_t now);

  TbnpbModel model_;
  ReplayOptions options_;
  JointWrap wrap_;  // of the joint states' u
  GraspingStateUpdater updater_;
  TipPairing pairing_;
  int64_t last_estimate_ = 0;  // [ns] 0: none yet
  int samples_collected_ = 0;
  int commands_used_ = 0, commands_refused_ = 0, commands_foreign_ = 0;
  std::string last_command_refusal_;
  std::vector<ReplayTip> tips_;
  std::vector<ReplayEstimate> estimates_;
};

// A flat YAML file of `name: value` lines (the node's parameter files, config/updater.yaml):
// comments (#), blank lines, plain or quoted scalars and flow lists ([a, b]); throws
// std::invalid_argument naming the line for anything else (nesting, a key twice, no colon).
std::map<std::string, std::string> readFlatYaml(const std::string& path);
std::map<std::string, std::string> parseFlatYaml(const std::string& text, const std::string& where);

// Writes `text` to `path` through a temporary file in the same directory and a rename, so that
// `path` is either the old file or the whole new one; throws std::runtime_error.
void writeFileAtomically(const std::string& path, const std::string& text);

// The CSV files and the summary of a run (their text).
std::string replayTrajectoryCsv(const Replay& replay);  // one row per paired tip
std::string replayEstimatesCsv(const Replay& replay);   // one row per estimate the node would have published
std::string replaySummaryJson(const ReplayFigures& f, const std::string& bag, const std::string& model,
                              double bag_seconds, double wall_seconds);
// "1700000000.123456789": a time in nanoseconds, exactly.
std::string formatStamp(int64_t ns);

}  // namespace tbnpb
