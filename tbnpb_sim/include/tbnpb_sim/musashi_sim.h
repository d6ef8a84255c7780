// The MusashiLarm simulator without ROS: the musculoskeletal left arm as rigid bodies in ODE
// (every link below the shoulder a body with the URDF's mass and inertia, every joint an ODE
// hinge with its limits, gravity), moved by muscles (a motor winding a wire in series with a
// quadratic elastic element, pulling along via-point routes), the wrist held by springs, the
// duster held by a compliant hand of springs in the same world (so its weight loads the arm),
// and the head's Astra S depth camera. Commands are muscle lengths, as on the real robot;
// joint angles become muscle lengths through the geometric mapping (JointMuscleMapping).
#pragma once

#include <ode/ode.h>

#include <Eigen/Geometry>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "tbnpb_kinematics/tree_kinematics.h"
#include "tbnpb_musashi/muscles.h"
#include "tbnpb_sim/camera.h"
#include "tbnpb_sim/duster.h"
#include "tbnpb_sim/robot_model.h"
#include "tbnpb_sim/simulation.h"

namespace tbnpb_sim {

struct MusashiParams {
  double dt = 0.001;  // physics step [s]
  // The commanded joints (dim(u) = 5); the others are held by springs.
  std::vector<std::string> commanded_joints = {"l_shoulder_p_joint", "l_shoulder_r_joint", "l_shoulder_y_joint",
                                               "l_elbow_p_joint", "l_elbow_y_joint"};
  std::vector<std::string> spring_joints = {"l_wrist_r_joint", "l_wrist_p_joint"};
  double spring_stiffness = 8.0;  // [N m / rad] of the wrist's springs: a few degrees of sag under the tool
  double spring_damping = 0.06;   // [N m s / rad]
  // Initial commanded posture (joints not named at 0); the arm starts there, muscles at the
  // mapping's lengths.
  std::map<std::string, double> initial;
  tbnpb_musashi::MuscleParams muscle;
  std::string tool_frame = "l_hand_tool_frame";
  std::string camera_frame = "head_camera_depth_optical_frame";
  std::string model_frame = "base_link";
  bool with_tool = true;      // false: the arm holds nothing (unloaded)
  bool scene_objects = true;  // a table and objects in front of the robot
  uint64_t free_grasp_seed = 1;
};

// The working posture of the duster task: the forearm forward and level, the hand in view.
std::map<std::string, double> musashiWorkingPosture();

// The duster in the MusashiLarm's flexible hand: the PR2 duster's stick and cloth, held by a
// compliant grip.
DusterParams musashiDusterParams();

// The four free grasps ("grasp1" .. "grasp4"): rest angles, grip point and stiffness drawn from
// `seed`, as a person would grasp the stick, not on the (phi, psi) grid. Throws
// std::invalid_argument for another name.
struct FreeGrasp {
  GraspState grasp;                             // name, l_tool, phi_tool, psi_tool (the rest angles)
  double stiffness_phi = 0, stiffness_psi = 0;  // [N m / rad]
};
FreeGrasp freeGrasp(const std::string& name, uint64_t seed);
extern const char* const kFreeGraspNames[4];

// The Astra S: 640x480, about 60 x 49.5 deg, 0.4-2 m.
CameraParams astraSCamera();

class MusashiSim final : public Simulation {
 public:
  // Throws std::invalid_argument / std::runtime_error with the reason (bad URDF, unknown joints
  // or frames, bad parameters or grasp).
  MusashiSim(const std::string& urdf_xml, const MusashiParams& params,
             const DusterParams& duster = musashiDusterParams(), const GraspState& grasp = {});
  ~MusashiSim() override;
  MusashiSim(const MusashiSim&) = delete;
  MusashiSim& operator=(const MusashiSim&) = delete;

  const tbnpb_kinematics::TreeKinematics& kinematics() const { return *kin_; }
  const tbnpb_musashi::MuscleGeometry& muscles() const { return *geometry_; }
  const tbnpb_musashi::JointMuscleMapping& mapping() const { return *mapping_; }
  const MusashiParams& params() const { return params_; }

