// The method's alternative (2), a geometric model: forward kinematics of the arm from the URDF
// (urdfdom) plus a rigid tool (a stick of l_tool at phi_tool / psi_tool in the gripper, the
// cloth 0.1 m below its end) and numerical IK to a tip target (damped least squares within the
// joint limits). No ROS.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "tbnpb_learning/types.h"

namespace tbnpb_control {

using tbnpb::VectorD;

struct RigidTool {
  double l_tool = 0.5;    // [m]
  double phi_tool = 0.0;  // [rad] about the gripper's y axis, + downwards
  double psi_tool = 0.0;  // [rad] about the gripper's z axis
  double hang = 0.1;      // [m] the cloth below the stick end
};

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

  int dimU() const { return static_cast<int>(joint_index_.size()); }
  // Movable joints on the chain that are not in u (e.g. the torso lift) are held at a position
  // set here (default 0). Returns false for a joint not on the chain.
  bool setHeldJoint(const std::string& name, double position);
  std::vector<std::string> heldJoints() const;
  const VectorD& lower() const { return lower_; }
  const VectorD& upper() const { return upper_; }

  Eigen::Isometry3d toolFrame(const VectorD& u) const;  // tip_frame in base_frame
  Eigen::Vector3d tip(const VectorD& u, const RigidTool& tool) const;
  // Damped least squares from u0 to the tip target, at most `iterations` steps.
  IkResult solve(const VectorD& u0, const Eigen::Vector3d& target, const RigidTool& tool, int iterations = 100,
                 double damping = 0.05, double tolerance = 1e-4) const;

 private:
  struct Link {
    Eigen::Isometry3d origin;
    Eigen::Vector3d axis;
    int type;   // 0 fixed, 1 revolute, 2 prismatic
    int index;  // into u, or -1
    std::string name;
    double held = 0;  // position of a movable joint not in u
  };
  std::vector<Link> chain_;
  std::vector<int> joint_index_;
  VectorD lower_, upper_;
};

}  // namespace tbnpb_control
