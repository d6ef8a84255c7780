// The method's geometric simulator (stage 1) for a URDF arm: the kinematic arm
// (tbnpb_kinematics::TreeKinematics, KDL: every joint is where it is commanded) holding the
// method's rigid tool (tbnpb_kinematics/rigid_tool.h: a stick of l_tool at phi_tool about the
// tool frame's y axis and psi_tool about its z axis, the direction R_z(psi) R_y(phi) x, as
// DusterWorld holds it; the tip `hang` below the stick's end in the model frame, 0.1 m, the
// cloth). No ROS, no physics.
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "tbnpb_kinematics/tree_kinematics.h"
#include "tbnpb_sim/duster.h"

namespace tbnpb_sim {

class KinematicTool {
 public:
  // Throws std::invalid_argument for an unknown frame.
  KinematicTool(const tbnpb_kinematics::TreeKinematics& kinematics, const std::string& tool_frame,
                const std::string& model_frame, double hang = 0.1);

  // The tip in the model frame at joint positions q (kinematics().joints() order).
  Eigen::Vector3d tip(const Eigen::VectorXd& q, const GraspState& g) const;
  const tbnpb_kinematics::TreeKinematics& kinematics() const { return kin_; }

 private:
  const tbnpb_kinematics::TreeKinematics& kin_;
  int tool_, model_;
  double hang_;
  mutable std::vector<Eigen::Isometry3d> poses_;  // scratch: not thread-safe
};

}  // namespace tbnpb_sim
