// The learning node: a thin ROS shell over libtbnpb_core that composes its parts. It reads its
// parameters once (LearningOptions), loads the model, and wires the topics and services to
// OnlineUpdate (the pairing of tips with joint states or commands, the updater, ~update,
// dynamic_reconfigure), EstimationServices (~estimate, ~get_model_info, ~set_parametric_bias),
// LearningOutputs (grasping_state, estimated_tool_tip, markers, the state file, ~save_state) and
// LearningDiagnostics (/diagnostics). Its own are the subscriptions, made through lock step's
// layer (tbnpb_common::LockStep, with /tbnpb/lock_step): each input is acknowledged when its
// callback returns, with the estimate or grasping state it published (LearningOutputs'
// PassOnPublishers) passed on.
#pragma once

#include <geometry_msgs/PointStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <tbnpb_common/lock_step.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <memory>

#include "tbnpb_learning/estimation_services.h"
#include "tbnpb_learning/learning_diagnostics.h"
#include "tbnpb_learning/learning_options.h"
#include "tbnpb_learning/learning_outputs.h"
#include "tbnpb_learning/learning_state.h"
#include "tbnpb_learning/online_update.h"

namespace tbnpb {

class LearningNode {
 public:
  // Reads the parameters and loads the model; throws std::runtime_error with the reason when
  // a parameter is missing or wrong or the model cannot be loaded.
  LearningNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~LearningNode();  // saves p to the state file

 private:
  // The inputs.
  void onJointState(const sensor_msgs::JointState::ConstPtr& msg);
  void onCommand(const trajectory_msgs::JointTrajectory::ConstPtr& msg);
  void onTip(const geometry_msgs::PointStamped::ConstPtr& msg);

  LearningOptions options_;
  std::unique_ptr<LearningState> state_;
  std::unique_ptr<LearningOutputs> outputs_;
  std::unique_ptr<OnlineUpdate> update_;
  std::unique_ptr<EstimationServices> estimation_;
  std::unique_ptr<LearningDiagnostics> diagnostics_;
  tbnpb_common::LockStep lock_step_;  // /tbnpb/lock_step
  ros::Subscriber command_sub_, tip_sub_;
  ros::ServiceServer estimate_srv_, update_srv_, set_pb_srv_, info_srv_, save_srv_;
};

}  // namespace tbnpb
