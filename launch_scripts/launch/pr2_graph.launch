<launch>
  <!-- The whole tbnpb graph on the simulated PR2: simulator -> the method's nodes (method.launch:
       perception -> learning -> control).
         pr2_sim (tbnpb_sim)                 /joint_states, tf, the head camera's cloud
         tool_tip_perception (nodelets)      /tool_tip/measured
         /tbnpb/learning (tbnpb_learning)    p online, /tbnpb/grasping_state, /tbnpb/estimated_tool_tip
         /tbnpb/controller (tbnpb_control)   action /tbnpb/controller/reach -> /r_arm_controller/command
       The demo, the experiments and the whole-graph tests include this file. -->
  <arg name="model_path" default="" doc="the TBNPB model (required; launch_scripts/train_models writes models/stage{1,2}.tbnpb)"/>
  <arg name="controller_model_path" default="$(arg model_path)"
       doc="the model file the controller follows (the learning node's adapted_model_path in mode W)"/>
  <arg name="adapted_model_path" default=""/>
  <arg name="model_check_period" default="1.0" doc="[s] the controller checks its model file this often"/>
  <!-- beyond the paper, for precision (method.launch): refine:=false iterations:=10 are the paper's settings -->
  <arg name="refine" default="true"/>
  <arg name="iterations" default="30"/>
  <arg name="state_path" default=""/>
  <arg name="initial_label" default="" doc="the trained state p starts at (empty: the PB table's centre)"/>
  <arg name="mode" default="p" doc="updater mode: p (the paper's), W (the baseline) or gauss_newton (p fitted; the demo's default, docs/RESULTS.md, &quot;Defaults&quot;)"/>
  <arg name="change_detection" default="false" doc="the updater drops the old grasp's samples on a detected change"/>
  <arg name="controller_direction" default="gradient" doc="the controller's: gradient (the paper's) or gauss_newton (the demo's default)"/>
  <!-- the simulated PR2 here has no safety controller (pr2_sim's ~soft_limits is on only behind
       the robot interface): the controller plans to the limits it has, the hard ones, as the
       paper's simulator did; within the soft ones the duster task's targets at y -0.25 to -0.35 m
       were out of reach (the plans stopped 33-107 mm short of them, no descent) and the demo
       missed them by about 100 mm (control at rest, the 10 s before the push: 79.5 mm soft,
       12.0 mm hard) -->
  <arg name="joint_limits" default="hard" doc="the controller plans within the URDF's hard limits (hard) or its safety controllers' soft ones (soft: a real PR2, pr2_robot.launch)"/>
  <arg name="profile" default="sim" doc="simulator profile: sim or real"/>
  <arg name="real_profile" default="$(find tbnpb_sim)/config/real_profile.yaml" doc="the real profile's file"/>
  <arg name="tool_type" default="normal"/>
  <arg name="l_tool" default="0.5"/>
  <arg name="phi_tool" default="0.5236"/>
  <arg name="camera_width" default="640"/>
  <arg name="camera_height" default="480"/>
  <arg name="use_sim_time" default="false"/>
  <arg name="real_time_factor" default="1.0"/>
  <arg name="lock_step" default="false"
       doc="with use_sim_time: simulated time waits for the nodes to process each joint state and frame (tbnpb_common/lock_step_gate.h)"/>
  <arg name="seed" default="1"/>
  <arg name="perception" default="true" doc="false: the learning node sees the simulator's ground truth instead"/>
  <arg name="output" default="log"/>

  <arg name="lock_step_start_paused" default="false"
       doc="in lock step: the simulator waits paused, republishing its first state, until someone starts it (~pause false; an experiment that takes part)"/>
  <arg name="lock_step_timeout" default="2.0" doc="[s] of wall time the simulator waits for a node in lock step"/>
  <param name="/tbnpb/lock_step" value="$(arg lock_step)"/>
  <include file="$(find tbnpb_sim)/launch/pr2_sim.launch">
    <arg name="use_sim_time" value="$(arg use_sim_time)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="clock_rate" value="200"/>
    <arg name="profile" value="$(arg profile)"/>
    <arg name="real_profile" value="$(arg real_profile)"/>
    <arg name="lock_step_start_paused" value="$(arg lock_step_start_paused)"/>
    <arg name="lock_step_timeout" value="$(arg lock_step_timeout)"/>
    <arg name="tool_type" value="$(arg tool_type)"/>
    <arg name="l_tool" value="$(arg l_tool)"/>
    <arg name="phi_tool" value="$(arg phi_tool)"/>
    <arg name="camera_width" value="$(arg camera_width)"/>
    <arg name="camera_height" value="$(arg camera_height)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="output" value="$(arg output)"/>
  </include>
  <include file="$(find launch_scripts)/launch/method.launch">
    <arg name="model_path" value="$(arg model_path)"/>
    <arg name="controller_model_path" value="$(arg controller_model_path)"/>
    <arg name="adapted_model_path" value="$(arg adapted_model_path)"/>
    <arg name="state_path" value="$(arg state_path)"/>
    <arg name="initial_label" value="$(arg initial_label)"/>
    <arg name="perception" value="$(arg perception)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="change_detection" value="$(arg change_detection)"/>
    <arg name="model_check_period" value="$(arg model_check_period)"/>
    <arg name="refine" value="$(arg refine)"/>
    <arg name="iterations" value="$(arg iterations)"/>
    <arg name="controller_direction" value="$(arg controller_direction)"/>
    <arg name="joint_limits" value="$(arg joint_limits)"/>
    <arg name="output" value="$(arg output)"/>
  </include>
</launch>
