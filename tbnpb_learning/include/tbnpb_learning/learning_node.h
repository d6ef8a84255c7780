// The learning node: a thin ROS shell over libtbnpb_core. Pairs measured tips with the joint
// commands that produced them (TipPairing), feeds the online updater, keeps p in the state file
// (StateFile), publishes the grasping state and the estimated tip, serves estimates, updates and
// training, and reports its inputs and refusals on /diagnostics.
#pragma once

#include <actionlib/server/simple_action_server.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <dynamic_reconfigure/server.h>
#include <geometry_msgs/PointStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_srvs/Trigger.h>
#include <tbnpb_common/lock_step.h>
#include <tbnpb_learning/UpdaterConfig.h>
#include <tbnpb_msgs/EstimateToolTip.h>
#include <tbnpb_msgs/GetModelInfo.h>
#include <tbnpb_msgs/SetParametricBias.h>
#include <tbnpb_msgs/TrainAction.h>
#include <tbnpb_msgs/UpdateGraspingState.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <boost/thread/recursive_mutex.hpp>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

#include "tbnpb_core/model.h"
#include "tbnpb_core/state_file.h"
#include "tbnpb_core/tip_pairing.h"
#include "tbnpb_core/updater.h"

namespace tbnpb {

class LearningNode {
 public:
  // Reads the parameters and loads the model; throws std::runtime_error with the reason when
  // a mandatory parameter is missing or the model cannot be loaded.
  LearningNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~LearningNode();

 private:
  using Clock = std::chrono::steady_clock;  // ages and rates on /diagnostics: runs when /clock stops

  // Why a joint state, command or sample was refused.
  enum class InputError { kNone, kSize, kMissingJoint, kNonFinite };

  // Counts for /diagnostics of one input stream (guarded by mutex_).
  struct InputCounts {
    uint64_t received = 0, used = 0, refused = 0;
    uint64_t reported_received = 0, reported_used = 0, reported_refused = 0;  // at the last report
    Clock::time_point last;                                                   // of the last received
    std::string last_refusal;

    // What came since the last report, and the age [s] of the last received (-1: none yet).
    struct Window {
      uint64_t received, used, refused;
      double age;
    };
    // Closes the report's window at `now`.
    Window window(Clock::time_point now);
    // rate [Hz] (over `period` [s]), "age of the last <noun> [s]", received, `used_key`, refused.
    void add(diagnostic_updater::DiagnosticStatusWrapper& stat, const Window& w, double period, const std::string& noun,
             const char* used_key) const;
  };

  void onJointState(const sensor_msgs::JointState::ConstPtr& msg);
  void onCommand(const trajectory_msgs::JointTrajectory::ConstPtr& msg);
  // The command u of time `stamp` for the pairing, and the estimate of the tip for it (at most one
  // per ~estimate_period of `now`); true when an estimate went out.
  bool onCommandVector(const ros::Time& stamp, const VectorD& u, const ros::Time& now);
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

  // Maps named joint positions onto the model's u; false (and why, and what kind of error)
  // when a joint is missing, the sizes differ or a position is NaN.
  bool commandFromNames(const std::vector<std::string>& names, const std::vector<double>& positions, VectorD& u,
                        std::string& why, InputError* error = nullptr) const;
  // A point in the model frame (tf2 at its stamp); false and why on a tf failure.
  bool toModelFrame(const geometry_msgs::PointStamped& in, VectorD& x, std::string& why) const;
  void installModel(std::shared_ptr<const TbnpbModel> model, const VectorD& p0);
  VectorD initialP(const TbnpbModel& model) const;
  // caller holds mutex_; stamped `stamp` (a tip's, that it follows from), or now when zero
  void publishState(const ros::Time& stamp = ros::Time());
  bool persistState();      // caller holds mutex_; false (state_save_error_ says why) when the write failed
  void saveAdaptedModel();  // caller holds mutex_
  // the estimated tip, its covariance J_p Sigma_p J_p^T (3 x 3; empty: none) and the last measured tip
  void publishMarkers(const VectorD& estimated, const MatrixD& tip_cov,
                      const VectorD* measured);                  // caller holds mutex_
  const MatrixD* fitCovariance() const;                          // caller holds mutex_
  void refuseCommand(InputError error, const std::string& why);  // caller holds mutex_
  void refuseTip(uint64_t& counter, const std::string& why);     // caller holds mutex_
  void refuseCall(const char* service, const std::string& why);  // caller holds mutex_

