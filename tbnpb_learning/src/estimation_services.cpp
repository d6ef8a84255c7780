#include "tbnpb_learning/estimation_services.h"

#include <stdexcept>
#include <string>
#include <vector>

namespace tbnpb {
namespace {

VectorD toVector(const std::vector<double>& v) {
  return Eigen::Map<const VectorD>(v.data(), static_cast<Eigen::Index>(v.size()));
}

std::vector<double> toStd(const VectorD& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

}  // namespace

bool EstimationServices::estimate(tbnpb_msgs::EstimateToolTip::Request& req,
                                  tbnpb_msgs::EstimateToolTip::Response& res) {
  std::lock_guard<std::mutex> lock(state_.mutex);
  const GraspingStateUpdater& updater = *state_.updater;
  try {
    const VectorD u = toVector(req.u);
    const VectorD p = req.p.empty() ? updater.p() : toVector(req.p);
    // the covariance is the fit's: of the node's p, not of one given in the request
    const MatrixD* cov = req.p.empty() ? fitCovariance(updater) : nullptr;
    MatrixD j, jp;
    const VectorD x = updater.model().estimate(u, p, &j, cov ? &jp : nullptr);
    if (cov) {
      const MatrixD tip_cov = jp * *cov * jp.transpose();
      res.tip_covariance.assign(tip_cov.data(), tip_cov.data() + tip_cov.size());  // symmetric: either order
    }
    res.success = true;
    res.tip.x = x[0];
    res.tip.y = x[1];
    res.tip.z = x[2];
    res.frame_id = state_.model->frame_id;
    res.jacobian.resize(static_cast<size_t>(j.size()));
    for (Eigen::Index r = 0; r < j.rows(); ++r)
      for (Eigen::Index c = 0; c < j.cols(); ++c) res.jacobian[static_cast<size_t>(r * j.cols() + c)] = j(r, c);
    res.p = toStd(p);
  } catch (const std::invalid_argument& e) {
    res.success = false;
    res.message = e.what();
    state_.calls.refused("estimate", res.message);
  }
  return true;
}

bool EstimationServices::getModelInfo(tbnpb_msgs::GetModelInfo::Request&, tbnpb_msgs::GetModelInfo::Response& res) {
  std::lock_guard<std::mutex> lock(state_.mutex);
  const TbnpbModel& m = *state_.model;
  res.success = true;
  res.model_path = options_.model_path;
  res.frame_id = m.frame_id;
  res.dim_u = static_cast<uint32_t>(m.dimU());
  res.dim_p = static_cast<uint32_t>(m.dimP());
  for (int s : m.network().layerSizes()) res.layer_sizes.push_back(static_cast<uint32_t>(s));
  res.activation = activationName(m.network().activation());
  res.joint_names = m.joint_names;
  res.labels = m.pbTable().labels;
  for (int k = 0; k < m.pbTable().size(); ++k)
    for (int i = 0; i < m.dimP(); ++i) res.pb_table.push_back(m.pbTable().values(i, k));
  res.input_mean = toStd(m.normalization().input_mean);
  res.input_std = toStd(m.normalization().input_std);
  res.output_mean = toStd(m.normalization().output_mean);
  res.output_std = toStd(m.normalization().output_std);
  return true;
}

bool EstimationServices::setParametricBias(tbnpb_msgs::SetParametricBias::Request& req,
                                           tbnpb_msgs::SetParametricBias::Response& res) {
  std::lock_guard<std::mutex> lock(state_.mutex);
  const TbnpbModel& model = *state_.model;
  GraspingStateUpdater& updater = *state_.updater;
  auto refuse = [&](const std::string& why) {
    res.success = false;
    res.message = why;
    state_.calls.refused("set_parametric_bias", why);
    res.p = toStd(updater.p());
    return true;
  };
  VectorD p;
  if (!req.p.empty()) {
    p = toVector(req.p);
  } else if (!req.label.empty()) {
    const int k = model.pbTable().find(req.label);
    if (k < 0) {
      std::string known;
      for (const auto& l : model.pbTable().labels) known += (known.empty() ? "" : ", ") + l;
      return refuse("unknown label '" + req.label + "' (trained: " + known + ")");
    }
    p = model.pbTable().values.col(k);
  } else {
    return refuse("give p or a label");
  }
  try {
    updater.setP(p);
  } catch (const std::invalid_argument& e) {
    return refuse(e.what());
  }
  if (req.clear_buffer) updater.clearBuffer();
  res.success = true;
  res.message = req.p.empty() ? "p set from " + req.label : "p set";
  res.p = toStd(updater.p());
  outputs_.persist();
  outputs_.publishState();
  return true;
}

}  // namespace tbnpb
