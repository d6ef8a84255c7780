// The arm of the kinematic dataset from a URDF (the method's geometric simulator): the chain
// base_frame -> tool_frame through the stack's shared kinematics (tbnpb_kinematics: KDL), the
// joints of u those between arm_root and tool_frame, the others on the chain held where `held`
// says (the PR2's torso lift), and the method's rigid duster (tbnpb_kinematics/rigid_tool.h: the
// stick at phi_tool in the tool frame, the cloth 0.1 m below its end). Joint limits are the
// URDF's; a continuous joint is sampled within -pi .. pi (launch_scripts.robot_model's rule).
#pragma once

#include <map>
#include <string>

#include "tbnpb_core/kinematic_duster.h"

namespace tbnpb {

// Throws std::runtime_error with the reason (bad URDF, unknown frames, a held joint not on the
// chain).
DusterArm urdfDusterArm(const std::string& urdf_xml, const std::string& base_frame, const std::string& arm_root,
                        const std::string& tool_frame, const std::map<std::string, double>& held = {});

// The PR2's right arm of pr2_arm.urdf: base_link -> r_gripper_tool_frame, u the 7 joints below
// torso_lift_link, the torso lift held at `torso_lift` [m].
DusterArm pr2DusterArm(const std::string& urdf_xml, double torso_lift = 0.3);

}  // namespace tbnpb