  // /diagnostics (ros::spin's thread, on a wall timer)
  void diagnoseTips(diagnostic_updater::DiagnosticStatusWrapper& stat);
  void diagnoseCommands(diagnostic_updater::DiagnosticStatusWrapper& stat);
  void diagnoseModel(diagnostic_updater::DiagnosticStatusWrapper& stat);

  ros::NodeHandle nh_, pnh_;
  diagnostic_updater::Updater diag_;
  std::string model_path_, state_path_, adapted_model_path_;
  CommandSource command_source_ = CommandSource::kJointStates;

  mutable std::mutex mutex_;  // guards everything below, and the model swap
  std::shared_ptr<const TbnpbModel> model_;
  std::unique_ptr<GraspingStateUpdater> updater_;
  UpdaterConfig updater_config_;
  std::unique_ptr<TipPairing> pairing_;  // tips with the commands or joint states (ROS time [s])
  // ~continuous_joints (joints of u a real robot reports unwrapped: the PR2's forearm and wrist
  // rolls) and their wrap to within pi of the model's training mean, applied to the joint states' u
  // (not to commands: the controller sends them wrapped; the replay does the same)
  std::vector<std::string> continuous_joints_;
  JointWrap wrap_;
  ros::Time last_estimate_pub_;
  double estimate_period_ = 0.1;
  VectorD last_measured_;
  bool have_measured_ = false;

  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  uint32_t samples_collected_ = 0;  // by the updater since the node started (GraspingState)

  // diagnostics (mutex_)
  InputCounts tips_, commands_;
  uint64_t tips_not_newer_ = 0, tips_stale_ = 0, tips_unpaired_ = 0, tips_non_finite_ = 0, tips_tf_ = 0,
           tips_moving_ = 0;
  double rest_window_ = 0, rest_tolerance_ = 0.008;  // ~pair_at_rest_window [s], ~pair_at_rest_tolerance [rad]
  uint64_t commands_size_ = 0, commands_missing_joint_ = 0, commands_non_finite_ = 0, commands_empty_ = 0;
  uint64_t joint_states_foreign_ = 0;  // naming none of the model's joints (grippers, head): ignored, not refused
  uint64_t refused_calls_ = 0, reported_refused_calls_ = 0;
  std::string last_refused_call_;
  std::string state_file_status_;  // how p started: "resumed from ...", "refused: ...", ...
  bool state_file_refused_ = false;
  std::string state_save_error_;  // of the last save, empty when it went through
  Clock::time_point diag_last_;   // of the last report
  double diag_period_ = 1.0;      // [s] between the last two reports (wall)
  int64_t model_mtime_ = 0;       // [s] of the model file when it was loaded
  ros::Subscriber command_sub_, tip_sub_;
  ros::WallTimer diag_timer_;
  // lock-step simulation (/tbnpb/lock_step); command_ack_ with ~command_source command only
  tbnpb_common::LockStepAcker joint_state_ack_, tip_ack_, command_ack_;
  ros::Publisher state_pub_, estimate_pub_, marker_pub_;
  ros::ServiceServer estimate_srv_, update_srv_, set_pb_srv_, info_srv_, save_srv_;
  std::unique_ptr<actionlib::SimpleActionServer<tbnpb_msgs::TrainAction>> train_server_;
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<tbnpb_learning::UpdaterConfig>> reconfigure_server_;
};

}  // namespace tbnpb
