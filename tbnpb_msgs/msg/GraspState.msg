# A physical grasp of the simulated tool (tbnpb_sim). Ground truth, on
# /tbnpb_sim/ground_truth/grasp_state (/simulator/tbnpb_sim/ground_truth/grasp_state behind the
# robot interface): for evaluation by tests and experiment scripts only;
# the method itself never reads it.
#
# header.stamp    simulation time of the state.
std_msgs/Header header

# Tool types (string constants cannot carry a trailing comment):
#   normal     stick + hanging cloth (the duster)
#   connected  stick + compliant joint + second 0.25 m stick + cloth
string TOOL_NORMAL=normal
string TOOL_CONNECTED=connected

string tool_type
float64 l_tool    # length of stick from the hand [m]
float64 phi_tool  # holding angle perpendicular to the parallel gripper [rad]
float64 psi_tool  # holding angle about the second axis [rad] (0 on the PR2)
# e.g. "l500_phi30" (l_tool in mm, phi_tool in deg, rounded; "_psi-30" added when psi_tool is
# not 0), or the name of a MusashiLarm free grasp ("grasp1" .. "grasp4"), whose measured
# l_tool, phi_tool and psi_tool are in the fields above.
string label
