// The learning node's estimation services: ~estimate (the tip h(u, p), dx/du and, with the
// Gauss-Newton fit, the tip's covariance), ~get_model_info (the loaded model) and
// ~set_parametric_bias (p by value or by trained label). Each takes the lock.
#pragma once

#include <tbnpb_msgs/EstimateToolTip.h>
#include <tbnpb_msgs/GetModelInfo.h>
#include <tbnpb_msgs/SetParametricBias.h>

#include "tbnpb_learning/learning_options.h"
#include "tbnpb_learning/learning_outputs.h"
#include "tbnpb_learning/learning_state.h"

namespace tbnpb {

class EstimationServices {
 public:
  EstimationServices(const LearningOptions& options, LearningState& state, LearningOutputs& outputs)
      : options_(options), state_(state), outputs_(outputs) {}

  bool estimate(tbnpb_msgs::EstimateToolTip::Request& req, tbnpb_msgs::EstimateToolTip::Response& res);
  bool getModelInfo(tbnpb_msgs::GetModelInfo::Request& req, tbnpb_msgs::GetModelInfo::Response& res);
  bool setParametricBias(tbnpb_msgs::SetParametricBias::Request& req, tbnpb_msgs::SetParametricBias::Response& res);

 private:
  const LearningOptions& options_;
  LearningState& state_;
  LearningOutputs& outputs_;  // p set: persisted and published
};

}  // namespace tbnpb