  // The low level: target wire lengths [m] by muscle name (a subset is fine). false and why for
  // an unknown or repeated name, sizes that differ, NaN or a length <= 0; nothing then changes.
  bool setMuscleTargets(const std::vector<std::string>& names, const std::vector<double>& lengths, std::string& why);
  // All muscles in the model's order (sizes checked by the caller).
  void setMuscleTargets(const Eigen::VectorXd& lengths);
  // Joint angles through the mapping (validated as JointMuscleMapping::convert).
  bool commandJoints(const std::vector<std::string>& joints, const std::vector<double>& angles, std::string& why);
  // commandJoints: the muscles' motors set the pace, not move_time; beyond the limits is refused,
  // never clamped.
  bool moveJoints(const std::vector<std::string>& joints, const std::vector<double>& angles, double move_time,
                  std::string& why, bool* clamped) override;

  // A geometric grasp (l_tool, phi_tool, psi_tool: the hand's rest angles) or a free one.
  bool setGrasp(const GraspState& g, std::string& why) override;
  bool setFreeGrasp(const std::string& name, std::string& why);
  bool push(const Eigen::Vector3d& force_world, double duration, std::string& why) override;
  bool pushing() const override { return duster_ && duster_->pushing(); }
  void reset() override;  // the initial posture, muscles and grasp, time 0

  void step() override;
  double time() const override { return t_; }
  double dt() const override { return params_.dt; }
  // Arm at rest (every joint slower than tolerance.velocity) and every motor within 1 um of its
  // target (tolerance.position is the PR2's: no joint here has a target of its own).
  bool settled(const RestTolerance& tolerance = {}) const override;

  JointPositions positions() const override;  // measured, by name
  // Measured angles [rad] and rates of every movable joint (kinematics().joints() order).
  Eigen::VectorXd jointAngles() const;
  Eigen::VectorXd jointVelocities() const;
  Eigen::VectorXd commandedAngles() const { return commanded_; }  // the last commandJoints()
  const Eigen::VectorXd& wireLengths() const { return wire_; }    // measured muscle lengths [m]
  const Eigen::VectorXd& wireTargets() const { return target_; }
  const Eigen::VectorXd& tensions() const { return tension_; }  // [N]
  // The muscles' paths (world points of origin, via points, insertion).
  std::vector<std::vector<Eigen::Vector3d>> musclePaths() const;

  const std::string& rootFrame() const override { return kin_->rootLink(); }  // base_link
  const std::string& modelFrame() const override { return params_.model_frame; }
  const std::string& cameraFrame() const override { return params_.camera_frame; }
  bool hasLink(const std::string& link) const override { return kin_->linkIndex(link) >= 0; }
  Eigen::Isometry3d linkPose(const std::string& link) const override;  // in the root frame (base_link)
  Eigen::Vector3d tipInModelFrame() const override;
  GraspState grasp() const override;
  const DusterWorld* duster() const { return duster_.get(); }
  std::vector<Capsule> toolShapes() const override;

  std::vector<Primitive> scene() const override;
  void render(DepthCamera& camera, DepthImage& out, bool noise = true) const override;

 private:
  struct Body;
  void build();
  void teardown();
  Eigen::Isometry3d bodyPose(int body) const;

  MusashiParams params_;
  DusterParams duster_params_, duster_nominal_;
  GraspState initial_grasp_, grasp_;
  double grasp_k_phi_ = 0, grasp_k_psi_ = 0;  // a free grasp's stiffness (0: the duster params')
  std::string urdf_;
  std::unique_ptr<tbnpb_kinematics::TreeKinematics> kin_;
  std::unique_ptr<tbnpb_musashi::MuscleGeometry> geometry_;
  std::unique_ptr<tbnpb_musashi::JointMuscleMapping> mapping_;
  std::unique_ptr<RobotModel> visuals_;

  // ODE
  dWorldID world_ = nullptr;
  std::vector<dBodyID> bodies_;
  std::vector<Eigen::Vector3d> body_com0_;      // body origin (centre of mass) at the zero posture
  std::vector<int> link_body_;                  // per link: body index, -1 for the fixed torso
  std::vector<Eigen::Isometry3d> link_offset_;  // per link: in its body's frame (or the root's)
  std::vector<dJointID> hinges_;                // per movable joint
  std::vector<bool> sprung_;                    // per movable joint: held by springs
  std::vector<double> hinge_damping_;
  std::unique_ptr<DusterWorld> duster_;
  // muscles: per route point its body (-1 = fixed) and point in that body's frame (or the root's)
  std::vector<std::vector<int>> point_body_;
  std::vector<std::vector<Eigen::Vector3d>> point_local_;
  Eigen::VectorXd wire_, wire_rate_, target_, tension_, commanded_;
  std::vector<Primitive> static_scene_;
  double t_ = 0;
};

}  // namespace tbnpb_sim
