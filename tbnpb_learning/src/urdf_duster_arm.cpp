#include "tbnpb_learning/urdf_duster_arm.h"

#include <cmath>
#include <memory>
#include <stdexcept>

#include "tbnpb_kinematics/chain_kinematics.h"
#include "tbnpb_kinematics/rigid_tool.h"

namespace tbnpb {

std::vector<std::string> chainJoints(const std::string& urdf_xml, const std::string& from_frame,
                                     const std::string& tool_frame) {
  return tbnpb_kinematics::ChainKinematics::movableJoints(urdf_xml, from_frame, tool_frame);
}

DusterArm urdfDusterArm(const std::string& urdf_xml, const std::string& base_frame, const std::string& tool_frame,
                        const std::vector<std::string>& joints, const std::map<std::string, double>& held) {
  auto chain = std::make_shared<tbnpb_kinematics::ChainKinematics>(urdf_xml, base_frame, tool_frame, joints);
  for (const auto& [name, position] : held) {
    if (!chain->setHeldJoint(name, position)) {
      throw std::runtime_error("joint " + name + " is not a joint of the chain " + base_frame + " -> " + tool_frame +
                               " outside u");
    }
  }
  DusterArm arm;
  arm.joint_names = joints;
  arm.frame_id = base_frame;
  for (int i = 0; i < chain->dimU(); ++i) {
    const double lo = chain->lower()[i], hi = chain->upper()[i];
    arm.lower.push_back(std::isinf(lo) ? -M_PI : lo);
    arm.upper.push_back(std::isinf(hi) ? M_PI : hi);
  }
  arm.tip = [chain](const Eigen::Ref<const VectorD>& q, double l_tool, double phi_tool, double psi_tool) {
    tbnpb_kinematics::RigidTool tool;
    tool.l_tool = l_tool;
    tool.phi_tool = phi_tool;
    tool.psi_tool = psi_tool;
    return tbnpb_kinematics::rigidToolTip(chain->pose(q), tool);
  };
  return arm;
}

DusterArm pr2DusterArm(const std::string& urdf_xml, double torso_lift) {
  return urdfDusterArm(urdf_xml, "base_link", "r_gripper_tool_frame",
                       chainJoints(urdf_xml, "torso_lift_link", "r_gripper_tool_frame"),
                       {{"torso_lift_joint", torso_lift}});
}

}  // namespace tbnpb
