#include "tbnpb_learning/online_update.h"

#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

#include <algorithm>
#include <cmath>

#include "tbnpb_learning/updater_reconfigure.h"

namespace tbnpb {

OnlineUpdate::OnlineUpdate(ros::NodeHandle pnh, const LearningOptions& options, LearningState& state,
                           LearningOutputs& outputs, const VectorD& p0)
    : options_(options),
      state_(state),
      outputs_(outputs),
      pairing_(options.source(), options.pairing_tolerance, options.max_tip_age),
      tf_listener_(tf_buffer_) {
  const TbnpbModel& model = *state_.model;
  // (the wrap's centres: the model's training mean of u)
  wrap_ = JointWrap::fromNames(model.joint_names, options_.continuous_joints, model.normalization().input_mean);
  pairing_.setRestWindow(options_.pair_at_rest_window, options_.pair_at_rest_tolerance, wrap_);
  {
    std::lock_guard<std::mutex> lock(state_.mutex);
    state_.updater = std::make_unique<GraspingStateUpdater>(model, p0, options_.updaterConfig());
    outputs_.publishState();
  }
  reconfigure_server_ =
      std::make_unique<dynamic_reconfigure::Server<tbnpb_learning::UpdaterConfig>>(reconfigure_mutex_, pnh);
  {
    boost::recursive_mutex::scoped_lock lock(reconfigure_mutex_);
    reconfigure_server_->updateConfig(options_.updater);
  }
  reconfigure_server_->setCallback([this](tbnpb_learning::UpdaterConfig& c, uint32_t l) { reconfigure(c, l); });
}

bool OnlineUpdate::commandFromNames(const std::vector<std::string>& names, const std::vector<double>& positions,
                                    VectorD& u, std::string& why, InputError* error) const {
  InputError e = InputError::kNone;
  if (names.size() != positions.size()) {
    why = std::to_string(names.size()) + " names for " + std::to_string(positions.size()) + " positions";
    e = InputError::kSize;
  }
  const auto& want = state_.model->joint_names;
  u.resize(static_cast<Eigen::Index>(want.size()));
  for (size_t j = 0; e == InputError::kNone && j < want.size(); ++j) {
    const auto it = std::find(names.begin(), names.end(), want[j]);
    if (it == names.end()) {
      why = "no joint " + want[j];
      e = InputError::kMissingJoint;
    } else {
      u[static_cast<Eigen::Index>(j)] = positions[static_cast<size_t>(it - names.begin())];
    }
  }
  if (e == InputError::kNone && !u.allFinite()) {
    why = "NaN or Inf in the joint positions";
    e = InputError::kNonFinite;
  }
  if (error) *error = e;
  return e == InputError::kNone;
}

void OnlineUpdate::refuseCommand(InputError error, const std::string& why) {
  const char* reason = error == InputError::kSize           ? "wrong sizes"
                       : error == InputError::kMissingJoint ? "a joint missing"
                                                            : "NaN or Inf";
  state_.commands.refused(reason, why);
}

void OnlineUpdate::refuseTip(const char* reason, const std::string& why) {
  state_.tips.refused(reason, why);
  ROS_WARN_THROTTLE_NAMED(5.0, "tbnpb_learning", "ignoring a tip: %s", why.c_str());
}

bool OnlineUpdate::jointState(const sensor_msgs::JointState& msg) {
  std::lock_guard<std::mutex> lock(state_.mutex);
  VectorD u;
  std::string why;
  InputError error;
  if (!commandFromNames(msg.name, msg.position, u, why, &error)) {
    // Joint states from other sources (grippers, head) may come without the arm: only complain
    // about messages that name some of our joints.
    const auto& ours = state_.model->joint_names;
    if (error != InputError::kMissingJoint ||
        std::find_first_of(msg.name.begin(), msg.name.end(), ours.begin(), ours.end()) != msg.name.end()) {
      state_.commands.received();
      refuseCommand(error, why);
      ROS_WARN_THROTTLE_NAMED(5.0, "tbnpb_learning", "ignoring a joint state: %s", why.c_str());
    } else {
      ++state_.joint_states_foreign;
    }
    return false;
  }
  state_.commands.received();
  u = wrap_.wrap(u);  // a real PR2's continuous joints, unwrapped, into the trained range
  // (the estimates' period by the joint states' stamps: in lock step /clock may lag them)
  const ros::Time stamp = msg.header.stamp.isZero() ? ros::Time::now() : msg.header.stamp;
  return commandVector(stamp, u, stamp);
}

bool OnlineUpdate::command(const trajectory_msgs::JointTrajectory& msg, bool lock_step) {
  std::lock_guard<std::mutex> lock(state_.mutex);
  state_.commands.received();
  if (msg.points.empty()) {
    state_.commands.refused("no points", "a trajectory without points");
    ROS_WARN_THROTTLE_NAMED(5.0, "tbnpb_learning", "ignoring a trajectory without points");
    return false;
  }
  VectorD u;
  std::string why;
  InputError error;
  if (!commandFromNames(msg.joint_names, msg.points.back().positions, u, why, &error)) {
    refuseCommand(error, why);
    ROS_WARN_THROTTLE_NAMED(5.0, "tbnpb_learning", "ignoring a command: %s", why.c_str());
    return false;
  }
  const ros::Time start = msg.header.stamp.isZero() ? ros::Time::now() : msg.header.stamp;
  // (in lock step the estimates' period by the commands' stamps: /clock may lag them)
  const ros::Time now = lock_step && !msg.header.stamp.isZero() ? start : ros::Time::now();
  return commandVector(start + msg.points.back().time_from_start, u, now);
}

bool OnlineUpdate::commandVector(const ros::Time& stamp, const VectorD& u, const ros::Time& now) {
  pairing_.addCommand(stamp.toSec(), u);
  return outputs_.publishEstimate(stamp, u, now);
}

bool OnlineUpdate::toModelFrame(const geometry_msgs::PointStamped& in, VectorD& x, std::string& why) const {
  const std::string& frame = state_.model->frame_id;
  geometry_msgs::PointStamped p = in;
  if (!in.header.frame_id.empty() && in.header.frame_id != frame) {
    try {
      p = tf_buffer_.transform(in, frame, ros::Duration(0.05));
    } catch (const tf2::TransformException& e) {
      why = "cannot transform the tip from '" + in.header.frame_id + "' to '" + frame + "': " + e.what();
      return false;
    }
  }
  x.resize(3);
  x << p.point.x, p.point.y, p.point.z;
  if (!x.allFinite()) {
    why = "the tip contains NaN or Inf";
    return false;
  }
  return true;
}

bool OnlineUpdate::tip(const geometry_msgs::PointStamped& msg) {
  std::lock_guard<std::mutex> lock(state_.mutex);
  state_.tips.received();
  if (!std::isfinite(msg.point.x) || !std::isfinite(msg.point.y) || !std::isfinite(msg.point.z)) {
    refuseTip("NaN or Inf", "the tip contains NaN or Inf");
    return false;
  }
  const ros::Time stamp = msg.header.stamp.isZero() ? ros::Time::now() : msg.header.stamp;
  const TipPairing::Result paired = pairing_.pair(stamp.toSec(), ros::Time::now().toSec());
  switch (paired.refusal) {
    case TipPairing::Refusal::kNone:
      break;
    case TipPairing::Refusal::kNotNewer:
      refuseTip("not newer than the last", paired.why);
      return false;
    case TipPairing::Refusal::kStale:
      refuseTip("stale", paired.why);
      return false;
    case TipPairing::Refusal::kUnpaired:
      refuseTip("unpaired", paired.why);
      return false;
    case TipPairing::Refusal::kMoving:
      refuseTip("arm moving", paired.why);
      return false;
  }
  VectorD x;
  std::string why;
  if (!toModelFrame(msg, x, why)) {
    refuseTip("tf", why);
    return false;
  }
  pairing_.accept(stamp.toSec());
  state_.last_measured = x;
  state_.have_measured = true;
  GraspingStateUpdater& updater = *state_.updater;
  const GraspingStateUpdater::Outcome out = updater.offer(paired.u, x);
  if (out.change_detected) {
    ROS_INFO_NAMED("tbnpb_learning",
                   "grasp change detected: the new tip is %.0f mm from the estimate; %d samples of the old grasp "
                   "dropped, %d kept",
                   1e3 * out.prediction_error, out.dropped, updater.buffered());
  }
  if (!out.collected) return false;
  ++state_.samples_collected;
  ROS_DEBUG_NAMED("tbnpb_learning", "sample %d collected%s: residual %.1f -> %.1f mm", updater.buffered(),
                  out.updated ? ", p updated" : "", 1e3 * out.loss_before, 1e3 * out.loss_after);
  outputs_.publishState(stamp);
  if (out.updated) {
    outputs_.persist();
    outputs_.saveAdaptedModel();
  }
  return true;
}

bool OnlineUpdate::update(tbnpb_msgs::UpdateGraspingState::Request& req,
                          tbnpb_msgs::UpdateGraspingState::Response& res) {
  std::lock_guard<std::mutex> lock(state_.mutex);
  GraspingStateUpdater& updater = *state_.updater;
  auto p = [&updater] { return std::vector<double>(updater.p().data(), updater.p().data() + updater.p().size()); };
  // Check every sample first, so a bad request changes nothing.
  std::vector<VectorD> us, xs;
  for (size_t i = 0; i < req.samples.size(); ++i) {
    const auto& s = req.samples[i];
    VectorD u;
    std::string why;
    const bool named = !s.joint_names.empty();
    if (named && !commandFromNames(s.joint_names, s.u, u, why)) {
      // why is set
    } else if (!named && static_cast<int>(s.u.size()) != state_.model->dimU()) {
      why = "u has " + std::to_string(s.u.size()) + " values, the model takes " + std::to_string(state_.model->dimU());
    } else {
      if (!named) u = Eigen::Map<const VectorD>(s.u.data(), static_cast<Eigen::Index>(s.u.size()));
      geometry_msgs::PointStamped tip;
      tip.header = s.header;
      tip.point = s.tip;
      VectorD x;
      if (!u.allFinite())
        why = "u contains NaN or Inf";
      else if (toModelFrame(tip, x, why)) {
        us.push_back(u);
        xs.push_back(x);
      }
    }
    if (!why.empty()) {
      res.success = false;
      res.message = "sample " + std::to_string(i) + ": " + why + " (nothing was changed)";
      state_.calls.refused("update", res.message);
      res.p = p();
      res.loss_before = res.loss_after = updater.meanResidual();
      res.buffered_samples = static_cast<uint32_t>(updater.buffered());
      return true;
    }
  }
  if (req.reset) updater.reset();
  for (size_t i = 0; i < us.size(); ++i) updater.add(us[i], xs[i]);
  res.loss_before = res.loss_after = updater.meanResidual();
  if (req.run_update) {
    if (updater.buffered() == 0) {
      res.success = false;
      res.message = "no update: the buffer is empty";
      state_.calls.refused("update", res.message);
    } else {
      const auto out = updater.update();
      res.loss_before = out.loss_before;
      res.loss_after = out.loss_after;
      res.success = true;
      outputs_.persist();
      outputs_.saveAdaptedModel();
    }
  } else {
    res.success = true;
  }
  if (res.success) {
    res.message = std::to_string(us.size()) + " samples added" + (req.reset ? " after a reset" : "") +
                  (req.run_update ? ", updated" : "");
  }
  res.p = p();
  res.buffered_samples = static_cast<uint32_t>(updater.buffered());
  outputs_.publishState();
  return true;
}

void OnlineUpdate::reconfigure(tbnpb_learning::UpdaterConfig& c, uint32_t) {
  try {
    const UpdaterConfig next = updaterFromReconfigure(c);
    std::lock_guard<std::mutex> lock(state_.mutex);
    state_.updater->setConfig(next);
    outputs_.publishState();
  } catch (const std::invalid_argument& e) {
    ROS_WARN_NAMED("tbnpb_learning", "rejected updater configuration: %s", e.what());
  }
}

}  // namespace tbnpb
