#include "tbnpb_learning/learning_node.h"

#include <sys/stat.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <visualization_msgs/MarkerArray.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "tbnpb_core/model_io.h"
#include "tbnpb_core/trainer.h"
#include "tbnpb_learning/bag_io.h"
#include "tbnpb_learning/updater_reconfigure.h"
#include "tbnpb_msgs/GraspingState.h"

namespace tbnpb {
namespace {

VectorD toVector(const std::vector<double>& v) {
  return Eigen::Map<const VectorD>(v.data(), static_cast<Eigen::Index>(v.size()));
}

std::vector<double> toStd(const VectorD& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

double seconds(std::chrono::steady_clock::duration d) { return std::chrono::duration<double>(d).count(); }

// The modification time of a file [s since the epoch], or -1 when it cannot be read.
int64_t modificationTime(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 ? static_cast<int64_t>(st.st_mtime) : -1;
}

}  // namespace

LearningNode::LearningNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh), pnh_(pnh), diag_(nh, pnh), tf_listener_(tf_buffer_) {
  if (!pnh_.getParam("model_path", model_path_) || model_path_.empty()) {
    throw std::runtime_error("need a '~model_path' parameter (a model file written by `rosrun tbnpb_learning train`)");
  }
  pnh_.param<std::string>("state_path", state_path_, "");
  pnh_.param<std::string>("adapted_model_path", adapted_model_path_, "");
  std::string command_source;
  double pairing_tolerance = 0.1, max_tip_age = 1.0;
  pnh_.param<std::string>("command_source", command_source, "joint_states");
  pnh_.param("pairing_tolerance", pairing_tolerance, 0.1);
  pnh_.param("max_tip_age", max_tip_age, 1.0);
  // a camera that stamps on arrival: pair only tips seen with the arm at rest (tip_pairing.h)
  pnh_.param("pair_at_rest_window", rest_window_, 0.0);
  pnh_.param("pair_at_rest_tolerance", rest_tolerance_, 0.008);
  double estimate_rate = 10.0, diagnostic_period = 1.0;
  pnh_.param("estimate_rate", estimate_rate, 10.0);
  pnh_.param("diagnostic_period", diagnostic_period, 1.0);
  try {
    command_source_ = commandSourceFromName(command_source);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(e.what());
  }
  if (!(pairing_tolerance > 0) || !(max_tip_age > 0) || !(estimate_rate > 0) || !(diagnostic_period > 0)) {
    throw std::runtime_error(
        "'~pairing_tolerance', '~max_tip_age', '~estimate_rate' and '~diagnostic_period' must be > 0");
  }
  pairing_ = std::make_unique<TipPairing>(command_source_, pairing_tolerance, max_tip_age);
  try {
    pairing_->setRestWindow(rest_window_, rest_tolerance_);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("'~pair_at_rest_window' / '~pair_at_rest_tolerance': ") + e.what());
  }
  estimate_period_ = 1.0 / estimate_rate;

