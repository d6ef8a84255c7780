// What the learning node's parts (OnlineUpdate, EstimationServices, LearningOutputs,
// LearningDiagnostics) share, under one lock: the model, the updater of p, and the counts of the
// inputs and refused service calls for /diagnostics.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>

#include "tbnpb_common/input_stats.h"
#include "tbnpb_core/model.h"
#include "tbnpb_core/tip_pairing.h"
#include "tbnpb_core/updater.h"

namespace tbnpb {

struct LearningState {
  explicit LearningState(CommandSource source)
      : commands(source == CommandSource::kJointStates ? "joint state" : "command",
                 {"wrong sizes", "a joint missing", "NaN or Inf", "no points"}) {}

  // Taken by every callback, service and diagnostic task of the node: guards everything here and
  // the parts' own state.
  std::mutex mutex;
  std::shared_ptr<const TbnpbModel> model;  // as loaded (with ~joint_names), for the node's life
  std::unique_ptr<GraspingStateUpdater> updater;
  uint32_t samples_collected = 0;  // by the updater since the node started (GraspingState)
  VectorD last_measured;           // the last tip paired, in the model frame (the markers')
  bool have_measured = false;

  // /diagnostics: the refusal reasons are the keys' "refused: <reason>"
  tbnpb_common::InputStats tips{"tip",
                                {"not newer than the last", "stale", "unpaired", "arm moving", "NaN or Inf", "tf"}};
  tbnpb_common::InputStats commands;  // joint states or commands, by ~command_source
  uint64_t joint_states_foreign = 0;  // naming none of the model's joints (grippers, head): ignored, not refused
  tbnpb_common::InputStats calls{"service call", {"estimate", "update", "set_parametric_bias", "save_state"}};
};

// The Gauss-Newton fit's covariance of p, or null without one (the SGD modes, or too few samples
// for a fit). The predicted tip's covariance is J_p Sigma_p J_p^T.
inline const MatrixD* fitCovariance(const GraspingStateUpdater& updater) {
  const MatrixD& cov = updater.pCovariance();
  return cov.rows() == updater.model().dimP() && cov.allFinite() ? &cov : nullptr;
}

}  // namespace tbnpb
