#include "tbnpb_learning/learning_diagnostics.h"

#include <sys/stat.h>

#include <chrono>
#include <string>

namespace tbnpb {
namespace {

using diagnostic_msgs::DiagnosticStatus;
using tbnpb_common::InputStats;

unsigned long long ull(uint64_t n) { return static_cast<unsigned long long>(n); }

// rate [Hz], "age of the last <noun> [s]", received, `used_key` (what was not refused), refused.
void addCounts(diagnostic_updater::DiagnosticStatusWrapper& stat, const InputStats& stats, const InputStats::Window& w,
               const char* used_key) {
  stat.add("rate [Hz]", w.rate);
  stat.add("age of the last " + stats.noun() + " [s]", w.age);
  stat.add("received", w.total_received);
  stat.add(used_key, w.total_received - w.total_refused);
  stat.add("refused", w.total_refused);
}

}  // namespace

int64_t LearningDiagnostics::modificationTime(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 ? static_cast<int64_t>(st.st_mtime) : -1;
}

LearningDiagnostics::LearningDiagnostics(ros::NodeHandle nh, ros::NodeHandle pnh, const LearningOptions& options,
                                         LearningState& state, const OnlineUpdate& update,
                                         const LearningOutputs& outputs, int64_t model_mtime)
    : options_(options), state_(state), update_(update), outputs_(outputs), model_mtime_(model_mtime), diag_(nh, pnh) {
  diag_.setHardwareID(ros::this_node::getName());
  diag_.add("tool tips", this, &LearningDiagnostics::diagnoseTips);
  diag_.add(options_.source() == CommandSource::kJointStates ? "joint states" : "commands", this,
            &LearningDiagnostics::diagnoseCommands);
  diag_.add("model and grasping state", this, &LearningDiagnostics::diagnoseModel);
  // forced on a wall timer: the updater's own schedule is in ROS time, which stops with /clock
  timer_ = nh.createWallTimer(ros::WallDuration(options_.diagnostic_period),
                              [this](const ros::WallTimerEvent&) { diag_.force_update(); });
}

void LearningDiagnostics::diagnoseTips(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  std::lock_guard<std::mutex> lock(state_.mutex);
  const InputStats::Window w = state_.tips.window();
  const uint64_t used = w.received - w.refused;
  if (w.total_received == 0) {
    stat.summary(DiagnosticStatus::WARN, "no tool tip received yet");
  } else if (w.received > 0 && used == 0) {
    stat.summaryf(DiagnosticStatus::ERROR, "all %llu tips since the last report refused (last: %s)", ull(w.received),
                  w.last_why.c_str());
  } else if (w.refused > 0) {
    stat.summaryf(DiagnosticStatus::WARN, "%llu of %llu tips since the last report refused (last: %s)", ull(w.refused),
                  ull(w.received), w.last_why.c_str());
  } else if (w.received == 0) {
    stat.summaryf(DiagnosticStatus::OK, "no tip since the last report; the last %.1f s ago", w.age);
  } else {
    stat.summaryf(DiagnosticStatus::OK, "pairing tips at %.1f Hz", static_cast<double>(used) / w.period);
  }
  addCounts(stat, state_.tips, w, "paired");
  for (const char* reason : {"not newer than the last", "stale", "unpaired", "arm moving", "NaN or Inf", "tf"}) {
    stat.add(std::string("refused: ") + reason, w.by_reason.at(reason));
  }
  stat.add("last refusal", w.last_why);
  stat.add("samples collected", state_.samples_collected);
}

void LearningDiagnostics::diagnoseCommands(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  std::lock_guard<std::mutex> lock(state_.mutex);
  const InputStats::Window w = state_.commands.window();
  const bool joint_states = options_.source() == CommandSource::kJointStates;
  const char* what = state_.commands.noun().c_str();
  if (w.total_received == 0) {
    stat.summaryf(DiagnosticStatus::WARN, "no %s naming the model's joints received yet", what);
  } else if (w.refused > 0) {
    stat.summaryf(DiagnosticStatus::WARN, "%llu of %llu %ss since the last report refused (last: %s)", ull(w.refused),
                  ull(w.received), what, w.last_why.c_str());
  } else if (joint_states && w.age > update_.pairing().maxTipAge()) {
    // tips are paired with joint states within ~pairing_tolerance: none can be now
    stat.summaryf(DiagnosticStatus::WARN, "the last joint state is %.1f s old", w.age);
  } else {
    stat.summaryf(DiagnosticStatus::OK, "receiving %ss at %.1f Hz", what, w.rate);
  }
  stat.add("source", commandSourceName(options_.source()));
  addCounts(stat, state_.commands, w, "used");
  stat.add("refused: wrong sizes", w.by_reason.at("wrong sizes"));
  stat.add("refused: a joint missing", w.by_reason.at("a joint missing"));
  stat.add("refused: NaN or Inf", w.by_reason.at("NaN or Inf"));
  if (!joint_states) stat.add("refused: no points", w.by_reason.at("no points"));
  if (joint_states) stat.add("ignored: none of the model's joints", state_.joint_states_foreign);
  stat.add("last refusal", w.last_why);
  stat.add("kept for pairing", update_.pairing().commands());
}

void LearningDiagnostics::diagnoseModel(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  std::lock_guard<std::mutex> lock(state_.mutex);
  const std::string& path = options_.model_path;
  const int64_t mtime = modificationTime(path);
  const double file_age = mtime < 0 ? -1
                                    : static_cast<double>(std::chrono::duration_cast<std::chrono::seconds>(
                                                              std::chrono::system_clock::now().time_since_epoch())
                                                              .count() -
                                                          mtime);
  const InputStats::Window calls = state_.calls.window();
  const GraspingStateUpdater& updater = *state_.updater;
  const std::string& save_error = outputs_.saveError();
  if (mtime < 0) {
    stat.summaryf(DiagnosticStatus::WARN, "the model file %s is gone (the loaded model is still in use)", path.c_str());
  } else if (mtime != model_mtime_) {
    stat.summaryf(DiagnosticStatus::WARN, "the model file %s changed since it was loaded (the loaded one is in use)",
                  path.c_str());
  } else if (!save_error.empty()) {
    stat.summaryf(DiagnosticStatus::WARN, "cannot save the state: %s", save_error.c_str());
  } else if (outputs_.stateFileRefused()) {
    stat.summaryf(DiagnosticStatus::WARN, "state file %s", outputs_.stateFileStatus().c_str());
  } else if (calls.refused > 0) {
    stat.summaryf(DiagnosticStatus::WARN, "%llu service calls refused since the last report (last: %s)",
                  ull(calls.refused), calls.last_refusal.c_str());
  } else {
    stat.summaryf(DiagnosticStatus::OK, "mode %s, %d samples buffered, %d updates",
                  updateModeName(updater.config().mode).c_str(), updater.buffered(), updater.updateCount());
  }
  stat.add("model file", path);
  stat.add("age of the model file [s]", file_age);
  stat.add("dim(u)", state_.model->dimU());
  stat.add("dim(p)", state_.model->dimP());
  stat.add("mode", updateModeName(updater.config().mode));
  stat.add("updater enabled", updater.config().enabled);
  stat.add("buffered samples", updater.buffered());
  stat.add("updates", updater.updateCount());
  stat.add("grasp changes detected", updater.changesDetected());
  stat.add("mean residual [m]", updater.meanResidual());
  stat.add("state file", options_.state_path);
  stat.add("state file at start-up", outputs_.stateFileStatus());
  stat.add("state file outcome at start-up", outputs_.stateFileOutcome());  // none, resumed, absent, refused
  stat.add("state file refusal at start-up", outputs_.stateFileRefusal());
  stat.add("last state save error", save_error);
  stat.add("refused service calls", calls.total_refused);
  stat.add("last refused call", calls.last_refusal);
}

}  // namespace tbnpb
