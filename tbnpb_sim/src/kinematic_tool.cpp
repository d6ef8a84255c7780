#include "tbnpb_sim/kinematic_tool.h"

#include <stdexcept>

namespace tbnpb_sim {

KinematicTool::KinematicTool(const TreeKinematics& kinematics, const std::string& tool_frame,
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
  const Eigen::Vector3d d = Eigen::AngleAxisd(g.psi_tool, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(g.phi_tool, Eigen::Vector3d::UnitY()) * Eigen::Vector3d::UnitX();
  Eigen::Vector3d tip = poses_[model_].inverse() * poses_[tool_] * (g.l_tool * d);
  tip.z() -= hang_;
  return tip;
}

}  // namespace tbnpb_sim