  // The updater's values: the ~parameters of the dynamic_reconfigure config (cfg/Updater.cfg
  // names and defaults); the server then starts from them.
  tbnpb_learning::UpdaterConfig rc = tbnpb_learning::UpdaterConfig::__getDefault__();
  rc.__fromServer__(pnh_);
  try {
    updater_config_ = fromReconfigure(rc);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("updater parameters: ") + e.what());
  }

  std::shared_ptr<const TbnpbModel> model;
  try {
    model = std::make_shared<const TbnpbModel>(loadModel(model_path_));
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("cannot load the model: ") + e.what());
  }
  std::vector<std::string> names;
  if (pnh_.getParam("joint_names", names)) {
    if (static_cast<int>(names.size()) != model->dimU()) {
      throw std::runtime_error("'~joint_names' has " + std::to_string(names.size()) + " names, the model's dim(u) is " +
                               std::to_string(model->dimU()));
    }
    TbnpbModel named = *model;
    named.joint_names = names;
    model = std::make_shared<const TbnpbModel>(std::move(named));
  }
  if (model->joint_names.empty()) {
    throw std::runtime_error("model " + model_path_ +
                             " has no joint names: set '~joint_names' (or train with --joint-names)");
  }
  if (pnh_.hasParam("continuous_joints") && !pnh_.getParam("continuous_joints", continuous_joints_)) {
    throw std::runtime_error("'~continuous_joints' must be a list of joint names");
  }
  for (const auto& c : continuous_joints_) {
    if (std::find(model->joint_names.begin(), model->joint_names.end(), c) == model->joint_names.end()) {
      throw std::runtime_error("'~continuous_joints': " + c + " is not a joint of the model");
    }
  }
  VectorD p0 = initialP(*model);
  model_mtime_ = modificationTime(model_path_);
  if (state_path_.empty()) {
    state_file_status_ = "no ~state_path: p is not kept across restarts";
  } else {
    const StateFile::Loaded saved = StateFile(state_path_).load(model->dimP());
    if (saved.status == StateFile::Status::kLoaded) {
      p0 = saved.record.p;
      state_file_status_ = "p resumed from " + state_path_;
      ROS_INFO_NAMED("tbnpb_learning", "resuming p from %s", state_path_.c_str());
    } else if (saved.status == StateFile::Status::kAbsent) {
      state_file_status_ = "no state file yet at " + state_path_ + ": p started afresh";
    } else {
      state_file_refused_ = true;
      state_file_status_ = "refused at start-up (" + saved.why + "): p started afresh";
      ROS_WARN_NAMED("tbnpb_learning", "ignoring the state file: %s; starting afresh", saved.why.c_str());
    }
  }
  state_pub_ = nh_.advertise<tbnpb_msgs::GraspingState>("grasping_state", 1, true);
  estimate_pub_ = nh_.advertise<geometry_msgs::PointStamped>("estimated_tool_tip", 10);
  marker_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("markers", 1);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    installModel(model, p0);
  }

  reconfigure_server_ =
      std::make_unique<dynamic_reconfigure::Server<tbnpb_learning::UpdaterConfig>>(reconfigure_mutex_, pnh_);
  {
    boost::recursive_mutex::scoped_lock lock(reconfigure_mutex_);
    reconfigure_server_->updateConfig(rc);
  }
  reconfigure_server_->setCallback([this](tbnpb_learning::UpdaterConfig& c, uint32_t l) { reconfigure(c, l); });

  joint_state_ack_ = tbnpb_common::LockStepAcker(nh_, "joint_states");
  tip_ack_ = tbnpb_common::LockStepAcker(nh_, "tip");
  if (command_source_ == CommandSource::kJointStates) {
    // no Nagle delay: in lock step the simulator waits for each joint state and tip to be processed
    command_sub_ =
        nh_.subscribe("joint_states", 10, &LearningNode::onJointState, this, ros::TransportHints().tcpNoDelay());
  } else {
    command_ack_ = tbnpb_common::LockStepAcker(nh_, "command");
    command_sub_ = nh_.subscribe("command", 10, &LearningNode::onCommand, this, ros::TransportHints().tcpNoDelay());
  }
  tip_sub_ = nh_.subscribe("tool_tip/measured", 10, &LearningNode::onTip, this, ros::TransportHints().tcpNoDelay());
  estimate_srv_ = pnh_.advertiseService("estimate", &LearningNode::estimate, this);
  update_srv_ = pnh_.advertiseService("update", &LearningNode::update, this);
  set_pb_srv_ = pnh_.advertiseService("set_parametric_bias", &LearningNode::setParametricBias, this);
  info_srv_ = pnh_.advertiseService("get_model_info", &LearningNode::getModelInfo, this);
  save_srv_ = pnh_.advertiseService("save_state", &LearningNode::saveState, this);
  train_server_ = std::make_unique<actionlib::SimpleActionServer<tbnpb_msgs::TrainAction>>(
      pnh_, "train", [this](const tbnpb_msgs::TrainGoalConstPtr& g) { train(g); }, false);
  train_server_->start();

  diag_.setHardwareID(ros::this_node::getName());
  diag_.add("tool tips", this, &LearningNode::diagnoseTips);
  diag_.add(command_source_ == CommandSource::kJointStates ? "joint states" : "commands", this,
            &LearningNode::diagnoseCommands);
  diag_.add("model and grasping state", this, &LearningNode::diagnoseModel);
  diag_last_ = Clock::now();
  // forced on a wall timer: the updater's own schedule is in ROS time, which stops with /clock
  diag_timer_ = nh_.createWallTimer(ros::WallDuration(diagnostic_period),
                                    [this](const ros::WallTimerEvent&) { diag_.force_update(); });
  ROS_INFO_NAMED("tbnpb_learning", "model %s: dim(u) %d, dim(p) %d, %d trained states; pairing tips with %s",
                 model_path_.c_str(), model->dimU(), model->dimP(), model->pbTable().size(),
                 commandSourceName(command_source_));
}

LearningNode::~LearningNode() {
  if (train_server_) train_server_->shutdown();
  std::lock_guard<std::mutex> lock(mutex_);
  persistState();
}

VectorD LearningNode::initialP(const TbnpbModel& model) const {
  std::string label;
  pnh_.param<std::string>("initial_label", label, "");
  std::vector<double> p;
  if (pnh_.getParam("initial_p", p)) {
    if (static_cast<int>(p.size()) != model.dimP() || !toVector(p).allFinite()) {
      throw std::runtime_error("'~initial_p' needs " + std::to_string(model.dimP()) + " finite values");
    }
    return toVector(p);
  }
  if (!label.empty()) {
    const int k = model.pbTable().find(label);
    if (k < 0) throw std::runtime_error("'~initial_label' " + label + " is not a trained state of the model");
    return model.pbTable().values.col(k);
  }
  // No hint: the centre of the trained states.
  if (model.pbTable().size() > 0) return model.pbTable().values.rowwise().mean();
  return VectorD::Zero(model.dimP());
}

void LearningNode::installModel(std::shared_ptr<const TbnpbModel> model, const VectorD& p0) {
  std::unique_ptr<GraspingStateUpdater> next = std::make_unique<GraspingStateUpdater>(*model, p0, updater_config_);
  if (updater_ && updater_->model().dimU() == model->dimU()) {
    for (size_t i = 0; i < updater_->bufferU().size(); ++i) next->add(updater_->bufferU()[i], updater_->bufferX()[i]);
  }
  // (the wrap's centres: the new model's training mean of u)
  wrap_ = JointWrap::fromNames(model->joint_names, continuous_joints_, model->normalization().input_mean);
  pairing_->setRestWindow(rest_window_, rest_tolerance_, wrap_);
  model_ = std::move(model);
  updater_ = std::move(next);
  publishState();
}

