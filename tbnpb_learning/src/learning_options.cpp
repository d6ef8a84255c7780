#include "tbnpb_learning/learning_options.h"

#include <algorithm>
#include <stdexcept>

#include "tbnpb_learning/updater_reconfigure.h"

namespace tbnpb {

std::string joinErrors(const std::vector<std::string>& errors) {
  std::string s;
  for (const auto& e : errors) s += (s.empty() ? "" : "; ") + e;
  return s;
}

LearningOptions LearningOptions::fromParams(const ros::NodeHandle& pnh, std::string& errors) {
  LearningOptions o;
  pnh.getParam("model_path", o.model_path);
  pnh.param<std::string>("state_path", o.state_path, "");
  pnh.param<std::string>("adapted_model_path", o.adapted_model_path, "");
  pnh.param<std::string>("command_source", o.command_source, "joint_states");
  pnh.param("pairing_tolerance", o.pairing_tolerance, 0.1);
  pnh.param("max_tip_age", o.max_tip_age, 1.0);
  pnh.param("pair_at_rest_window", o.pair_at_rest_window, 0.0);
  pnh.param("pair_at_rest_tolerance", o.pair_at_rest_tolerance, 0.008);
  pnh.param("estimate_rate", o.estimate_rate, 10.0);
  pnh.param("diagnostic_period", o.diagnostic_period, 1.0);
  std::vector<std::string> names;
  if (pnh.getParam("joint_names", names)) o.joint_names = names;
  if (pnh.hasParam("continuous_joints") && !pnh.getParam("continuous_joints", o.continuous_joints)) {
    o.read_errors.push_back("'~continuous_joints' must be a list of joint names");
  }
  std::vector<double> p;
  if (pnh.getParam("initial_p", p)) o.initial_p = p;
  pnh.param<std::string>("initial_label", o.initial_label, "");
  o.updater.__fromServer__(pnh);
  errors = joinErrors(o.validate());
  return o;
}

std::vector<std::string> LearningOptions::validate() const {
  std::vector<std::string> errors;
  if (model_path.empty()) {
    errors.push_back("need a '~model_path' parameter (a model file written by `rosrun tbnpb_learning train`)");
  }
  try {
    source();
  } catch (const std::invalid_argument& e) {
    errors.push_back(e.what());
  }
  if (!(pairing_tolerance > 0) || !(max_tip_age > 0) || !(estimate_rate > 0) || !(diagnostic_period > 0)) {
    errors.push_back("'~pairing_tolerance', '~max_tip_age', '~estimate_rate' and '~diagnostic_period' must be > 0");
  } else {
    try {
      TipPairing(CommandSource::kJointStates, pairing_tolerance, max_tip_age);  // finite too
    } catch (const std::invalid_argument& e) {
      errors.push_back(e.what());
    }
  }
  try {
    TipPairing(CommandSource::kJointStates, 1.0, 1.0).setRestWindow(pair_at_rest_window, pair_at_rest_tolerance);
  } catch (const std::invalid_argument& e) {
    errors.push_back(std::string("'~pair_at_rest_window' / '~pair_at_rest_tolerance': ") + e.what());
  }
  errors.insert(errors.end(), read_errors.begin(), read_errors.end());
  try {
    updaterConfig();
  } catch (const std::invalid_argument& e) {
    errors.push_back(std::string("updater parameters: ") + e.what());
  }
  return errors;
}

std::vector<std::string> LearningOptions::validateFor(const TbnpbModel& model) const {
  std::vector<std::string> errors;
  const std::vector<std::string>& names = joint_names ? *joint_names : model.joint_names;
  if (joint_names && static_cast<int>(joint_names->size()) != model.dimU()) {
    errors.push_back("'~joint_names' has " + std::to_string(joint_names->size()) + " names, the model's dim(u) is " +
                     std::to_string(model.dimU()));
  } else if (names.empty()) {
    errors.push_back("model " + model_path + " has no joint names: set '~joint_names' (or train with --joint-names)");
  }
  for (const auto& c : continuous_joints) {
    if (std::find(names.begin(), names.end(), c) == names.end()) {
      errors.push_back("'~continuous_joints': " + c + " is not a joint of the model");
    }
  }
  if (initial_p) {
    if (static_cast<int>(initial_p->size()) != model.dimP() ||
        !Eigen::Map<const VectorD>(initial_p->data(), static_cast<Eigen::Index>(initial_p->size())).allFinite()) {
      errors.push_back("'~initial_p' needs " + std::to_string(model.dimP()) + " finite values");
    }
  } else if (!initial_label.empty() && model.pbTable().find(initial_label) < 0) {
    errors.push_back("'~initial_label' " + initial_label + " is not a trained state of the model");
  }
  return errors;
}

UpdaterConfig LearningOptions::updaterConfig() const { return updaterFromReconfigure(updater); }

TbnpbModel LearningOptions::named(TbnpbModel model) const {
  if (joint_names) model.joint_names = *joint_names;
  return model;
}

VectorD LearningOptions::initialP(const TbnpbModel& model) const {
  if (initial_p) return Eigen::Map<const VectorD>(initial_p->data(), static_cast<Eigen::Index>(initial_p->size()));
  if (!initial_label.empty()) return model.pbTable().values.col(model.pbTable().find(initial_label));
  // No hint: the centre of the trained states.
  if (model.pbTable().size() > 0) return model.pbTable().values.rowwise().mean();
  return VectorD::Zero(model.dimP());
}

}  // namespace tbnpb
