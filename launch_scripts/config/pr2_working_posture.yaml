# The PR2's working posture, as the models know it: the arm's posture the stage-1 data were
# sampled around (+-0.6 rad) and the duster task's reference posture, and the torso and the head
# as they stood while every model's data were taken (the models assume them: nothing in the
# stack commands them). The simulator starts here (tbnpb_sim/config/pr2_sim.yaml's
# initial_positions, which a pytest keeps equal to this file). On a real PR2 the torso and the
# head must be brought here before work starts (docs/REAL_ROBOT.md, "Before work starts"); collect_data and
# pr2_robot.launch's check refuse to start when /joint_states says otherwise.
arm:
  r_shoulder_pan_joint: 0.08
  r_shoulder_lift_joint: 0.114
  r_upper_arm_roll_joint: 0.629
  r_elbow_flex_joint: -0.341
  r_forearm_roll_joint: -0.757
  r_wrist_flex_joint: -1.755
  r_wrist_roll_joint: 0.041
fixed:                    # checked, not commanded: [m] for the torso, [rad] for the head
  torso_lift_joint: 0.3
  head_pan_joint: -0.15
  head_tilt_joint: 0.1
tolerance:                # how far /joint_states may be from `fixed` before work starts
  torso_lift_joint: 0.01  # [m]: the arm hangs from the torso, so the tip in base_link moves with it
  head_pan_joint: 0.1     # [rad]: perception goes through tf, so the head only has to keep the
  head_tilt_joint: 0.1    #   duster's motion in the Kinect's view (about 57 x 43 deg)