bool LearningNode::commandFromNames(const std::vector<std::string>& names, const std::vector<double>& positions,
                                    VectorD& u, std::string& why, InputError* error) const {
  InputError e = InputError::kNone;
  if (names.size() != positions.size()) {
    why = std::to_string(names.size()) + " names for " + std::to_string(positions.size()) + " positions";
    e = InputError::kSize;
  }
  const auto& want = model_->joint_names;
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

void LearningNode::refuseCommand(InputError error, const std::string& why) {
  ++commands_.refused;
  commands_.last_refusal = why;
  if (error == InputError::kSize) ++commands_size_;
  if (error == InputError::kMissingJoint) ++commands_missing_joint_;
  if (error == InputError::kNonFinite) ++commands_non_finite_;
}

void LearningNode::refuseTip(uint64_t& counter, const std::string& why) {
  ++counter;
  ++tips_.refused;
  tips_.last_refusal = why;
  ROS_WARN_THROTTLE_NAMED(5.0, "tbnpb_learning", "ignoring a tip: %s", why.c_str());
}

void LearningNode::refuseCall(const char* service, const std::string& why) {
  ++refused_calls_;
  last_refused_call_ = std::string(service) + ": " + why;
}

void LearningNode::onJointState(const sensor_msgs::JointState::ConstPtr& msg) {
  tbnpb_common::LockStepAcker::Scope processed(joint_state_ack_, msg->header.stamp);
  std::lock_guard<std::mutex> lock(mutex_);
  VectorD u;
  std::string why;
  InputError error;
  if (!commandFromNames(msg->name, msg->position, u, why, &error)) {
    // Joint states from other sources (grippers, head) may come without the arm: only complain
    // about messages that name some of our joints.
    if (error != InputError::kMissingJoint ||
        std::find_first_of(msg->name.begin(), msg->name.end(), model_->joint_names.begin(),
                           model_->joint_names.end()) != msg->name.end()) {
      ++commands_.received;
      commands_.last = Clock::now();
      refuseCommand(error, why);
      ROS_WARN_THROTTLE_NAMED(5.0, "tbnpb_learning", "ignoring a joint state: %s", why.c_str());
    } else {
      ++joint_states_foreign_;
    }
    return;
  }
  ++commands_.received;
  commands_.last = Clock::now();
  u = wrap_.wrap(u);  // a real PR2's continuous joints, unwrapped, into the trained range
  // (the estimates' period by the joint states' stamps: in lock step /clock may lag them)
  const ros::Time stamp = msg->header.stamp.isZero() ? ros::Time::now() : msg->header.stamp;
  if (onCommandVector(stamp, u, stamp)) processed.passOn("estimated_tip");
}

void LearningNode::onCommand(const trajectory_msgs::JointTrajectory::ConstPtr& msg) {
  // lock step: a command passed on by the controller is paired before simulated time goes on
  tbnpb_common::LockStepAcker::Scope processed(command_ack_, msg->header.stamp);
  std::lock_guard<std::mutex> lock(mutex_);
  ++commands_.received;
  commands_.last = Clock::now();
  if (msg->points.empty()) {
    ++commands_empty_;
    ++commands_.refused;
    commands_.last_refusal = "a trajectory without points";
    ROS_WARN_THROTTLE_NAMED(5.0, "tbnpb_learning", "ignoring a trajectory without points");
    return;
  }
  VectorD u;
  std::string why;
  InputError error;
  if (!commandFromNames(msg->joint_names, msg->points.back().positions, u, why, &error)) {
    refuseCommand(error, why);
    ROS_WARN_THROTTLE_NAMED(5.0, "tbnpb_learning", "ignoring a command: %s", why.c_str());
    return;
  }
  const ros::Time start = msg->header.stamp.isZero() ? ros::Time::now() : msg->header.stamp;
  // (in lock step the estimates' period by the commands' stamps: /clock may lag them)
  const ros::Time now = command_ack_.enabled() && !msg->header.stamp.isZero() ? start : ros::Time::now();
  if (onCommandVector(start + msg->points.back().time_from_start, u, now)) processed.passOn("estimated_tip");
}

bool LearningNode::onCommandVector(const ros::Time& stamp, const VectorD& u, const ros::Time& now) {
  pairing_->addCommand(stamp.toSec(), u);
  ++commands_.used;
  if (now >= last_estimate_pub_ && (now - last_estimate_pub_).toSec() < estimate_period_ &&
      !last_estimate_pub_.isZero())
    return false;
  last_estimate_pub_ = now;
  // the tip, and dx/dp in the same pass where rviz is shown the estimate's confidence
  const MatrixD* cov = marker_pub_.getNumSubscribers() > 0 ? fitCovariance() : nullptr;
  MatrixD jp;
  const VectorD x = updater_->model().estimate(u, updater_->p(), nullptr, cov ? &jp : nullptr);
  geometry_msgs::PointStamped out;
  out.header.stamp = stamp;
  out.header.frame_id = model_->frame_id;
  out.point.x = x[0];
  out.point.y = x[1];
  out.point.z = x[2];
  estimate_pub_.publish(out);
  publishMarkers(x, cov ? MatrixD(jp * *cov * jp.transpose()) : MatrixD(), have_measured_ ? &last_measured_ : nullptr);
  return true;
}

bool LearningNode::toModelFrame(const geometry_msgs::PointStamped& in, VectorD& x, std::string& why) const {
  geometry_msgs::PointStamped p = in;
  if (!in.header.frame_id.empty() && in.header.frame_id != model_->frame_id) {
    try {
      p = tf_buffer_.transform(in, model_->frame_id, ros::Duration(0.05));
    } catch (const tf2::TransformException& e) {
      why = "cannot transform the tip from '" + in.header.frame_id + "' to '" + model_->frame_id + "': " + e.what();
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

void LearningNode::onTip(const geometry_msgs::PointStamped::ConstPtr& msg) {
  // acknowledged once the sample is in the buffer and p updated, or the tip refused
  tbnpb_common::LockStepAcker::Scope processed(tip_ack_, msg->header.stamp);
  VectorD x;
  std::string why;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++tips_.received;
    tips_.last = Clock::now();
    if (!std::isfinite(msg->point.x) || !std::isfinite(msg->point.y) || !std::isfinite(msg->point.z)) {
      return refuseTip(tips_non_finite_, "the tip contains NaN or Inf");
    }
    const ros::Time stamp = msg->header.stamp.isZero() ? ros::Time::now() : msg->header.stamp;
    const TipPairing::Result paired = pairing_->pair(stamp.toSec(), ros::Time::now().toSec());
    switch (paired.refusal) {
      case TipPairing::Refusal::kNone:
        break;
      case TipPairing::Refusal::kNotNewer:
        return refuseTip(tips_not_newer_, paired.why);
      case TipPairing::Refusal::kStale:
        return refuseTip(tips_stale_, paired.why);
      case TipPairing::Refusal::kUnpaired:
        return refuseTip(tips_unpaired_, paired.why);
      case TipPairing::Refusal::kMoving:
        return refuseTip(tips_moving_, paired.why);
    }
    if (!toModelFrame(*msg, x, why)) {
      return refuseTip(tips_tf_, why);
    }
    pairing_->accept(stamp.toSec());
    ++tips_.used;
    last_measured_ = x;
    have_measured_ = true;
    const GraspingStateUpdater::Outcome out = updater_->offer(paired.u, x);
    if (out.change_detected) {
      ROS_INFO_NAMED("tbnpb_learning",
                     "grasp change detected: the new tip is %.0f mm from the estimate; %d samples of the old grasp "
                     "dropped, %d kept",
                     1e3 * out.prediction_error, out.dropped, updater_->buffered());
    }
    if (out.collected) {
      ++samples_collected_;
      ROS_DEBUG_NAMED("tbnpb_learning", "sample %d collected%s: residual %.1f -> %.1f mm", updater_->buffered(),
                      out.updated ? ", p updated" : "", 1e3 * out.loss_before, 1e3 * out.loss_after);
      publishState(stamp);
      processed.passOn("grasping_state");
      if (out.updated) {
        persistState();
        saveAdaptedModel();
      }
    }
  }
}

void LearningNode::publishState(const ros::Time& stamp) {
  tbnpb_msgs::GraspingState s;
  s.header.stamp = stamp.isZero() ? ros::Time::now() : stamp;
  s.header.frame_id = model_->frame_id;
  s.p = toStd(updater_->p());
  const auto nearest = model_->pbTable().nearest(updater_->p());
  s.nearest_label = nearest.first >= 0 ? model_->pbTable().labels[static_cast<size_t>(nearest.first)] : "";
  s.nearest_distance = nearest.second;
  s.buffered_samples = static_cast<uint32_t>(updater_->buffered());
  s.buffer_capacity = static_cast<uint32_t>(updater_->config().n_max);
  s.updater_active = updater_->active();
  s.update_mode = updateModeName(updater_->config().mode);
  s.update_count = static_cast<uint32_t>(updater_->updateCount());
  s.mean_residual = updater_->meanResidual();
  s.grasp_changes = static_cast<uint32_t>(updater_->changesDetected());
  s.samples_collected = samples_collected_;
  const MatrixD& cov = updater_->pCovariance();  // empty unless the last fit was gauss_newton's
  if (cov.size() > 0) {
    s.p_covariance.assign(cov.data(), cov.data() + cov.size());  // symmetric: either order
  }
  state_pub_.publish(s);
}

bool LearningNode::persistState() {
  if (state_path_.empty() || !updater_) return true;
  try {
    StateFile(state_path_).save({model_path_, updater_->p()});
    state_save_error_.clear();
    state_file_refused_ = false;  // written over with a good one
    return true;
  } catch (const std::exception& e) {
    state_save_error_ = e.what();
    ROS_WARN_THROTTLE_NAMED(10.0, "tbnpb_learning", "cannot save the state: %s", e.what());
    return false;
  }
}

// In mode W the updater changes the weights: the model with them goes to ~adapted_model_path
// (atomically), so a controller reading that file follows the adapted network.
void LearningNode::saveAdaptedModel() {
  if (adapted_model_path_.empty() || !updater_ || updater_->config().mode != UpdateMode::kW) return;
  try {
    saveModel(updater_->model(), adapted_model_path_);
  } catch (const std::exception& e) {
    ROS_WARN_THROTTLE_NAMED(10.0, "tbnpb_learning", "cannot save the adapted model: %s", e.what());
  }
}

// The Gauss-Newton fit's covariance of p, or null without one (the SGD modes, or too few samples
// for a fit). The predicted tip's covariance is J_p Sigma_p J_p^T.
const MatrixD* LearningNode::fitCovariance() const {
  const MatrixD& cov = updater_->pCovariance();
  return cov.rows() == updater_->model().dimP() && cov.allFinite() ? &cov : nullptr;
}

void LearningNode::publishMarkers(const VectorD& estimated, const MatrixD& tip_cov, const VectorD* measured) {
  if (marker_pub_.getNumSubscribers() == 0) return;
  visualization_msgs::MarkerArray arr;
  auto sphere = [&](int id, const VectorD& x, float r, float g, float b) {
    visualization_msgs::Marker m;
    m.header.frame_id = model_->frame_id;
    m.header.stamp = ros::Time();
    m.ns = "tbnpb_tool_tip";
    m.id = id;
    m.type = visualization_msgs::Marker::SPHERE;
    m.pose.position.x = x[0];
    m.pose.position.y = x[1];
    m.pose.position.z = x[2];
    m.pose.orientation.w = 1.0;
    m.scale.x = m.scale.y = m.scale.z = 0.04;
    m.color.r = r;
    m.color.g = g;
    m.color.b = b;
    m.color.a = 0.9f;
    return m;
  };
  arr.markers.push_back(sphere(0, estimated, 0.1f, 0.8f, 0.2f));  // estimated: green
  if (measured) {
    arr.markers.push_back(sphere(1, *measured, 0.9f, 0.2f, 0.1f));  // measured: red
    visualization_msgs::Marker line = sphere(2, estimated, 1.0f, 1.0f, 0.2f);
    line.type = visualization_msgs::Marker::LINE_LIST;  // the residual
    line.pose.position.x = line.pose.position.y = line.pose.position.z = 0;
    line.scale.x = 0.006;
    geometry_msgs::Point a, b;
    a.x = estimated[0];
    a.y = estimated[1];
    a.z = estimated[2];
    b.x = (*measured)[0];
    b.y = (*measured)[1];
    b.z = (*measured)[2];
    line.points = {a, b};
    arr.markers.push_back(line);
  }
  // the confidence of the estimate: the 2-sigma ellipsoid of J_p Sigma_p J_p^T around it
  // (translucent green; removed when the updater gives no covariance)
  visualization_msgs::Marker ell = sphere(3, estimated, 0.1f, 0.8f, 0.2f);
  ell.color.a = 0.3f;
  if (tip_cov.rows() == 3 && tip_cov.cols() == 3) {
    const Eigen::Matrix3d c3 = tip_cov;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(c3);
    Eigen::Matrix3d axes = eig.eigenvectors();
    if (axes.determinant() < 0) axes.col(2) = -axes.col(2);  // a rotation
    const Eigen::Quaterniond q(axes);
    ell.pose.orientation.x = q.x();
    ell.pose.orientation.y = q.y();
    ell.pose.orientation.z = q.z();
    ell.pose.orientation.w = q.w();
    const Eigen::Vector3d sd = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
    // diameters of 2 sigma each way; at least 2 mm so that rviz draws it
    ell.scale.x = std::max(4.0 * sd[0], 0.002);
    ell.scale.y = std::max(4.0 * sd[1], 0.002);
    ell.scale.z = std::max(4.0 * sd[2], 0.002);
  } else {
    ell.action = visualization_msgs::Marker::DELETE;
  }
  arr.markers.push_back(ell);
  marker_pub_.publish(arr);
}

bool LearningNode::estimate(tbnpb_msgs::EstimateToolTip::Request& req, tbnpb_msgs::EstimateToolTip::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  try {
    const VectorD u = toVector(req.u);
    const VectorD p = req.p.empty() ? updater_->p() : toVector(req.p);
    // the covariance is the fit's: of the node's p, not of one given in the request
    const MatrixD* cov = req.p.empty() ? fitCovariance() : nullptr;
    MatrixD j, jp;
    const VectorD x = updater_->model().estimate(u, p, &j, cov ? &jp : nullptr);
    if (cov) {
      const MatrixD tip_cov = jp * *cov * jp.transpose();
      res.tip_covariance.assign(tip_cov.data(), tip_cov.data() + tip_cov.size());  // symmetric: either order
    }
    res.success = true;
    res.tip.x = x[0];
    res.tip.y = x[1];
    res.tip.z = x[2];
    res.frame_id = model_->frame_id;
    res.jacobian.resize(static_cast<size_t>(j.size()));
    for (Eigen::Index r = 0; r < j.rows(); ++r)
      for (Eigen::Index c = 0; c < j.cols(); ++c) res.jacobian[static_cast<size_t>(r * j.cols() + c)] = j(r, c);
    res.p = toStd(p);
  } catch (const std::invalid_argument& e) {
    res.success = false;
    res.message = e.what();
    refuseCall("estimate", res.message);
  }
  return true;
}

bool LearningNode::update(tbnpb_msgs::UpdateGraspingState::Request& req,
                          tbnpb_msgs::UpdateGraspingState::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  // Check every sample first, so a bad request changes nothing.
  std::vector<VectorD> us, xs;
  for (size_t i = 0; i < req.samples.size(); ++i) {
    const auto& s = req.samples[i];
    VectorD u;
    std::string why;
    const bool named = !s.joint_names.empty();
    if (named && !commandFromNames(s.joint_names, s.u, u, why)) {
      // why is set
    } else if (!named && static_cast<int>(s.u.size()) != model_->dimU()) {
      why = "u has " + std::to_string(s.u.size()) + " values, the model takes " + std::to_string(model_->dimU());
    } else {
      if (!named) u = toVector(s.u);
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
      refuseCall("update", res.message);
      res.p = toStd(updater_->p());
      res.loss_before = res.loss_after = updater_->meanResidual();
      res.buffered_samples = static_cast<uint32_t>(updater_->buffered());
      return true;
    }
  }
  if (req.reset) updater_->reset();
  for (size_t i = 0; i < us.size(); ++i) updater_->add(us[i], xs[i]);
  res.loss_before = res.loss_after = updater_->meanResidual();
  if (req.run_update) {
    if (updater_->buffered() == 0) {
      res.success = false;
      res.message = "no update: the buffer is empty";
      refuseCall("update", res.message);
    } else {
      const auto out = updater_->update();
      res.loss_before = out.loss_before;
      res.loss_after = out.loss_after;
      res.success = true;
      persistState();
      saveAdaptedModel();
    }
  } else {
    res.success = true;
  }
  if (res.success) {
    res.message = std::to_string(us.size()) + " samples added" + (req.reset ? " after a reset" : "") +
                  (req.run_update ? ", updated" : "");
  }
  res.p = toStd(updater_->p());
  res.buffered_samples = static_cast<uint32_t>(updater_->buffered());
  publishState();
  return true;
}

bool LearningNode::setParametricBias(tbnpb_msgs::SetParametricBias::Request& req,
                                     tbnpb_msgs::SetParametricBias::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  VectorD p;
  if (!req.p.empty()) {
    p = toVector(req.p);
  } else if (!req.label.empty()) {
    const int k = model_->pbTable().find(req.label);
    if (k < 0) {
      res.success = false;
      std::string known;
      for (const auto& l : model_->pbTable().labels) known += (known.empty() ? "" : ", ") + l;
      res.message = "unknown label '" + req.label + "' (trained: " + known + ")";
      refuseCall("set_parametric_bias", res.message);
      res.p = toStd(updater_->p());
      return true;
    }
    p = model_->pbTable().values.col(k);
  } else {
    res.success = false;
    res.message = "give p or a label";
    refuseCall("set_parametric_bias", res.message);
    res.p = toStd(updater_->p());
    return true;
  }
  try {
    updater_->setP(p);
  } catch (const std::invalid_argument& e) {
    res.success = false;
    res.message = e.what();
    refuseCall("set_parametric_bias", res.message);
    res.p = toStd(updater_->p());
    return true;
  }
  if (req.clear_buffer) updater_->clearBuffer();
  res.success = true;
  res.message = req.p.empty() ? "p set from " + req.label : "p set";
  res.p = toStd(updater_->p());
  persistState();
  publishState();
  return true;
}

bool LearningNode::getModelInfo(tbnpb_msgs::GetModelInfo::Request&, tbnpb_msgs::GetModelInfo::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  const TbnpbModel& m = *model_;
  res.success = true;
  res.model_path = model_path_;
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

bool LearningNode::saveState(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (state_path_.empty()) {
    res.success = false;
    res.message = "no '~state_path' parameter: nowhere to save";
    refuseCall("save_state", res.message);
    return true;
  }
  res.success = persistState();
  res.message = res.success ? "state saved to " + state_path_ : "cannot save the state: " + state_save_error_;
  if (!res.success) refuseCall("save_state", state_save_error_);
  return true;
}

void LearningNode::train(const tbnpb_msgs::TrainGoalConstPtr& goal) {
  tbnpb_msgs::TrainResult result;
  auto abort = [&](const std::string& why) {
    result.success = false;
    result.message = why;
    ROS_WARN_NAMED("tbnpb_learning", "training aborted: %s", why.c_str());
    {
      std::lock_guard<std::mutex> lock(mutex_);
      refuseCall("train", why);
    }
    train_server_->setAborted(result, why);
  };
  if (goal->dataset_paths.empty()) return abort("no dataset_paths");
  if (goal->output_path.empty()) return abort("no output_path");
  TrainerConfig cfg;
  if (goal->epochs > 0) cfg.epochs = static_cast<int>(goal->epochs);
  if (goal->batch_size > 0) cfg.batch_size = static_cast<int>(goal->batch_size);
  if (goal->learning_rate > 0) cfg.learning_rate = goal->learning_rate;
  if (goal->seed > 0) cfg.seed = goal->seed;
  if (!std::isfinite(goal->learning_rate) || goal->learning_rate < 0) return abort("learning_rate must be >= 0");
  const std::string why = cfg.validate();
  if (!why.empty()) return abort(why);
  try {
    Dataset data;
    for (const auto& p : goal->dataset_paths) data.append(readDataset(p));
    auto feedback = [&](const EpochReport& e) {
      if (train_server_->isPreemptRequested() || !ros::ok()) return false;
      tbnpb_msgs::TrainFeedback fb;
      fb.epoch = static_cast<uint32_t>(e.epoch);
      fb.epochs = static_cast<uint32_t>(e.epochs);
      fb.loss = e.train_error;
      fb.validation_loss = e.validation_error;
      fb.eta = e.seconds / e.epoch * (e.epochs - e.epoch);
      train_server_->publishFeedback(fb);
      return true;
    };
    TrainResult r = goal->fine_tune_from.empty() ? tbnpb::train(data, cfg, feedback)
                                                 : fineTune(loadModel(goal->fine_tune_from), data, cfg, feedback);
    if (r.stopped) {
      result.success = false;
      result.message = "preempted after " + std::to_string(r.curve.size()) + " epochs; nothing written";
      train_server_->setPreempted(result, result.message);
      return;
    }
    r.model.metadata["epochs"] = std::to_string(cfg.epochs);
    r.model.metadata["seed"] = std::to_string(cfg.seed);
    r.model.metadata["final_train_error_m"] = std::to_string(r.final_train_error);
    if (!goal->fine_tune_from.empty()) r.model.metadata["fine_tuned_from"] = goal->fine_tune_from;
    saveModel(r.model, goal->output_path);
    result.final_loss = r.final_train_error;
    result.dim_p = static_cast<uint32_t>(r.model.dimP());
    result.labels = r.model.pbTable().labels;
    for (int k = 0; k < r.model.pbTable().size(); ++k)
      for (int i = 0; i < r.model.dimP(); ++i) result.pb_table.push_back(r.model.pbTable().values(i, k));
    result.model_path = goal->output_path;
    std::string swapped;
    if (goal->output_path == model_path_) {
      // Swap the new model in: estimates never see half a model.
      auto next = std::make_shared<const TbnpbModel>(std::move(r.model));
      std::lock_guard<std::mutex> lock(mutex_);
      const VectorD p = updater_->p().size() == next->dimP() ? updater_->p() : initialP(*next);
      installModel(next, p);
      model_mtime_ = modificationTime(model_path_);
      swapped = "; now in use";
    }
    result.success = true;
    result.message = "trained on " + std::to_string(data.size()) + " samples, mean error " +
                     std::to_string(1e3 * result.final_loss) + " mm, written to " + goal->output_path + swapped;
    train_server_->setSucceeded(result, result.message);
  } catch (const std::exception& e) {
    return abort(e.what());
  }
}

UpdaterConfig LearningNode::fromReconfigure(const tbnpb_learning::UpdaterConfig& c) {
  return updaterFromReconfigure(c);
}

void LearningNode::reconfigure(tbnpb_learning::UpdaterConfig& c, uint32_t) {
  try {
    const UpdaterConfig next = fromReconfigure(c);
    std::lock_guard<std::mutex> lock(mutex_);
    updater_->setConfig(next);
    updater_config_ = next;
    publishState();
  } catch (const std::invalid_argument& e) {
    ROS_WARN_NAMED("tbnpb_learning", "rejected updater configuration: %s", e.what());
  }
}

// ---- diagnostics ----

LearningNode::InputCounts::Window LearningNode::InputCounts::window(Clock::time_point now) {
  const Window w{received - reported_received, used - reported_used, refused - reported_refused,
                 received > 0 ? seconds(now - last) : -1};
  reported_received = received;
  reported_used = used;
  reported_refused = refused;
  return w;
}

void LearningNode::InputCounts::add(diagnostic_updater::DiagnosticStatusWrapper& stat, const Window& w, double period,
                                    const std::string& noun, const char* used_key) const {
  stat.add("rate [Hz]", static_cast<double>(w.received) / period);
  stat.add("age of the last " + noun + " [s]", w.age);
  stat.add("received", received);
  stat.add(used_key, used);
  stat.add("refused", refused);
}

void LearningNode::diagnoseTips(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = Clock::now();
  const double period = std::max(1e-3, seconds(now - diag_last_));
  const InputCounts::Window w = tips_.window(now);
  using diagnostic_msgs::DiagnosticStatus;
  if (tips_.received == 0) {
    stat.summary(DiagnosticStatus::WARN, "no tool tip received yet");
  } else if (w.received > 0 && w.used == 0) {
    stat.summaryf(DiagnosticStatus::ERROR, "all %llu tips since the last report refused (last: %s)",
                  static_cast<unsigned long long>(w.received), tips_.last_refusal.c_str());
  } else if (w.refused > 0) {
    stat.summaryf(DiagnosticStatus::WARN, "%llu of %llu tips since the last report refused (last: %s)",
                  static_cast<unsigned long long>(w.refused), static_cast<unsigned long long>(w.received),
                  tips_.last_refusal.c_str());
  } else if (w.received == 0) {
    stat.summaryf(DiagnosticStatus::OK, "no tip since the last report; the last %.1f s ago", w.age);
  } else {
    stat.summaryf(DiagnosticStatus::OK, "pairing tips at %.1f Hz", static_cast<double>(w.used) / period);
  }
  tips_.add(stat, w, period, "tip", "paired");
  stat.add("refused: not newer than the last", tips_not_newer_);
  stat.add("refused: stale", tips_stale_);
  stat.add("refused: unpaired", tips_unpaired_);
  stat.add("refused: arm moving", tips_moving_);
  stat.add("refused: NaN or Inf", tips_non_finite_);
  stat.add("refused: tf", tips_tf_);
  stat.add("last refusal", tips_.last_refusal);
  stat.add("samples collected", samples_collected_);
  // the rate window: this is the first task of each report
  diag_last_ = now;
  diag_period_ = period;
}

void LearningNode::diagnoseCommands(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = Clock::now();
  const double period = diag_period_;
  const InputCounts::Window w = commands_.window(now);
  const bool joint_states = command_source_ == CommandSource::kJointStates;
  const char* what = joint_states ? "joint state" : "command";
  using diagnostic_msgs::DiagnosticStatus;
  if (commands_.received == 0) {
    stat.summaryf(DiagnosticStatus::WARN, "no %s naming the model's joints received yet", what);
  } else if (w.refused > 0) {
    stat.summaryf(DiagnosticStatus::WARN, "%llu of %llu %ss since the last report refused (last: %s)",
                  static_cast<unsigned long long>(w.refused), static_cast<unsigned long long>(w.received), what,
                  commands_.last_refusal.c_str());
  } else if (joint_states && w.age > pairing_->maxTipAge()) {
    // tips are paired with joint states within ~pairing_tolerance: none can be now
    stat.summaryf(DiagnosticStatus::WARN, "the last joint state is %.1f s old", w.age);
  } else {
    stat.summaryf(DiagnosticStatus::OK, "receiving %ss at %.1f Hz", what, static_cast<double>(w.received) / period);
  }
  stat.add("source", commandSourceName(command_source_));
  commands_.add(stat, w, period, what, "used");
  stat.add("refused: wrong sizes", commands_size_);
  stat.add("refused: a joint missing", commands_missing_joint_);
  stat.add("refused: NaN or Inf", commands_non_finite_);
  if (!joint_states) stat.add("refused: no points", commands_empty_);
  if (joint_states) stat.add("ignored: none of the model's joints", joint_states_foreign_);
  stat.add("last refusal", commands_.last_refusal);
  stat.add("kept for pairing", pairing_->commands());
}

void LearningNode::diagnoseModel(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  std::lock_guard<std::mutex> lock(mutex_);
  const int64_t mtime = modificationTime(model_path_);
  const double file_age = mtime < 0 ? -1
                                    : static_cast<double>(std::chrono::duration_cast<std::chrono::seconds>(
                                                              std::chrono::system_clock::now().time_since_epoch())
                                                              .count() -
                                                          mtime);
  const uint64_t refused = refused_calls_ - reported_refused_calls_;
  using diagnostic_msgs::DiagnosticStatus;
  if (mtime < 0) {
    stat.summaryf(DiagnosticStatus::WARN, "the model file %s is gone (the loaded model is still in use)",
                  model_path_.c_str());
  } else if (mtime != model_mtime_) {
    stat.summaryf(DiagnosticStatus::WARN, "the model file %s changed since it was loaded (the loaded one is in use)",
                  model_path_.c_str());
  } else if (!state_save_error_.empty()) {
    stat.summaryf(DiagnosticStatus::WARN, "cannot save the state: %s", state_save_error_.c_str());
  } else if (state_file_refused_) {
    stat.summaryf(DiagnosticStatus::WARN, "state file %s", state_file_status_.c_str());
  } else if (refused > 0) {
    stat.summaryf(DiagnosticStatus::WARN, "%llu service calls refused since the last report (last: %s)",
                  static_cast<unsigned long long>(refused), last_refused_call_.c_str());
  } else {
    stat.summaryf(DiagnosticStatus::OK, "mode %s, %d samples buffered, %d updates",
                  updateModeName(updater_->config().mode).c_str(), updater_->buffered(), updater_->updateCount());
  }
  stat.add("model file", model_path_);
  stat.add("age of the model file [s]", file_age);
  stat.add("dim(u)", model_->dimU());
  stat.add("dim(p)", model_->dimP());
  stat.add("mode", updateModeName(updater_->config().mode));
  stat.add("updater enabled", updater_->config().enabled);
  stat.add("buffered samples", updater_->buffered());
  stat.add("updates", updater_->updateCount());
  stat.add("grasp changes detected", updater_->changesDetected());
  stat.add("mean residual [m]", updater_->meanResidual());
  stat.add("state file", state_path_);
  stat.add("state file at start-up", state_file_status_);
  stat.add("last state save error", state_save_error_);
  stat.add("refused service calls", refused_calls_);
  stat.add("last refused call", last_refused_call_);
  reported_refused_calls_ = refused_calls_;
}

}  // namespace tbnpb
