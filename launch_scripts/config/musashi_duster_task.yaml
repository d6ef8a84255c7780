# The duster task on the MusashiLarm (launch_scripts/scripts/duster_task, collect_data's task
# postures, the experiments with --profile musashi), with the tool at (l 500 mm, phi 30 deg,
# psi 0): the PR2's motion at half size. From the reference the tip moves 0.25 m in -y in
# 0.05 m steps, with (0.1, -0.1) m out and back in (x, z) before each step.
#
# Why half size, and alpha 0.05 instead of the PR2's 0.3 (checked on the geometric model,
# tbnpb_control's GeometricModel = KDL within 1e-9 m; the controller's objective
# ||tip - target|| + alpha ||u - u_working|| minimised on it, i.e. with an exact model):
# the working posture (-0.6, 0.15, 0, -0.9, 0) holds the tip at (0.90, 0.36, -0.38) m, 1.05 m
# from the shoulder, where the 0.61 m arm with the stick at 30 deg reaches at most 1.07 m, and
# the out-and-back move points along the arm. The full-size motion is reachable within the
# joint limits and in view (reference (0.8, 0.45, 0.05): every target within 0.1 mm by IK,
# 19 x 15 deg off the camera's axis, 0.76-1.15 m), but only with the elbow bent to about -2 rad,
# at least 1.0 rad from the working posture on one joint (1.15 along damped least squares):
# outside the +-0.6 rad the stage-1 data are collected in. With alpha 0.3 the controller's optimum
# stays 125-197 mm short of its reference points (the ~1.2 rad they take cost more, 0.3 m/rad x
# 1.2 rad, than the 0.28 m they bring the tip); alpha 0.05 reaches them. At half size, from this reference, alpha 0.05 reaches every
# target (< 0.1 mm) within 0.57 rad of the working posture (alpha 0.3: up to 34 mm short), in
# view: within 11 deg of the Astra S's axis horizontally (half-angle 30), 21 deg vertically
# (24.75), 0.87-1.06 m away (0.4-2 m); perception measured 4-6 mm off at its corners.
# The full-size motion: reference [0.8, 0.45, 0.05], dy 0.1, dxz [0.2, -0.2], y_span 0.5, alpha
# <= 0.05, and models trained to about +-1.2 rad.
reference: [0.95, 0.35, 0.1]  # [m] in base_link
dy: 0.05                      # [m] y step
dxz: [0.1, -0.1]              # [m] out-and-back move in (x, z)
y_span: 0.25                  # [m] then the y direction reverses
y_direction: -1.0             # towards the body's middle first
alpha: 0.05                   # weight of "stay near the reference posture" [m/rad]
# the working posture (tbnpb_sim/config/musashi_sim.yaml initial_positions), in the order of
# the profile's joints (l_shoulder_p, l_shoulder_r, l_shoulder_y, l_elbow_p, l_elbow_y)
reference_posture: [-0.6, 0.15, 0.0, -0.9, 0.0]
