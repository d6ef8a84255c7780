# The MusashiLarm robot profile of the experiments (launch_scripts/experiment --profile musashi):
# the same keys as pr2.yaml. The graph is the musculoskeletal simulator (muscles over LCM) with
# the method's nodes; the models are the geometric simulator's (stage 1) and, fine-tuned on the
# musculoskeletal arm's free grasps, stage 2 (launch_scripts/train_models).
name: musashi
graph: [launch_scripts, musashi_graph.launch]     # package, launch file
simulator: /musashi_sim       # its services and ~initial_positions (the working posture)
models:
  sim: musashi_stage1.tbnpb    # the geometric simulator: l500 x phi {0, 30, 60} x psi {-30, 0, 30}
  real: musashi_stage2.tbnpb   # fine-tuned on the musculoskeletal arm (grasp1..grasp4)
frame: base_link
# u: the 5 commanded joints; the 2-DOF wrist is not commanded (held by springs).
joints: [l_shoulder_p_joint, l_shoulder_r_joint, l_shoulder_y_joint, l_elbow_p_joint, l_elbow_y_joint]
command: /musashi/command
# The simulator waits for the graph in lock step (experiment --lock-step), the experiment too.
lock_step: true
# adapt_push's push: 15 N down at the stick's end for 0.2 s deflects the hand of springs beyond
# its 26 deg elastic range, so the grasp moves (by ~23 deg from a level stick: tbnpb_sim's gtest)
push: {force: [0.0, 0.0, -15.0], frame: base_link, duration: 0.2}
# The second phase of control_update_p_vs_w stays near this very different posture: the upper
# arm yawed in and lifted out, the elbow bent 0.5 rad more, the forearm turned; every joint
# within 0.5 rad of the working posture (-0.6, 0.15, 0, -0.9, 0), inside the +-0.6 rad the
# stage-1 data cover, the tip in the head camera's view (about (0.86, 0.19, -0.28) m with the
# tool at phi 30; perception 5-24 mm off over the test's seven grasps, test_musashi_perception).
other_posture: [-0.5, 0.5, -0.4, -1.4, 0.5]
task: musashi_duster_task.yaml   # the duster task's geometry (launch_scripts/config/)
