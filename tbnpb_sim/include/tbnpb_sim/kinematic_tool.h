// The method's geometric simulator (stage 1) for a URDF arm: the kinematic arm (TreeKinematics,
// KDL: every joint is where it is commanded), a rigid stick of l_tool held in the tool frame at
// phi_tool about its y axis and psi_tool about its z axis (the direction R_z(psi) R_y(phi) x, as
// DusterWorld holds it), and the tip `hang` below the stick's end in the model frame (the cloth,
// as the PR2's geometric simulator has it: 0.1 m). No ROS, no physics.
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "tbnpb_sim/duster.h"
#include "tbnpb_sim/tree_kinematics.h"

namespace tbnpb_sim {

class KinematicTool {
 public:
  // Throws std::invalid_argument for an unknown frame.
  KinematicTool(const TreeKinematics& kinematics, const std::string& tool_frame, const std::string& model_frame,
                double hang = 0.1);

  // The tip in the model frame at joint positions q (kinematics().joints() order).
  Eigen::Vector3d tip(const Eigen::VectorXd& q, const GraspState& g) const;
  const TreeKinematics& kinematics() const { return kin_; }

 private:
  const TreeKinematics& kin_;
  int tool_, model_;
  double hang_;
  mutable std::vector<Eigen::Isometry3d> poses_;  // scratch: not thread-safe
};

}  // namespace tbnpb_sim
