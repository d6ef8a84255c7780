# A node's word, in lock-step simulation, that it has processed an input the simulator gave the
# graph. Published on /lock_step/ack only while the parameter /tbnpb/lock_step is true
# (tbnpb_common/lock_step.h). The simulator publishes the next message of an input only when every
# node that acknowledges it has processed the last one, and waits at most its
# ~lock_step_timeout (wall time) for a node before it goes on without it.

# The acknowledging node (its ROS name; a nodelet's own name).
string node

# The input processed: "joint_states", "cloud" (the head camera's), or one a node passed on
# ("tip": the perceived tool tip).
string input

# The header stamp of the input processed (simulated time).
time stamp

# Inputs this one gave other nodes, stamped like it (the detector: "tip" when the frame gave a
# tip). The simulator also waits for their acknowledgements before its next message of `input`.
string[] passed_on

# [s, wall] how long the node spent on the input: from the start of its processing (its callback,
# a goal's execute, the experiment's look at a ground-truth stamp) to this acknowledgement; 0
# where it is not measured. For profiles (launch_scripts' lock_step_profile); the simulator's
# gate does not read it.
float64 processing
