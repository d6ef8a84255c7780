# The online grasping-state updater: the method's values (tunable at runtime through
# dynamic_reconfigure on /tbnpb/learning).
enabled: true
c_collect_deg: 10.0   # C_collect [deg]: collect when the command moved more than this
n_thre: 10            # N_thre: update once more than this many samples are buffered
n_max: 20             # N_max: ring buffer size
n_epoch: 3            # N_epoch: momentum-SGD steps per update, batch = whole buffer
lr_p: 0.1             # learning rate on p (mode p)
lr_w: 0.01            # learning rate on the weights (mode W, the baseline)
momentum: 0.9
pairing_tolerance: 0.1  # [s] a measured tip pairs with the joint state nearest its stamp within this
max_tip_age: 1.0        # [s] older tips are ignored
estimate_rate: 10.0     # [Hz] of /tbnpb/estimated_tool_tip
