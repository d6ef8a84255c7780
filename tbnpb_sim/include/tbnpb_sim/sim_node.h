// SimNode: the ROS node of a physical simulator (pr2_sim, musashi_sim) over the simulators' one
// API (simulation.h), as robot_localization's RosFilter is the one node over its filters. It
// holds what the two share: the run loop and its pacing (~real_time_factor, /clock with
// use_sim_time), what is due when and its publishing (the head camera's cloud, the ground truth,
// the tool's markers), lock step (tbnpb_common/lock_step_link.h), the services ~set_grasp_state,
// ~apply_disturbance, ~reset, ~pause, ~step and ~move_and_settle (each call counted under its
// caller), and the "simulation" diagnostics (sim_diagnostics.h), with the loop's wall-time profile
// (tbnpb_common/wall_profile.h: "profile <part> [s]" and "... count", summed since the start). Each robot's node is an
// adapter deriving from it for what differs: how the state goes out (a JointState, an LCM muscle state) and commands
// come in, the grasps it takes, its own diagnostics.
//
// Parameters  ~robot_description (or robot_description), ~real_time_factor (1; 0 = as fast as
//             possible, with /use_sim_time), ~clock_rate, the state's rate (Options), ~camera_rate,
//             ~ground_truth_rate [Hz], ~camera_width / ~camera_height (640x480 or 320x240),
//             ~camera_noise, ~seed, ~step_duration [s], ~diagnostic_period [s, wall]; lock step's
//             (/tbnpb/lock_step, ~lock_step_timeout, ~lock_step_start_paused)
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/PointStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_srvs/SetBool.h>
#include <std_srvs/Trigger.h>
#include <tbnpb_msgs/ApplyDisturbance.h>
#include <tbnpb_msgs/GraspState.h>
#include <tbnpb_msgs/MoveAndSettle.h>
#include <tbnpb_msgs/SetGraspState.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "tbnpb_common/lock_step_link.h"
#include "tbnpb_common/wall_profile.h"
#include "tbnpb_sim/camera.h"
#include "tbnpb_sim/sim_diagnostics.h"
#include "tbnpb_sim/simulation.h"

namespace tbnpb_sim {

class SimNode {
 public:
  // What differs between the robots beyond the adapters' hooks (the defaults are pr2_sim's).
  struct Options {
    Options(std::string name, std::string state, std::string state_rate_param, std::string cloud_topic,
            std::vector<std::string> takes)
        : name(std::move(name)),
          state(std::move(state)),
          state_rate_param(std::move(state_rate_param)),
          cloud_topic(std::move(cloud_topic)),
          takes(std::move(takes)) {}
    std::string name;                // the node's, in its logs ("pr2_sim")
    std::string state;               // the state's lock-step input ("joint_states")
    std::string state_rate_param;    // the parameter of its rate ("joint_state_rate")
    std::string cloud_topic;         // the head camera's cloud
    std::vector<std::string> takes;  // lock step: what the graph passes on to it (its commands, "push")
    double state_rate = 100;         // [Hz] the state's default rate
    // [s] how early a state counts as due (each node's schedule as the lock-step baselines have it)
    double state_early = 0;
    // a push slipped the grasp when it moved l_tool [m], phi_tool or psi_tool [rad] by more than these
    double slip_l = 0.005, slip_phi = 0.01, slip_psi = std::numeric_limits<double>::infinity();
    bool publish_after_move = false;  // the state at the end of every move_and_settle, not only of a quiet one
  };

  // Reads the parameters the simulators share (throws std::runtime_error with why).
  SimNode(ros::NodeHandle nh, ros::NodeHandle pnh, Options options);
  virtual ~SimNode() = default;
  SimNode(const SimNode&) = delete;
  SimNode& operator=(const SimNode&) = delete;

  // Steps the simulation until shutdown: paced against the wall clock, what is due published (in
  // lock step part by part, each waited for), standing while paused.
  void run();

 protected:
  using Status = diagnostic_updater::DiagnosticStatusWrapper;

  // For the adapter's constructor once it has built `sim` (kept for the node's life): the camera
  // (`camera` at ~camera_width x ~camera_height, seeded by ~seed), the publishers, the services,
  // lock step and the "simulation" diagnostics (after the adapter's own).
  void start(Simulation& sim, CameraParams camera);

  // ---- the adapter's hooks (under mutex() unless said) ----
  // Publishes the state at `now`; returns the stamp it went out with (lock step's). In lock step,
  // it keeps it for republishState().
  virtual ros::Time publishState(const ros::Time& now) = 0;
  // Paused in lock step: the kept state again (the same message); false when there is none.
  virtual bool republishState() = 0;
  // ~set_grasp_state: true and what was set, or false and why.
  virtual bool applyGrasp(const tbnpb_msgs::SetGraspState::Request& req, std::string& message) = 0;
  // ~apply_disturbance's answer to a push that was applied.
  virtual std::string pushMessage(const GraspState& before, const GraspState& after, bool slipped) const = 0;
  // The adapter's values of the "simulation" status (the diagnostics' thread, without mutex()).
  virtual void simulationValues(Status& s, double wall) = 0;
  virtual void afterReset() {}
  virtual bool markersWanted() const { return marker_pub_.getNumSubscribers() > 0; }
  virtual void publishMarkers(const ros::Time& now);  // the tool's
  virtual void publishCloud(const ros::Time& now);    // renders the frame due now

