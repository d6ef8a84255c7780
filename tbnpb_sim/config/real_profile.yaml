# The "real robot" profile (stage 2 of the method): the simulator with the errors a real PR2 has,
# each at the magnitude its public source documents (none scaled up). pr2_sim.launch
# profile:=real loads it into pr2_sim; the nominal simulator (profile:=sim) has none of them.

# The tool: another duster than the simulator's (longer and heavier cloth; simulator 0.20 m,
# 0.03 kg).
cloth_length: 0.24  # [m]
cloth_mass: 0.045   # [kg]

# A stick that bends: the simulator's stick (12 mm radius, 0.2 kg/m) as a polypropylene tube, a
# common duster handle. Source: handbook values of polypropylene, flexural modulus 1.2-1.7 GPa
# (1.5 GPa used) and density 905 kg/m^3; 0.2 kg/m at that density leaves a 8.6 mm bore, so
# I = pi/4 (12^4 - 8.6^4) mm^4 = 1.20e-8 m^4 and E I = 18 N m^2. The 0.5 m stick's end then sags
# ~1.6 mm under its weight and this cloth, and swings after a move. The damping is ~5 % of
# critical at 0.5 m (polymers' structural damping is a few per cent).
stick_flexural_rigidity: 18.0  # [N m^2]
stick_bend_damping: 0.03       # [N m s / rad]

# Joint zero offsets [rad]: the arm reaches command + offset while its encoders read the command.
# Source: a calibrated JSK PR2's URDF (jsk_robot, jsk_pr2_calibration) against the nominal
# pr2_description differs by about +10.0 mrad (r_shoulder_pan), +0.6 (r_shoulder_lift),
# +11.4 (r_upper_arm_roll), -4.4 (r_forearm_roll), +7.0 (r_wrist_flex); the elbow flex and the
# wrist roll are not among its differences. (Uncalibrated zero points can be off by 0.01-0.02 rad,
# pr2_controllers issue 406 on the belts; the calibrated figures are the ones used here.)
joint_offsets:
  r_shoulder_pan_joint: 0.0100
  r_shoulder_lift_joint: 0.0006
  r_upper_arm_roll_joint: 0.0114
  r_elbow_flex_joint: 0.0
  r_forearm_roll_joint: -0.0044
  r_wrist_flex_joint: 0.0070
  r_wrist_roll_joint: 0.0

# [rad] standard deviation of the measured joint positions. Source: the calibration behind that
# URDF assumes 1 mrad of joint noise.
joint_noise: 0.001

# No dead band: the 4 mrad of an earlier profile had no source; the joint loops below leave the
# arm off its command after a move instead, as the PR2's do.
backlash: 0.0

# The head camera where the calibration puts it. Source: the same calibrated URDF moves
# head_mount_kinect_rgb_joint by (-4.7, +7.0, -22.9) mm and rotates it by (-7.7, -31.4, 3.4) mrad
# (roll, pitch, yaw) against the nominal one. The cloud is still published in the URDF's
# (nominal) optical frame. The tilt alone would move what the robot sees 1 m away by ~3 cm, but
# the move down nearly cancels it at the tool: real_duster measured the perceived tip ~9 mm off.
camera_mount_error:
  joint: head_mount_kinect_rgb_joint
  xyz: [-0.0047, 0.0070, -0.0229]
  rpy: [-0.0077, -0.0314, 0.0034]

# [m] depth quantisation at 1 m, growing with the square of the depth (the Kinect's disparity
# steps: about 2.9 mm at 1 m); on top of the simulator's axial depth noise, which stays as it is.
depth_step_at_1m: 0.0029

# The joint loops under load. Source: the PR2's arm controllers are per-joint PID without gravity
# feed-forward, gains from pr2_controller_configuration/pr2_arm_controllers.yaml (r_arm_controller:
# p [N m/rad], i [N m/(rad s)], i_clamp [N m]; its goal tolerance is 0.02 rad). The load is the
# tool's weight and what the counterbalance leaves: the counterbalance qualification
# (pr2_self_test, qualification/tests/full_arm_test/counterbalance_controller.yaml) passes an arm
# with up to 2 N m of mean holding effort (avg_eff 2.0) at the shoulder lift and the elbow flex;
# the worst arm that passes is used. A loaded arm settles a few mrad off its command after a move
# until the integral term catches up (p / i, about 1.5 s).
pid_gains:
  r_shoulder_pan_joint: {p: 2400.0, i: 800.0, i_clamp: 4.0}
  r_shoulder_lift_joint: {p: 1200.0, i: 700.0, i_clamp: 4.0}
  r_upper_arm_roll_joint: {p: 1000.0, i: 600.0, i_clamp: 4.0}
  r_elbow_flex_joint: {p: 700.0, i: 450.0, i_clamp: 4.0}
  r_forearm_roll_joint: {p: 300.0, i: 300.0, i_clamp: 2.0}
  r_wrist_flex_joint: {p: 300.0, i: 300.0, i_clamp: 2.0}
  r_wrist_roll_joint: {p: 300.0, i: 300.0, i_clamp: 2.0}
counterbalance_residual:  # [N m]
  r_shoulder_lift_joint: 2.0
  r_elbow_flex_joint: 2.0
