#include "tbnpb_learning/learning_node.h"

#include <stdexcept>
#include <string>

#include "tbnpb_core/model_io.h"

namespace tbnpb {

LearningNode::LearningNode(ros::NodeHandle nh, ros::NodeHandle pnh) {
  std::string why;
  options_ = LearningOptions::fromParams(pnh, why);
  if (!why.empty()) throw std::runtime_error(why);
  TbnpbModel loaded;
  try {
    loaded = loadModel(options_.model_path);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("cannot load the model: ") + e.what());
  }
  why = joinErrors(options_.validateFor(loaded));
  if (!why.empty()) throw std::runtime_error(why);
  state_ = std::make_unique<LearningState>(options_.source());
  state_->model = std::make_shared<const TbnpbModel>(options_.named(std::move(loaded)));
  const TbnpbModel& model = *state_->model;
  VectorD p0 = options_.initialP(model);
  const int64_t model_mtime = LearningDiagnostics::modificationTime(options_.model_path);
  outputs_ = std::make_unique<LearningOutputs>(nh, options_, *state_);  // reads the state file
  if (outputs_->resumed()) p0 = *outputs_->resumed();
  update_ = std::make_unique<OnlineUpdate>(pnh, options_, *state_, *outputs_, p0);
  estimation_ = std::make_unique<EstimationServices>(options_, *state_, *outputs_);

  lock_step_ = tbnpb_common::LockStep(nh);
  // no Nagle delay: in lock step the simulator waits for each joint state and tip to be processed
  const ros::TransportHints no_delay = ros::TransportHints().tcpNoDelay();
  if (options_.source() == CommandSource::kJointStates) {
    command_sub_ =
        lock_step_.subscribe(nh, "joint_states", 10, "joint_states", &LearningNode::onJointState, this, no_delay);
  } else {
    command_sub_ = lock_step_.subscribe(nh, "command", 10, "command", &LearningNode::onCommand, this, no_delay);
  }
  tip_sub_ = lock_step_.subscribe(nh, "tool_tip/measured", 10, "tip", &LearningNode::onTip, this, no_delay);
  estimate_srv_ = pnh.advertiseService("estimate", &EstimationServices::estimate, estimation_.get());
  update_srv_ = pnh.advertiseService("update", &OnlineUpdate::update, update_.get());
  set_pb_srv_ = pnh.advertiseService("set_parametric_bias", &EstimationServices::setParametricBias, estimation_.get());
  info_srv_ = pnh.advertiseService("get_model_info", &EstimationServices::getModelInfo, estimation_.get());
  save_srv_ = pnh.advertiseService("save_state", &LearningOutputs::saveState, outputs_.get());

  diagnostics_ = std::make_unique<LearningDiagnostics>(nh, pnh, options_, *state_, *update_, *outputs_, model_mtime);
  ROS_INFO_NAMED("tbnpb_learning", "model %s: dim(u) %d, dim(p) %d, %d trained states; pairing tips with %s",
                 options_.model_path.c_str(), model.dimU(), model.dimP(), model.pbTable().size(),
                 commandSourceName(options_.source()));
}

LearningNode::~LearningNode() {
  if (!state_) return;
  std::lock_guard<std::mutex> lock(state_->mutex);
  if (outputs_) outputs_->persist();
}

void LearningNode::onJointState(const sensor_msgs::JointState::ConstPtr& msg) { update_->jointState(*msg); }

void LearningNode::onCommand(const trajectory_msgs::JointTrajectory::ConstPtr& msg) {
  // a command stamped with the experiment's time starts at its stamp (simulated time stands there)
  update_->command(*msg, lock_step_.enabled());
}

void LearningNode::onTip(const geometry_msgs::PointStamped::ConstPtr& msg) { update_->tip(*msg); }

}  // namespace tbnpb
