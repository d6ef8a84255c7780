#include "tbnpb_learning/learning_outputs.h"

#include <geometry_msgs/PointStamped.h>
#include <visualization_msgs/MarkerArray.h>

#include "tbnpb_core/model_io.h"
#include "tbnpb_core/state_file.h"
#include "tbnpb_learning/tip_markers.h"
#include "tbnpb_msgs/GraspingState.h"

namespace tbnpb {

LearningOutputs::LearningOutputs(ros::NodeHandle nh, const LearningOptions& options, LearningState& state)
    : options_(options), state_(state), estimate_period_(1.0 / options.estimate_rate) {
  const std::string& path = options_.state_path;
  if (path.empty()) {
    state_file_status_ = "no ~state_path: p is not kept across restarts";
    state_file_outcome_ = "none";
  } else {
    const StateFile::Loaded saved = StateFile(path).load(state_.model->dimP());
    if (saved.status == StateFile::Status::kLoaded) {
      resumed_p_ = saved.record.p;
      resumed_ = true;
      state_file_status_ = "p resumed from " + path;
      state_file_outcome_ = "resumed";
      ROS_INFO_NAMED("tbnpb_learning", "resuming p from %s", path.c_str());
    } else if (saved.status == StateFile::Status::kAbsent) {
      state_file_status_ = "no state file yet at " + path + ": p started afresh";
      state_file_outcome_ = "absent";
    } else {
      state_file_refused_ = true;
      state_file_status_ = "refused at start-up (" + saved.why + "): p started afresh";
      state_file_outcome_ = "refused";
      state_file_refusal_ = saved.why;
      ROS_WARN_NAMED("tbnpb_learning", "ignoring the state file: %s; starting afresh", saved.why.c_str());
    }
  }
  // published in an input's callback: passed on with it in lock step (tbnpb_common::LockStep)
  state_pub_ = tbnpb_common::PassOnPublisher(nh.advertise<tbnpb_msgs::GraspingState>("grasping_state", 1, true),
                                             "grasping_state");
  estimate_pub_ = tbnpb_common::PassOnPublisher(nh.advertise<geometry_msgs::PointStamped>("estimated_tool_tip", 10),
                                                "estimated_tip");
  marker_pub_ = nh.advertise<visualization_msgs::MarkerArray>("markers", 1);
}

void LearningOutputs::publishState(const ros::Time& stamp) {
  const TbnpbModel& model = *state_.model;
  const GraspingStateUpdater& updater = *state_.updater;
  tbnpb_msgs::GraspingState s;
  s.header.stamp = stamp.isZero() ? ros::Time::now() : stamp;
  s.header.frame_id = model.frame_id;
  s.p.assign(updater.p().data(), updater.p().data() + updater.p().size());
  const auto nearest = model.pbTable().nearest(updater.p());
  s.nearest_label = nearest.first >= 0 ? model.pbTable().labels[static_cast<size_t>(nearest.first)] : "";
  s.nearest_distance = nearest.second;
  s.buffered_samples = static_cast<uint32_t>(updater.buffered());
  s.buffer_capacity = static_cast<uint32_t>(updater.config().n_max);
  s.updater_active = updater.active();
  s.update_mode = updateModeName(updater.config().mode);
  s.update_count = static_cast<uint32_t>(updater.updateCount());
  s.mean_residual = updater.meanResidual();
  s.grasp_changes = static_cast<uint32_t>(updater.changesDetected());
  s.samples_collected = state_.samples_collected;
  const MatrixD& cov = updater.pCovariance();  // empty unless the last fit was gauss_newton's
  if (cov.size() > 0) {
    s.p_covariance.assign(cov.data(), cov.data() + cov.size());  // symmetric: either order
  }
  state_pub_.publish(s);
}

bool LearningOutputs::publishEstimate(const ros::Time& stamp, const VectorD& u, const ros::Time& now) {
  if (now >= last_estimate_pub_ && (now - last_estimate_pub_).toSec() < estimate_period_ &&
      !last_estimate_pub_.isZero())
    return false;
  last_estimate_pub_ = now;
  const GraspingStateUpdater& updater = *state_.updater;
  // the tip, and dx/dp in the same pass where rviz is shown the estimate's confidence
  const MatrixD* cov = marker_pub_.getNumSubscribers() > 0 ? fitCovariance(updater) : nullptr;
  MatrixD jp;
  const VectorD x = updater.model().estimate(u, updater.p(), nullptr, cov ? &jp : nullptr);
  geometry_msgs::PointStamped out;
  out.header.stamp = stamp;
  out.header.frame_id = state_.model->frame_id;
  out.point.x = x[0];
  out.point.y = x[1];
  out.point.z = x[2];
  estimate_pub_.publish(out);
  if (marker_pub_.getNumSubscribers() > 0) {
    marker_pub_.publish(tipMarkers(state_.model->frame_id, x, cov ? MatrixD(jp * *cov * jp.transpose()) : MatrixD(),
                                   state_.have_measured ? &state_.last_measured : nullptr));
  }
  return true;
}

bool LearningOutputs::persist() {
  if (options_.state_path.empty() || !state_.updater) return true;
  try {
    StateFile(options_.state_path).save({options_.model_path, state_.updater->p()});
    state_save_error_.clear();
    state_file_refused_ = false;  // written over with a good one
    return true;
  } catch (const std::exception& e) {
    state_save_error_ = e.what();
    ROS_WARN_THROTTLE_NAMED(10.0, "tbnpb_learning", "cannot save the state: %s", e.what());
    return false;
  }
}

void LearningOutputs::saveAdaptedModel() {
  if (options_.adapted_model_path.empty() || !state_.updater || state_.updater->config().mode != UpdateMode::kW) return;
  try {
    saveModel(state_.updater->model(), options_.adapted_model_path);
  } catch (const std::exception& e) {
    ROS_WARN_THROTTLE_NAMED(10.0, "tbnpb_learning", "cannot save the adapted model: %s", e.what());
  }
}

bool LearningOutputs::saveState(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  std::lock_guard<std::mutex> lock(state_.mutex);
  if (options_.state_path.empty()) {
    res.success = false;
    res.message = "no '~state_path' parameter: nowhere to save";
    state_.calls.refused("save_state", res.message);
    return true;
  }
  res.success = persist();
  res.message = res.success ? "state saved to " + options_.state_path : "cannot save the state: " + state_save_error_;
  if (!res.success) state_.calls.refused("save_state", state_save_error_);
  return true;
}

}  // namespace tbnpb
