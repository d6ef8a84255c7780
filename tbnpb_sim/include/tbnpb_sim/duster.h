// The grasped duster as an ODE world: the hand is a kinematic body that follows the arm; the
// stick is held by friction (an ODE PR joint whose motors can resist at most grasp_force along
// the stick and grasp_torque about the finger axis, so a hard push makes it slip); a chain of
// small bodies at the stick end is the cloth, hanging and swinging under gravity and damping.
// The "connected" tool has a second 0.25 m stick on a compliant spring-damper joint.
#pragma once

#include <ode/ode.h>

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace tbnpb_sim {

struct GraspState {
  std::string tool_type = "normal";  // "normal" or "connected"
  double l_tool = 0.5;               // stick length from the hand [m]
  double phi_tool = 0.0;             // angle about the finger-closing axis (gripper y), + downwards [rad]
  double psi_tool = 0.0;             // angle about the gripper z [rad]
  std::string label() const;         // l500_phi30
};

struct DusterParams {
  double stick_radius = 0.012;    // [m]
  double stick_mass_per_m = 0.2;  // [kg/m]
  double butt = 0.08;             // stick behind the hand [m]
  double cloth_length = 0.2;      // [m]
  double cloth_mass = 0.03;       // [kg]
  double cloth_radius = 0.025;    // [m] of each cloth ball (rendering)
  int cloth_segments = 8;
  double cloth_linear_damping = 0.02;
  double cloth_angular_damping = 0.1;
  double grasp_torque = 3.0;         // [N m] static friction of the grasp about the finger axis
  double grasp_force = 12.0;         // [N] static friction along the stick
  double connected_length = 0.25;    // [m] second stick of the connected tool
  double connected_stiffness = 0.6;  // [N m / rad] of the foam joint: ~15 deg of sag held level
  double connected_damping = 0.05;   // [N m s / rad]
  double l_min = 0.1, l_max = 0.9;   // [m] valid l_tool
  double phi_max = 1.5;              // [rad] |phi_tool|, |psi_tool| limit
};

// A capsule (or sphere when length is 0) for the camera: centre, axis, radius, colour.
struct Capsule {
  Eigen::Vector3d center, axis;
  double radius = 0, length = 0;
  Eigen::Vector3f color;
};

class DusterWorld {
 public:
  explicit DusterWorld(const DusterParams& params = {});
  ~DusterWorld();
  DusterWorld(const DusterWorld&) = delete;
  DusterWorld& operator=(const DusterWorld&) = delete;

  // Rebuilds the tool at `grasp` relative to the hand at `hand` (r_gripper_tool_frame in the
  // world), hanging at rest. Throws std::invalid_argument for an unknown tool or a value out of
  // range (the tool is then unchanged).
  void setGrasp(const GraspState& grasp, const Eigen::Isometry3d& hand);
  std::string validate(const GraspState& grasp) const;  // empty when valid

  // Moves the hand (kinematic) to `hand` over the next step of dt seconds, then steps.
  void step(const Eigen::Isometry3d& hand, double dt);

  // A push: `force` [N, world] at the stick end for `duration` seconds of simulated time.
  void push(const Eigen::Vector3d& force, double duration);
  bool pushing() const { return push_left_ > 0; }

  // The current grasp, measured from the bodies (l and phi change when the grasp slips).
  GraspState grasp() const;
  // The tool tip: centroid of the (coloured) cloth; and the end of the (last) stick.
  Eigen::Vector3d tip() const;
  Eigen::Vector3d stickEnd() const;
  // Bending of the connected tool's joint [rad] (0 for the normal tool).
  double bendAngle() const;

  std::vector<Capsule> shapes() const;
  const DusterParams& params() const { return params_; }
  void setParams(const DusterParams& p) { params_ = p; }

 private:
  void destroyTool();
  dBodyID makeStick(const Eigen::Vector3d& from, const Eigen::Vector3d& dir, double length);

  DusterParams params_;
  dWorldID world_;
  dJointGroupID joints_;
  dBodyID hand_;
  Eigen::Isometry3d hand_pose_ = Eigen::Isometry3d::Identity();
  dBodyID stick_ = nullptr, stick2_ = nullptr;
  double stick_length_ = 0, stick2_length_ = 0;
  std::vector<dBodyID> cloth_;
  dJointID grasp_joint_ = nullptr, foam_joint_ = nullptr;
  GraspState grasp_;
  Eigen::Vector3d push_force_ = Eigen::Vector3d::Zero();
  double push_left_ = 0;
};

}  // namespace tbnpb_sim
