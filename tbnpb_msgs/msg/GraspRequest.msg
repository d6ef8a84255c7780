# A request to a person (or a script standing in for one) to set the tool's grasp by hand, from
# a collection on a real robot (launch_scripts collect_data, ~interface robot). Published latched
# on collect_data's ~grasp_request while it waits; answered by calling its ~grasp_set
# (std_srvs/Trigger) or by pressing Enter at its terminal prompt.
#
# header.stamp    wall time the request was made.
std_msgs/Header header

# The grasping state's label, e.g. "l300_phi30" (what the samples are recorded under).
string label
# What the person does, in words, e.g. "hold the duster 300 mm from its end, tilted 30 deg".
string description
# This state's place in the collection: the index-th (from 1) of count states.
uint32 index
uint32 count

# The grasp the label stands for (the same convention as tbnpb_msgs/GraspState):
#   tool_type  normal or connected
#   l_tool     length of stick from the hand [m]
#   phi_tool   holding angle perpendicular to the parallel gripper [rad]
#   psi_tool   holding angle about the second axis [rad] (0 on the PR2)
string tool_type
float64 l_tool
float64 phi_tool
float64 psi_tool
