// The method's alternative (2), a geometric model: the arm's chain from the URDF through the
// stack's shared kinematics (tbnpb_kinematics::ChainKinematics: KDL, its Jacobian) plus the
// method's rigid tool (tbnpb_kinematics/rigid_tool.h: a stick of l_tool at phi_tool / psi_tool
// in the gripper, the cloth 0.1 m below its end) and numerical IK to a tip target (damped least
// squares within the joint limits). No ROS.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "tbnpb_core/types.h"
#include "tbnpb_kinematics/chain_kinematics.h"
#include "tbnpb_kinematics/rigid_tool.h"

namespace tbnpb_control {

using tbnpb::VectorD;

// l_tool 0.5 m, phi_tool [rad] about the gripper's y axis (+ downwards), psi_tool [rad] about its
// z axis, hang 0.1 m (the cloth below the stick end).
using RigidTool = tbnpb_kinematics::RigidTool;

struct IkResult {
  VectorD u;
  Eigen::Vector3d tip;
  double tip_error = 0;  // [m]
  int iterations = 0;
};

class GeometricModel {
 public:
  // The chain base_frame -> tip_frame of a URDF; `joints` names the chain's movable joints in
  // the order of u (all of them must be on the chain). Throws std::runtime_error.
  GeometricModel(const std::string& urdf_xml, const std::string& base_frame, const std::string& tip_frame,
                 const std::vector<std::string>& joints);

  int dimU() const { return chain_.dimU(); }
  // Movable joints on the chain that are not in u (e.g. the torso lift) are held at a position
  // set here (default 0). Returns false for a joint not on the chain.
  bool setHeldJoint(const std::string& name, double position) { return chain_.setHeldJoint(name, position); }
  std::vector<std::string> heldJoints() const { return chain_.heldJoints(); }
  const VectorD& lower() const { return lower_; }
  const VectorD& upper() const { return upper_; }
  // The limits the IK keeps to (by default the URDF's hard limits of u; the controller sets the
  // soft ones). Throws std::invalid_argument unless both have dim(u) values, lower <= upper.
  void setLimits(const VectorD& lower, const VectorD& upper);

  Eigen::Isometry3d toolFrame(const VectorD& u) const;  // tip_frame in base_frame
  Eigen::Vector3d tip(const VectorD& u, const RigidTool& tool) const;
  // Damped least squares from u0 to the tip target, at most `iterations` steps (the tip's
  // Jacobian from KDL).
  IkResult solve(const VectorD& u0, const Eigen::Vector3d& target, const RigidTool& tool, int iterations = 100,
                 double damping = 0.05, double tolerance = 1e-4) const;

 private:
  tbnpb_kinematics::ChainKinematics chain_;
  VectorD lower_, upper_;
};

}  // namespace tbnpb_control
