# The simulated MusashiLarm (musashi_sim). Muscle defaults are in
# tbnpb_sim/include/tbnpb_sim/musashi_muscles.h (MuscleParams), with why.
dt: 0.001                 # physics step [s]
state_rate: 200.0         # [Hz] of the LCM muscle state
camera_rate: 15.0         # [Hz] of the Astra S cloud
ground_truth_rate: 50.0   # [Hz]
clock_rate: 1000.0        # [Hz] of /clock with use_sim_time
camera_noise: true
scene_objects: true
free_grasp_seed: 1        # the free grasps grasp1..grasp4 are drawn from it
initial_positions:        # the duster task's working posture: forearm forward and level
  l_shoulder_p_joint: -0.6
  l_shoulder_r_joint: 0.15
  l_shoulder_y_joint: 0.0
  l_elbow_p_joint: -0.9
  l_elbow_y_joint: 0.0
# The grasp at start: geometric (l_tool 0.5 m, phi_tool 30 deg, psi_tool 0), or a free grasp.
l_tool: 0.5
phi_tool: 0.5236
psi_tool: 0.0
grasp_name: ""
