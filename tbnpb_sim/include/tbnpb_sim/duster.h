// The grasped duster as an ODE world: the hand is a kinematic body that follows the arm; the
// stick is held by friction (an ODE PR joint whose motors can resist at most grasp_force along
// the stick and grasp_torque about the finger axis, so a hard push makes it slip); a chain of
// small bodies at the stick end is the cloth, hanging and swinging under gravity and damping.
// The "connected" tool has a second 0.25 m stick on a compliant spring-damper joint. A stick with a
// flexural rigidity (stick_flexural_rigidity > 0) bends: it is two halves on a sprung joint at
// mid-length whose stiffness gives the cantilever's tip deflection under a tip load.
// A "compliant" grip (the MusashiLarm's flexible hand of springs) holds the stick instead on a
// universal joint about the hand's z (psi) and y (phi) axes, sprung towards its rest angles;
// a deflection beyond grip_slip_angle moves the rest angle (the grasp slips).
// The tool lives in its own ODE world with a kinematic hand that follows the arm (the PR2), or in
// the world of an ODE arm, held by that arm's hand body (the MusashiLarm: the tool loads the arm).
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
  std::string name;                  // a named (free) grasp, e.g. "grasp1"; empty for a geometric one
  // l500_phi30 ("_psi-30" appended when psi_tool rounds to a non-zero degree), or the name.
  std::string label() const;
  // "grasp1 (l 0.512 m, phi 31.0 deg, psi -4.2 deg)": the label with the measured geometry.
  std::string describe() const;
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
  // [N m^2] E I of the (normal) stick; 0: rigid. Bending, the stick from the grasp to its end is
  // two halves on a sprung joint of 3 E I / (4 l_tool) [N m / rad]: the tip load's deflection of
  // a cantilever of length l_tool (P l^3 / 3 E I); its own weight sags it by 2/3 of the beam's.
  double stick_flexural_rigidity = 0.0;
  double stick_bend_damping = 0.03;  // [N m s / rad] of that joint
  double l_min = 0.1, l_max = 0.9;   // [m] valid l_tool
  double phi_max = 1.5;              // [rad] |phi_tool|, |psi_tool| limit
  // The grip: "friction" (the PR2's parallel gripper) or "compliant" (a hand of springs).
  std::string grip = "friction";
  double grip_stiffness_phi = 4.0;  // [N m / rad] compliant grip about the hand's y axis
  double grip_stiffness_psi = 4.0;  // [N m / rad] about the hand's z axis
  double grip_damping = 0.25;       // [N m s / rad] about both (about half of critical)
  // [rad] a compliant grip deflected beyond this from its rest angle slips (the rest angle is
  // dragged along): the tool's swing in ordinary moves stays inside it, a push goes beyond
  double grip_slip_angle = 0.45;
};

// Why a grasp is not valid for a tool of these parameters (unknown tool or grip, NaN, out of
// range), or empty. Needs no ODE world: simulators without a tool check grasps with it too.
std::string validateGrasp(const DusterParams& params, const GraspState& grasp);

// A capsule (or sphere when length is 0) for the camera: centre, axis, radius, colour.
struct Capsule {
  Eigen::Vector3d center, axis;
  double radius = 0, length = 0;
  Eigen::Vector3f color;
};

class DusterWorld {
 public:
  explicit DusterWorld(const DusterParams& params = {});
  // The tool in another ODE world, held by `hand` (a dynamic body of that world) at the tool
  // frame `tool_in_hand` of the body: the owner steps the world, calling applyForces() first.
  DusterWorld(const DusterParams& params, dWorldID world, dBodyID hand, const Eigen::Isometry3d& tool_in_hand);
  ~DusterWorld();
  DusterWorld(const DusterWorld&) = delete;
  DusterWorld& operator=(const DusterWorld&) = delete;

  // Rebuilds the tool at `grasp` relative to the hand at `hand` (r_gripper_tool_frame in the
  // world), hanging at rest. Throws std::invalid_argument for an unknown tool or a value out of
  // range (the tool is then unchanged).
  void setGrasp(const GraspState& grasp, const Eigen::Isometry3d& hand);
  std::string validate(const GraspState& grasp) const { return validateGrasp(params_, grasp); }

  // Moves the hand (kinematic) to `hand` over the next step of dt seconds, then steps.
  // (Own world only.)
  void step(const Eigen::Isometry3d& hand, double dt);
  // The tool's own forces for the next step of dt seconds: the push, the foam joint's and the
  // compliant grip's springs (step() calls it; an owner of the world calls it before stepping).
  void applyForces(double dt);
  // The hand's tool frame in the world.
  Eigen::Isometry3d handPose() const;

  // A push: `force` [N, world] at the stick end for `duration` seconds of simulated time.
  void push(const Eigen::Vector3d& force, double duration);
  bool pushing() const { return push_left_ > 0; }

  // The current grasp, measured from the bodies (l and phi change when the grasp slips).
  GraspState grasp() const;
  // The tool tip: centroid of the (coloured) cloth; and the end of the (last) stick.
  Eigen::Vector3d tip() const;
  Eigen::Vector3d stickEnd() const;
  // Bending of the connected tool's joint or of a bending stick [rad] (0 for a rigid stick).
  double bendAngle() const;
  // The tool's mass [kg] (sticks and cloth) and its centre of mass in the world: the load its
  // weight puts on the arm that holds it.
  double mass() const;
  Eigen::Vector3d centreOfMass() const;

  std::vector<Capsule> shapes() const;
  const DusterParams& params() const { return params_; }
  void setParams(const DusterParams& p) { params_ = p; }

 private:
  void destroyTool();
  dBodyID makeStick(const Eigen::Vector3d& from, const Eigen::Vector3d& dir, double length);

  DusterParams params_;
  dWorldID world_;
  bool own_world_ = true;
  dJointGroupID joints_;
  dBodyID hand_;
  Eigen::Isometry3d hand_pose_ = Eigen::Isometry3d::Identity();     // own world: the kinematic hand
  Eigen::Isometry3d tool_in_hand_ = Eigen::Isometry3d::Identity();  // another world: in the hand body
  double grip_rest_[2] = {0, 0};  // compliant grip: rest angles (psi, phi) of the universal joint
  dBodyID stick_ = nullptr, stick2_ = nullptr;
  double stick_length_ = 0, stick2_length_ = 0;
  std::vector<dBodyID> cloth_;
  dJointID grasp_joint_ = nullptr, foam_joint_ = nullptr;  // foam_joint_: the connected tool's or the bend
  double bend_stiffness_ = 0, bend_damping_ = 0;           // of foam_joint_ [N m / rad], [N m s / rad]
  GraspState grasp_;
  Eigen::Vector3d push_force_ = Eigen::Vector3d::Zero();
  double push_left_ = 0;
};

}  // namespace tbnpb_sim
