// The PR2 + duster simulator without ROS: arm joint control (per-joint PD with the joints'
// effort and velocity limits, or exact kinematic tracking), the ODE duster in the gripper,
// the world (floor, wall, a shelf with objects) and the head depth camera.
#pragma once

#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "tbnpb_sim/camera.h"
#include "tbnpb_sim/duster.h"
#include "tbnpb_sim/robot_model.h"
#include "tbnpb_sim/simulation.h"

namespace tbnpb_sim {

struct SimParams {
  double dt = 0.001;                // physics step [s]
  std::string control_mode = "pd";  // "pd" or "kinematic"
  double pd_bandwidth = 25.0;       // [rad/s] natural frequency of the joint PD loops (critically damped)
  std::vector<std::string> arm_joints = {"r_shoulder_pan_joint", "r_shoulder_lift_joint", "r_upper_arm_roll_joint",
                                         "r_elbow_flex_joint",   "r_forearm_roll_joint",  "r_wrist_flex_joint",
                                         "r_wrist_roll_joint"};
  std::map<std::string, double> initial;  // initial joint positions (others 0)
  std::string tool_frame = "r_gripper_tool_frame";
  std::string camera_frame = "head_mount_kinect_rgb_optical_frame";
  std::string model_frame = "base_link";
  // A "real robot" profile (config/real_profile.yaml gives each value its source): the arm
  // reaches command + offset (a joint's zero where the robot's calibration puts it), with a dead
  // band of backlash.
  std::map<std::string, double> joint_offsets;
  double backlash = 0.0;      // [rad]
  bool scene_objects = true;  // the shelf with objects in front of the robot
  // The load the joint loops hold, as the PR2's arm controllers hold it (PID on the joint error,
  // no gravity feed-forward): a load torque tau [N m] deflects a joint with gains here by
  // (tau + i_term) / p, the integral term (rate i times the error, clamped to +-i_clamp) taking
  // it over with the time constant p / i; while the arm moves, its tracking error winds the
  // integral up, so the arm settles off its command after each move until the integral unwinds.
  // The load: the tool's weight, and the holding torque the counterbalance leaves
  // (counterbalance_residual, along the arm's own gravity torque). No gains: no deflection.
  struct PidGains {
    double p = 0, i = 0, i_clamp = 0;  // [N m/rad], [N m/(rad s)], [N m]
  };
  std::map<std::string, PidGains> pid;
  std::map<std::string, double> counterbalance_residual;  // [N m]
  // The head camera where the robot's calibration puts it: the fixed joint camera_mount_joint on
  // the camera frame's chain moved by camera_mount_xyz [m] and turned by camera_mount_rpy [rad]
  // (roll, pitch, yaw about its parent's axes) against the URDF; the cloud is still published in
  // the URDF's optical frame, so it is off by as much. Empty joint: the URDF's camera.
  std::string camera_mount_joint;
  Eigen::Vector3d camera_mount_xyz = Eigen::Vector3d::Zero(), camera_mount_rpy = Eigen::Vector3d::Zero();
  // [rad] standard deviation of the joint encoders' readings (jointReadings()), a stream seeded
  // by noise_seed.
  double joint_noise = 0.0;
  uint64_t noise_seed = 1;
  // As a real PR2's safety controllers do: a joint stops at the URDF's <safety_controller> soft
  // limit, so a command beyond it is held there (the arm never arrives). Off: the hard limits.
  bool soft_limits = false;
};

// A joint trajectory in the arm's joints: waypoints at times from its start [s].
struct Trajectory {
  std::vector<std::string> joints;
  std::vector<double> times;
  std::vector<std::vector<double>> positions;
};

class Pr2Sim final : public Simulation {
 public:
  Pr2Sim(const RobotModel& model, const SimParams& params, const DusterParams& duster = {},
         const GraspState& grasp = {});

  // Commands. Return false and why for unknown joints, NaN, wrong sizes or times that do not
  // increase; out-of-limit positions are clamped (and *clamped set).
  bool setTrajectory(const Trajectory& t, std::string& why, bool* clamped = nullptr);
  // Stops the arm where it is (a PR2 trajectory controller's answer to an empty trajectory): the
  // trajectory is dropped and every arm joint's command becomes its current position.
  void hold();
  bool setTargets(const std::vector<std::string>& joints, const std::vector<double>& positions, std::string& why,
                  bool* clamped = nullptr);
  // A trajectory of one point at move_time (setTargets: at once).
  bool moveJoints(const std::vector<std::string>& joints, const std::vector<double>& positions, double move_time,
                  std::string& why, bool* clamped) override;
  bool setGrasp(const GraspState& g, std::string& why) override;
  bool push(const Eigen::Vector3d& force_world, double duration, std::string& why) override;
  bool pushing() const override { return duster_.pushing(); }
  void reset() override;

