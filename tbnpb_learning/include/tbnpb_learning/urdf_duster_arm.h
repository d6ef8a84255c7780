// The arm of the kinematic dataset from a URDF: the method's geometric simulator, for any robot
// of the stack. The chain base_frame -> tool_frame through the stack's shared kinematics
// (tbnpb_kinematics::ChainKinematics: KDL), u the joints named, the chain's other movable joints
// held where `held` says (0 otherwise: the PR2's torso lift, the MusashiLarm's wrist), and the
// method's rigid tool (tbnpb_kinematics/rigid_tool.h: the stick along R_z(psi) R_y(phi) x of the
// tool frame, the cloth 0.1 m below its end). Joint limits are the URDF's; a continuous joint is
// sampled within -pi .. pi (launch_scripts.robot_model's rule). The geometric simulator node
// (tbnpb_sim's musashi_geometric_sim) and the controller's geometric model compute the same tip
// through the same two pieces.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "tbnpb_core/kinematic_duster.h"

namespace tbnpb {

// Throws std::runtime_error with the reason (bad URDF, unknown frames, a joint of u or a held
// joint not on the chain, a joint of u held).
DusterArm urdfDusterArm(const std::string& urdf_xml, const std::string& base_frame, const std::string& tool_frame,
                        const std::vector<std::string>& joints, const std::map<std::string, double>& held = {});

// The movable joints of the chain from_frame -> tool_frame, in chain order (the PR2's arm:
// torso_lift_link -> r_gripper_tool_frame). Throws std::runtime_error.
std::vector<std::string> chainJoints(const std::string& urdf_xml, const std::string& from_frame,
                                     const std::string& tool_frame);

// The PR2's right arm of pr2_arm.urdf: base_link -> r_gripper_tool_frame, u the 7 joints below
// torso_lift_link, the torso lift held at `torso_lift` [m].
DusterArm pr2DusterArm(const std::string& urdf_xml, double torso_lift = 0.3);

}  // namespace tbnpb
