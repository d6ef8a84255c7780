# The PR2 robot profile of the experiments (launch_scripts/experiment --profile pr2): which graph
# to start, with which models, and the duster task's geometry. Another robot (the MusashiLarm)
# gets its own file with the same keys; the experiment code does not change.
name: pr2
graph: [launch_scripts, pr2_graph.launch]       # package, launch file
models:
  sim: stage1.tbnpb        # trained on the simulator profile (launch_scripts/train_models)
  real: stage2.tbnpb       # fine-tuned on the real profile
frame: base_link
simulator: /pr2_sim            # its services and initial_positions
# The simulator waits for the graph in lock step (experiment --lock-step), the experiment too.
lock_step: true
command: /r_arm_controller/command   # the arm's trajectory command
# adapt_push's push: 8 N down in the gripper frame for 0.1 s (the grasp slips)
push: {force: [0.0, 0.0, -8.0], frame: r_gripper_tool_frame, duration: 0.1}
joints: [r_shoulder_pan_joint, r_shoulder_lift_joint, r_upper_arm_roll_joint, r_elbow_flex_joint,
         r_forearm_roll_joint, r_wrist_flex_joint, r_wrist_roll_joint]
# The duster task stays near the simulator's initial posture (alpha 0.3); the second phase of
# control_update_p_vs_w stays near this very different one (the upper arm rolled, the forearm
# and the wrist turned), within the postures the models were trained on.
other_posture: [-0.2, 0.2, 0.15, -0.5, -0.3, -1.5, -0.45]
task: pr2_duster_task.yaml        # the duster task's geometry (launch_scripts/config/)
