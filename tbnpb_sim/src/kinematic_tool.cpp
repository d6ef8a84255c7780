#include "tbnpb_sim/kinematic_tool.h"

#include <stdexcept>

#include "tbnpb_kinematics/rigid_tool.h"

namespace tbnpb_sim {

KinematicTool::KinematicTool(const tbnpb_kinematics::TreeKinematics& kinematics, const std::string& tool_frame,
                             const std::string& model_frame, double hang)
    : kin_(kinematics),
      tool_(kinematics.linkIndex(tool_frame)),
      model_(kinematics.linkIndex(model_frame)),
      hang_(hang) {
  if (tool_ < 0) throw std::invalid_argument("the robot model has no link " + tool_frame);
  if (model_ < 0) throw std::invalid_argument("the robot model has no link " + model_frame);
}

Eigen::Vector3d KinematicTool::tip(const Eigen::VectorXd& q, const GraspState& g) const {
  kin_.forward(q, poses_);
  tbnpb_kinematics::RigidTool tool;
  tool.l_tool = g.l_tool;
  tool.phi_tool = g.phi_tool;
  tool.psi_tool = g.psi_tool;
  tool.hang = hang_;
  return tbnpb_kinematics::rigidToolTip(poses_[model_].inverse() * poses_[tool_], tool);
}

}  // namespace tbnpb_sim