  void step() override;
  double time() const override { return t_; }
  double dt() const override { return params_.dt; }
  // The arm at its targets (within tolerance.position, and half the backlash), every arm joint
  // slower than tolerance.velocity, the trajectory over.
  bool settled(const RestTolerance& tolerance = {}) const override;

  // The measured joint positions (with the load's deflection) and velocities.
  JointPositions positions() const override { return measured(); }
  // What the joint encoders report: positions() with joint_noise (draws one number per joint
  // from the noise stream when joint_noise > 0).
  std::map<std::string, double> jointReadings();
  const std::map<std::string, double>& velocities() const { return qd_; }

  const std::string& rootFrame() const override { return model_.rootLink(); }  // base_footprint
  const std::string& modelFrame() const override { return params_.model_frame; }
  const std::string& cameraFrame() const override { return params_.camera_frame; }
  bool hasLink(const std::string& link) const override { return model_.hasLink(link); }
  Eigen::Isometry3d linkPose(const std::string& link) const override;  // in the URDF root (base_footprint)
  Eigen::Isometry3d modelPose() const { return linkPose(params_.model_frame); }
  Eigen::Vector3d tipInModelFrame() const override;
  GraspState grasp() const override { return duster_.grasp(); }
  const DusterWorld& duster() const { return duster_; }
  std::vector<Capsule> toolShapes() const override { return duster_.shapes(); }
  const RobotModel& model() const { return model_; }
  const SimParams& params() const { return params_; }

  std::vector<Primitive> scene() const override;  // world + robot + tool, in the root frame
  // What the head camera sees, from where the camera is (cameraPose()).
  void render(DepthCamera& camera, DepthImage& out, bool noise = true) const override;
  // The camera's optical frame where it is (camera_mount_*) and where the URDF puts it.
  Eigen::Isometry3d cameraPose() const { return linkPose(params_.camera_frame) * camera_error_; }
  // The load torque on each joint with gains [N m] and its deflection [rad] (SimParams::pid).
  std::map<std::string, double> loadTorques() const;
  std::map<std::string, double> deflections() const;

 private:
  void updateFk();
  double achieved(const std::string& joint, double q_cmd) const;
  // A joint with a load model (SimParams::pid) and its state.
  struct LoadedJoint {
    const JointInfo* joint;
    SimParams::PidGains gains;
    double residual = 0;                                // the counterbalance's [N m]
    std::vector<std::pair<std::string, double>> links;  // with a residual: the links it moves, their masses
    double load = 0, i_term = 0, sag = 0;               // [N m], [N m], [rad]
  };
  // The load torque on a joint now: the tool's weight and the counterbalance's residual.
  double loadOn(const LoadedJoint& l) const;
  // The loaded joints' load, integral term (over dt) and deflection, and q_meas_.
  void updateLoad(double dt);
  const std::map<std::string, double>& measured() const { return loaded_.empty() ? q_ : q_meas_; }
  Eigen::Isometry3d cameraMountError() const;

  RobotModel model_;
  SimParams params_;
  DusterWorld duster_;
  GraspState initial_grasp_;
  std::vector<Primitive> static_scene_;
  std::map<std::string, double> q_, qd_, target_;  // q_: the tracking (PD) state
  std::map<std::string, double> q_meas_;           // with loaded joints: q_ + their deflection
  std::vector<LoadedJoint> loaded_;
  std::mt19937_64 joint_rng_;                                       // the encoders' noise
  Eigen::Isometry3d camera_error_ = Eigen::Isometry3d::Identity();  // true optical frame in the URDF's
  std::map<std::string, double> inertia_;
  std::map<std::string, Eigen::Isometry3d> fk_;
  Trajectory traj_;
  double traj_start_ = 0;
  std::map<std::string, double> traj_from_;
  bool has_traj_ = false;
  double t_ = 0;
};

}  // namespace tbnpb_sim
