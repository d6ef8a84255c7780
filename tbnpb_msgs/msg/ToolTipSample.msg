# One training / online-update sample: the joint command that was sent and where the tool tip
# was measured while that command was held.
#
# header.stamp    time the tip was measured (the camera frame's stamp, or the ground truth's).
# header.frame_id frame of `tip` (normally base_link, the model frame of the PR2 profile).
std_msgs/Header header

# Names of the joints in `u`, in the same order and of the same length as `u`
# (PR2: r_shoulder_pan_joint ... r_wrist_roll_joint).
string[] joint_names

# Body control command: joint-angle command [rad] (prismatic joints in [m]).
float64[] u

# Measured tool-tip position [m] in header.frame_id.
geometry_msgs/Point tip

# Label of the grasping state the sample was collected under, e.g. "l500_phi30"
# (l_tool in mm, phi_tool in deg). Empty when unknown (online samples).
string grasp_label
