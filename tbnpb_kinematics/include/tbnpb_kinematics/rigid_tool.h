// The method's rigid tool, one rule for every user (the controller's geometric model, the
// geometric simulators, the kinematic dataset): a stick of l_tool held in the tool frame at
// phi_tool about its y axis (+ downwards for the PR2's gripper) and psi_tool about its z axis,
// i.e. along R_z(psi) R_y(phi) x; the tip `hang` below the stick's end along the z axis of the
// frame the tip is expressed in (the cloth hangs under gravity: 0.1 m). Header only, Eigen only.
#pragma once

#include <Eigen/Geometry>

#include "tbnpb_kinematics/chain_kinematics.h"

namespace tbnpb_kinematics {

struct RigidTool {
  double l_tool = 0.5;    // [m]
  double phi_tool = 0.0;  // [rad] about the tool frame's y axis
  double psi_tool = 0.0;  // [rad] about the tool frame's z axis
  double hang = 0.1;      // [m] the cloth below the stick end
};

// The stick's unit direction in the tool frame.
inline Eigen::Vector3d stickDirection(const RigidTool& tool) {
  return Eigen::AngleAxisd(tool.psi_tool, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(tool.phi_tool, Eigen::Vector3d::UnitY()) * Eigen::Vector3d::UnitX();
}

// The tip in frame F, given the tool frame's pose in F.
inline Eigen::Vector3d rigidToolTip(const Eigen::Isometry3d& tool_frame, const RigidTool& tool) {
  Eigen::Vector3d tip = tool_frame * (tool.l_tool * stickDirection(tool));
  tip.z() -= tool.hang;
  return tip;
}

// The tip in the chain's base frame at u, and d(tip)/du (3 x dimU) into `jacobian` when given:
// the tip is a point fixed in the tool frame (the hang is a constant offset in the base frame),
// so its velocity is v + w x (tip - origin) of the tool frame's twist.
inline Eigen::Vector3d rigidToolTip(const ChainKinematics& chain, const Eigen::Ref<const Eigen::VectorXd>& u,
                                    const RigidTool& tool,
                                    Eigen::Matrix<double, 3, Eigen::Dynamic>* jacobian = nullptr) {
  if (!jacobian) return rigidToolTip(chain.pose(u), tool);
  Eigen::Matrix<double, 6, Eigen::Dynamic> twist(6, chain.dimU());
  const Eigen::Isometry3d frame = chain.pose(u, twist);
  const Eigen::Vector3d tip = rigidToolTip(frame, tool);
  const Eigen::Vector3d r = tip + Eigen::Vector3d(0, 0, tool.hang) - frame.translation();
  jacobian->resize(3, chain.dimU());
  for (int i = 0; i < chain.dimU(); ++i) {
    jacobian->col(i) = twist.block<3, 1>(0, i) + twist.block<3, 1>(3, i).cross(r);
  }
  return tip;
}

}  // namespace tbnpb_kinematics
