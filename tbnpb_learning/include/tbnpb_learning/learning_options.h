// The learning node's parameters (its ~names, tbnpb_learning/README.md), read once at start-up
// and checked before anything starts: fromParams() reads them (the one call that needs a
// master), validate() and validateFor() say what is wrong without one (learning_options_test).
#pragma once

#include <ros/node_handle.h>
#include <tbnpb_learning/UpdaterConfig.h>

#include <optional>
#include <string>
#include <vector>

#include "tbnpb_core/model.h"
#include "tbnpb_core/tip_pairing.h"
#include "tbnpb_core/updater.h"

namespace tbnpb {

struct LearningOptions {
  std::string model_path;                               // ~model_path: the model file (required)
  std::string state_path;                               // ~state_path: p kept across restarts ("": not kept)
  std::string adapted_model_path;                       // ~adapted_model_path: mode W's adapted model ("": none)
  std::string command_source = "joint_states";          // ~command_source: joint_states or command
  double pairing_tolerance = 0.1;                       // ~pairing_tolerance [s]
  double max_tip_age = 1.0;                             // ~max_tip_age [s]
  double pair_at_rest_window = 0.0;                     // ~pair_at_rest_window [s] (0: off; tip_pairing.h)
  double pair_at_rest_tolerance = 0.008;                // ~pair_at_rest_tolerance [rad]
  double estimate_rate = 10.0;                          // ~estimate_rate [Hz]: estimated_tool_tip at most this often
  double diagnostic_period = 1.0;                       // ~diagnostic_period [s, wall]
  std::optional<std::vector<std::string>> joint_names;  // ~joint_names: over the model's own
  // ~continuous_joints: joints of u that a real robot reports unwrapped (the PR2's forearm and
  // wrist rolls), wrapped from the joint states to within pi of the model's training mean
  std::vector<std::string> continuous_joints;
  std::optional<std::vector<double>> initial_p;  // ~initial_p: p at the start, over ~initial_label
  std::string initial_label;                     // ~initial_label: a trained state to start from
  // The updater's ~parameters in their dynamic_reconfigure form (cfg/Updater.cfg's names and
  // defaults); the reconfigure server starts from them.
  tbnpb_learning::UpdaterConfig updater = tbnpb_learning::UpdaterConfig::__getDefault__();
  std::vector<std::string> read_errors;  // parameters that fromParams() could not read

  // Reads the node's private parameters; `errors` gets what is wrong with them, "; " between the
  // sentences (validate()), empty when they are usable.
  static LearningOptions fromParams(const ros::NodeHandle& pnh, std::string& errors);

  // What is wrong without a model, one sentence per problem, in the order of the parameters
  // above; empty when the options are usable.
  std::vector<std::string> validate() const;
  // What does not fit the loaded `model` (as it was loaded, without ~joint_names): the joint
  // names, the continuous joints, the initial p or label; empty when nothing.
  std::vector<std::string> validateFor(const TbnpbModel& model) const;

  // Of options validate() passed:
  CommandSource source() const { return commandSourceFromName(command_source); }
  UpdaterConfig updaterConfig() const;  // the core's form of `updater`
  // Of a model validateFor() passed: the model with ~joint_names over its own, and p to start
  // from (~initial_p, ~initial_label, or the centre of the trained states).
  TbnpbModel named(TbnpbModel model) const;
  VectorD initialP(const TbnpbModel& model) const;
};

// "a; b; c"
std::string joinErrors(const std::vector<std::string>& errors);

}  // namespace tbnpb
