# The tool-tip controller: the method's optimiser values, and how commands are executed.
iterations: 10            # N_control_epoch
line_search_size: 30      # N_control_batch
gamma_max: 0.5
alpha: 0.0                # constraint weight when a goal gives none (goal alpha < 0)
refine: false             # beyond the paper: adapt the step range near the target
damping: 0.01             # [m] direction gauss_newton (launch arg): damped least squares
goal_tolerance: 0.03      # [m] estimated tip error counted as reached
trajectory_duration: 2.0  # [s] at least; longer where the joints' or the tip's speed limit needs it
arrival_tolerance: 0.01   # [rad] the arm has arrived when every joint is this close
arrival_timeout: 5.0      # [s] beyond the trajectory's duration
stream_rate: 5.0          # [Hz] of the streaming mode (~target)
target_timeout: 1.0       # [s] a target not streamed again within this is dropped (not tracked)
model_check_period: 1.0  # [s] how often the model file is checked for changes
mode: tbnpb               # or geometric: the baseline (a rigid tool on the URDF, numerical IK)
geometric_l_tool: 0.5     # [m] the baseline's tool
geometric_phi_tool: 0.5236  # [rad]
geometric_psi_tool: 0.0
# Safety (tbnpb_control/README.md, "Safety on a real PR2")
joint_limits: soft              # soft: plan within the URDF's <safety_controller> soft limits (hard elsewhere); or hard
max_joint_speed_fraction: 0.5   # every joint at most this fraction of its URDF <limit velocity> (1 rad/s without one)
max_tip_speed: 0.25             # [m/s] the estimated tool tip's mean speed along its path, at most
hold_duration: 0.25             # [s] the hold (preemption, timeout, abort): the current posture reached in this
joint_state_timeout: 0.5        # [s, wall clock] older joint states: goals refused, a move stopped
grasping_state_timeout: 0.0     # [s, wall clock] an older p (once one was received): goals refused; 0: not
                                # checked (the learning node publishes p only when a sample changes it)
max_consecutive_failures: 5     # executed goals in a row that fail, then moving goals are refused until ~reset_failures
enable_streaming: false         # track ~target (PointStamped) at all; switch at runtime with ~enable_streaming (SetBool)
workspace_min: [0.3, -0.6, 0.9]  # [m] the tool tip's box in the model's frame (base_link): targets, plans and
workspace_max: [1.3, 0.6, 2.0]   # their estimated paths outside it are refused
keep_out_frame: head_mount_kinect_rgb_link  # a keep-out sphere about this frame's origin (empty: none)
keep_out_radius: 0.25           # [m]
trust_region_k: 2.0             # plans are refused beyond the training mean +- k std of u (the model file's
trust_region: 0.1               # [rad] normalisation) plus this margin, on any joint
