# The duster task of the method (launch_scripts/scripts/duster_task). The reference point is
# chosen so that the motion (0.5 m in -y, 0.2 m out in x and down in z) stays in front of the
# head camera and within the postures the models were trained on.
reference: [0.8, 0.15, 1.6]   # [m] in base_link
dy: 0.1                       # [m] y step
dxz: [0.2, -0.2]              # [m] out-and-back move in (x, z)
y_span: 0.5                   # [m] then the y direction reverses
y_direction: -1.0
alpha: 0.3                    # weight of "stay near the reference posture" [m/rad]
dwell: 1.0                    # [s] the tool is held at each target after the arm arrived, so that
                              # its cloth comes to rest there (the demo scores control at rest)
# reference_posture: default the simulator's initial posture (/pr2_sim/initial_positions)
