# The tool-tip controller: the method's optimiser values, and how commands are executed.
iterations: 10            # N_control_epoch
line_search_size: 30      # N_control_batch
gamma_max: 0.5
alpha: 0.0                # constraint weight when a goal gives none (goal alpha < 0)
refine: false             # beyond the paper: adapt the step range near the target
damping: 0.01             # [m] direction gauss_newton (launch arg): damped least squares
goal_tolerance: 0.03      # [m] estimated tip error counted as reached
trajectory_duration: 2.0  # [s] at least; longer for moves over 1 rad/s
arrival_tolerance: 0.01   # [rad] the arm has arrived when every joint is this close
arrival_timeout: 5.0      # [s] beyond the trajectory's duration
stream_rate: 5.0          # [Hz] of the streaming mode (~target)
target_timeout: 1.0       # [s] a target not streamed again within this is dropped (not tracked)
model_check_period: 1.0  # [s] how often the model file is checked for changes
mode: tbnpb               # or geometric: the baseline (a rigid tool on the URDF, numerical IK)
geometric_l_tool: 0.5     # [m] the baseline's tool
geometric_phi_tool: 0.5236  # [rad]
geometric_psi_tool: 0.0