  // ---- for the adapters ----
  ros::NodeHandle& nh() { return nh_; }
  ros::NodeHandle& pnh() { return pnh_; }
  const std::string& urdf() const { return urdf_; }
  int seed() const { return seed_; }
  bool simTime() const { return sim_time_; }
  std::mutex& mutex() { return mutex_; }
  tbnpb_common::LockStepLink* lockStep() { return gate_.get(); }  // null: not in lock step
  diagnostic_updater::Updater& diagnostics() { return diag_; }
  ros::Time stamp() const { return sim_time_ ? ros::Time(1.0 + sim_->time()) : ros::Time::now(); }
  // "simulated time in lock step", "simulated time" or "wall time", for the start's log
  const char* clockName() const;
  DepthCamera& camera() { return *camera_; }
  bool cameraNoise() const { return camera_noise_; }
  double cameraRate() const { return 1.0 / cam_period_; }
  // Publishes `image` as the cloud, stamped `stamp` (any thread).
  sensor_msgs::PointCloud2Ptr sendCloud(const DepthImage& image, const ros::Time& stamp);
  // In simulationValues: the state's rate over the report's window, and the states sent.
  double stateRate(double wall) const { return static_cast<double>(report_states_ - diag_states_) / wall; }
  uint64_t statesSent() const { return report_states_; }

 private:
  // What is due at the current simulated time.
  struct Due {
    bool clock = false, state = false, ground_truth = false, markers = false, cloud = false;
  };
  // camera = false skips the head camera (move_and_settle: frames of a moving tool are not wanted
  // and rendering would dominate the call).
  Due dueNow(bool force, bool camera) const;
  void publishAll(bool force, bool camera = true) { publishDue(dueNow(force, camera)); }
  void publishDue(const Due& due);
  void publishInLockStep(const Due& due, bool push_ended);
  void republish();
  // After a reset, a pause or a synchronous move: pace from here on.
  void restartPacing();

  template <class Req, class Res>
  void serve(const std::string& name, bool (SimNode::*cb)(const Req&, Res&));
  bool setGraspState(const tbnpb_msgs::SetGraspState::Request& req, tbnpb_msgs::SetGraspState::Response& res);
  bool disturb(const tbnpb_msgs::ApplyDisturbance::Request& req, tbnpb_msgs::ApplyDisturbance::Response& res);
  bool reset(const std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res);
  bool pause(const std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res);
  bool step(const std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res);
  bool moveAndSettle(const tbnpb_msgs::MoveAndSettle::Request& req, tbnpb_msgs::MoveAndSettle::Response& res);
  void diagnoseSimulation(Status& stat);

  ros::NodeHandle nh_, pnh_;
  const Options options_;
  std::string urdf_;
  Simulation* sim_ = nullptr;  // the adapter's
  std::unique_ptr<DepthCamera> camera_;
  DepthImage image_;
  std::mutex mutex_;
  bool sim_time_ = false, paused_ = false, camera_noise_ = true;
  int seed_ = 1, width_ = 640, height_ = 480, pending_steps_ = 0;
  double rtf_ = 1.0, state_period_ = 0.01, cam_period_ = 1.0 / 15, gt_period_ = 0.02, step_duration_ = 0.1;
  double clock_period_ = 0.001, next_clock_ = 0, next_state_ = 0, next_cam_ = 0, next_gt_ = 0, next_marker_ = 0;
  using PaceClock = std::chrono::steady_clock;
  PaceClock::time_point pace_wall0_;  // real_time_factor pacing: wall time and sim time it counts from
  double pace_sim0_ = 0;
  ros::Publisher cloud_pub_, tip_pub_, grasp_pub_, clock_pub_, marker_pub_;
  std::vector<ros::ServiceServer> srvs_;
  std::unique_ptr<tbnpb_common::LockStepLink> gate_;  // lock step (null: simulated time waits for nobody)
  bool was_pushing_ = false;                          // the tool was pushed in the last step (run loop only)
  // lock step: the last messages, for republish()
  sensor_msgs::PointCloud2Ptr last_cloud_;
  geometry_msgs::PointStamped last_tip_;
  tbnpb_msgs::GraspState last_grasp_;

  // Where the run loop's wall time goes (the diagnostics' "profile" values; lock_step_profile).
  enum ProfilePart : size_t {
    kPhysics,
    kPublishState,
    kRender,
    kPublishCloud,
    kPublishGroundTruth,
    kPublishMarkers,
    kWaitState,
    kWaitCloud,
    kWaitGroundTruth,
    kWaitDisturbance,
    kPacing
  };
  tbnpb_common::WallProfile profile_{{"physics", "publish state", "render", "publish cloud", "publish ground truth",
                                      "publish markers", "wait state", "wait cloud", "wait ground truth",
                                      "wait disturbance", "pacing"}};

  // diagnostics: counted without mutex_ (a synchronous move holds it for seconds)
  diagnostic_updater::Updater diag_;
  ros::WallTimer diag_timer_;
  SimulationStats sim_stats_;
  std::atomic<uint64_t> states_sent_{0};
  // the diagnostics' thread only: the states at this report and the last, lock-step time-outs then
  uint64_t report_states_ = 0, diag_states_ = 0, diag_lock_step_timeouts_ = 0;
};

// A simulator node's main(): `Node` built from the global and the private handle, run with
// `threads` spinner threads; what it throws is logged as fatal and returns 1.
template <class Node>
int runSimNode(int argc, char** argv, const char* name, int threads) {
  ros::init(argc, argv, name);
  try {
    Node node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::AsyncSpinner spinner(threads);
    spinner.start();
    node.run();
  } catch (const std::exception& e) {
    ROS_FATAL("%s: %s", name, e.what());
    std::fprintf(stderr, "%s: %s\n", name, e.what());
    return 1;
  }
  return 0;
}

}  // namespace tbnpb_sim
