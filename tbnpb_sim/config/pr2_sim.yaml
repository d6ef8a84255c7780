# The simulated PR2 + duster (stage 1 of the method: the "simulator" profile).
dt: 0.001                 # physics step [s]
joint_state_rate: 100.0   # [Hz]
camera_rate: 15.0         # [Hz]
ground_truth_rate: 50.0   # [Hz]
clock_rate: 1000.0        # [Hz] of /clock with use_sim_time (simulated time); fast runs lower it
                          # so that Python nodes keep up with the clock
camera_noise: true
scene_objects: true
initial_positions:        # torso up, the head on the workspace; the arm holds a (0.5 m, 30 deg) duster's
  torso_lift_joint: 0.3   # tip at the duster task's reference point (0.8, -0.1, 1.6) m in base_link
  head_pan_joint: -0.15
  head_tilt_joint: 0.1
  r_shoulder_pan_joint: 0.08
  r_shoulder_lift_joint: 0.114
  r_upper_arm_roll_joint: 0.629
  r_elbow_flex_joint: -0.341
  r_forearm_roll_joint: -0.757
  r_wrist_flex_joint: -1.755
  r_wrist_roll_joint: 0.041
cloth_length: 0.2         # [m]
cloth_mass: 0.03          # [kg]
grasp_torque: 3.0         # [N m] friction of the grasp about the finger axis
grasp_force: 30.0         # [N] friction along the stick
