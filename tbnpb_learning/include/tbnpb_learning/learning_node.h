// The learning node: a thin ROS shell over libtbnpb_core. Pairs measured tips with the joint
// commands that produced them, feeds the online updater, publishes the grasping state and the
// estimated tip, and serves estimates, updates and training.
#pragma once

#include <actionlib/server/simple_action_server.h>
#include <dynamic_reconfigure/server.h>
#include <geometry_msgs/PointStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_srvs/Trigger.h>
#include <tbnpb_learning/UpdaterConfig.h>
#include <tbnpb_msgs/EstimateToolTip.h>
#include <tbnpb_msgs/GetModelInfo.h>
#include <tbnpb_msgs/SetParametricBias.h>
#include <tbnpb_msgs/TrainAction.h>
#include <tbnpb_msgs/UpdateGraspingState.h>
#include <tbnpb_msgs/lock_step.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <boost/thread/recursive_mutex.hpp>
#include <deque>
#include <memory>
#include <mutex>
#include <string>

#include "tbnpb_learning/model.h"
#include "tbnpb_learning/updater.h"

namespace tbnpb {

class LearningNode {
 public:
  // Reads the parameters and loads the model; throws std::runtime_error with the reason when
  // a mandatory parameter is missing or the model cannot be loaded.
  LearningNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~LearningNode();

 private:
  struct TimedCommand {
    ros::Time stamp;
    VectorD u;
  };

  void onJointState(const sensor_msgs::JointState::ConstPtr& msg);
  void onCommand(const trajectory_msgs::JointTrajectory::ConstPtr& msg);
  void onCommandVector(const ros::Time& stamp, const VectorD& u);
  void onTip(const geometry_msgs::PointStamped::ConstPtr& msg);
  bool estimate(tbnpb_msgs::EstimateToolTip::Request& req, tbnpb_msgs::EstimateToolTip::Response& res);
  bool update(tbnpb_msgs::UpdateGraspingState::Request& req, tbnpb_msgs::UpdateGraspingState::Response& res);
  bool setParametricBias(tbnpb_msgs::SetParametricBias::Request& req, tbnpb_msgs::SetParametricBias::Response& res);
  bool getModelInfo(tbnpb_msgs::GetModelInfo::Request& req, tbnpb_msgs::GetModelInfo::Response& res);
  bool saveState(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  void train(const tbnpb_msgs::TrainGoalConstPtr& goal);
  void reconfigure(tbnpb_learning::UpdaterConfig& config, uint32_t level);
  // The updater's values from their dynamic_reconfigure form; throws std::invalid_argument.
  static UpdaterConfig fromReconfigure(const tbnpb_learning::UpdaterConfig& c);

  // Maps named joint positions onto the model's u; false (and why) when a joint is missing.
  bool commandFromNames(const std::vector<std::string>& names, const std::vector<double>& positions, VectorD& u,
                        std::string& why) const;
  // A point in the model frame (tf2 at its stamp); false and why on a tf failure.
  bool toModelFrame(const geometry_msgs::PointStamped& in, VectorD& x, std::string& why) const;
  void installModel(std::shared_ptr<const TbnpbModel> model, const VectorD& p0);
  VectorD initialP(const TbnpbModel& model) const;
  void publishState();                                                     // caller holds mutex_
  void persistState();                                                     // caller holds mutex_
  void saveAdaptedModel();                                                 // caller holds mutex_
  void publishMarkers(const VectorD& estimated, const VectorD* measured);  // caller holds mutex_

  ros::NodeHandle nh_, pnh_;
  std::string model_path_, state_path_, adapted_model_path_, command_source_;
  double pairing_tolerance_ = 0.1, max_tip_age_ = 1.0;

  mutable std::mutex mutex_;  // guards everything below, and the model swap
  std::shared_ptr<const TbnpbModel> model_;
  std::unique_ptr<GraspingStateUpdater> updater_;
  UpdaterConfig updater_config_;
  std::deque<TimedCommand> commands_;
  VectorD last_u_;
  bool have_u_ = false;
  ros::Time last_tip_stamp_, last_estimate_pub_;
  double estimate_period_ = 0.1;
  VectorD last_measured_;
  bool have_measured_ = false;

  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  uint32_t samples_collected_ = 0;  // by the updater since the node started (GraspingState)
  ros::Subscriber command_sub_, tip_sub_;
  tbnpb_msgs::LockStepAcker joint_state_ack_, tip_ack_;  // lock-step simulation (/tbnpb/lock_step)
  ros::Publisher state_pub_, estimate_pub_, marker_pub_;
  ros::ServiceServer estimate_srv_, update_srv_, set_pb_srv_, info_srv_, save_srv_;
  std::unique_ptr<actionlib::SimpleActionServer<tbnpb_msgs::TrainAction>> train_server_;
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<tbnpb_learning::UpdaterConfig>> reconfigure_server_;
};

}  // namespace tbnpb
