# The "real robot" profile (stage 2): differs from the simulator the way a real PR2 does.
cloth_length: 0.24
cloth_mass: 0.045
backlash: 0.004           # [rad] dead band of every joint
joint_offsets:            # [rad] calibration offsets: the arm reaches command + offset
  r_shoulder_pan_joint: 0.010
  r_shoulder_lift_joint: -0.008
  r_upper_arm_roll_joint: 0.012
  r_elbow_flex_joint: 0.006
  r_forearm_roll_joint: -0.010
  r_wrist_flex_joint: 0.008
  r_wrist_roll_joint: 0.0
