<launch>
  <!-- The whole tbnpb graph on the simulated MusashiLarm: simulator -> the method's nodes
       (method.launch, as in pr2_graph.launch) with the MusashiLarm's topics, frames and tool.
         musashi.launch (tbnpb_sim)          musashi_sim (muscles over LCM), conversion, bridge:
                                             /musashi/joint_states, tf, /head_camera/depth_registered/points
         tool_tip_perception (nodelets)      /tool_tip/measured
         /tbnpb/learning (tbnpb_learning)    p online from /musashi/command, /tbnpb/grasping_state, ...
         /tbnpb/controller (tbnpb_control)   action /tbnpb/controller/reach -> /musashi/command
       The experiments with the profile musashi (config/profiles/musashi.yaml) include this file. -->
  <arg name="model_path" default="" doc="the TBNPB model (required; launch_scripts/train_models writes models/musashi_stage{1,2}.tbnpb)"/>
  <arg name="controller_model_path" default="$(arg model_path)"
       doc="the model file the controller follows (the learning node's adapted_model_path in mode W)"/>
  <arg name="adapted_model_path" default=""/>
  <arg name="model_check_period" default="1.0" doc="[s] the controller checks its model file this often"/>
  <!-- as pr2_graph.launch: refine:=false iterations:=10 are the paper's settings -->
  <arg name="refine" default="true"/>
  <arg name="iterations" default="30"/>
  <arg name="state_path" default=""/>
  <arg name="initial_label" default="" doc="the trained state p starts at (empty: the PB table's centre)"/>
  <arg name="mode" default="p" doc="updater mode: p (the method), W (the baseline) or gauss_newton (p fitted)"/>
  <arg name="change_detection" default="false" doc="the updater drops the old grasp's samples on a detected change"/>
  <arg name="controller_direction" default="gradient" doc="the controller's: gradient (the paper's) or gauss_newton"/>
  <arg name="controller_mode" default="tbnpb"
       doc="tbnpb (the method), or geometric: the paper's geometric baseline (l 500 mm, phi 30 deg, psi 0)"/>
  <arg name="grasp_name" default="" doc="grasp1..grasp4 (a free grasp of the flexible hand), or empty: phi_tool / psi_tool"/>
  <arg name="phi_tool" default="0.5236" doc="[rad] of the geometric grasp (l_tool 0.5 m)"/>
  <arg name="psi_tool" default="0.0" doc="[rad]"/>
  <arg name="camera_rate" default="15.0" doc="[Hz] of the Astra S cloud"/>
  <arg name="use_sim_time" default="false"/>
  <arg name="real_time_factor" default="1.0"/>
  <arg name="lock_step" default="false"
       doc="with use_sim_time: simulated time waits for the nodes to process each muscle state, joint state and frame (tbnpb_common/lock_step_link.h)"/>
  <arg name="lock_step_start_paused" default="false"
       doc="in lock step: the simulator waits paused, republishing its first state, until someone starts it (~pause false; an experiment that takes part)"/>
  <arg name="lock_step_timeout" default="2.0" doc="[s] of wall time the simulator waits for a node in lock step"/>
  <arg name="lcm_url" default="udpm://239.255.76.67:7667?ttl=0" doc="the simulator's and the bridge's LCM (a port per graph)"/>
  <arg name="seed" default="1"/>
  <arg name="free_grasp_seed" default="1" doc="grasp1..grasp4 are drawn from it (the stage-2 data: 1)"/>
  <arg name="perception" default="true" doc="false: the learning node sees the simulator's ground truth instead"/>
  <!-- the muscles hold the arm 0.2-0.5 deg off the command near the working posture and, at the
       duster task's reference points (the elbow bent to about -2 rad), up to 3.6 deg off the elbow's
       (measured, test/rostest/musashi_perception.test): the PR2's 0.01 rad would wait out
       arrival_timeout on most moves -->
  <arg name="arrival_tolerance" default="0.07" doc="[rad] the controller counts the arm arrived this close"/>
  <arg name="output" default="log"/>

  <param name="/tbnpb/lock_step" value="$(arg lock_step)"/>
  <include file="$(find tbnpb_sim)/launch/musashi.launch">
    <arg name="use_sim_time" value="$(arg use_sim_time)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="camera_rate" value="$(arg camera_rate)"/>
    <arg name="lcm_url" value="$(arg lcm_url)"/>
    <arg name="grasp_name" value="$(arg grasp_name)"/>
    <arg name="phi_tool" value="$(arg phi_tool)"/>
    <arg name="psi_tool" value="$(arg psi_tool)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="free_grasp_seed" value="$(arg free_grasp_seed)"/>
    <arg name="output" value="$(arg output)"/>
    <arg name="lock_step_timeout" value="$(arg lock_step_timeout)"/>
    <arg name="lock_step_start_paused" value="$(arg lock_step_start_paused)"/>
    <!-- lock step: tf for every joint state (the muscle states' 200 Hz) -->
    <arg name="tf_rate" value="$(eval 400.0 if lock_step else 50.0)"/>
  </include>
  <!-- the same cloth as the PR2's (method.launch's surface_offset); u is the command (the
       muscles do not reach the commanded angles exactly; the model maps commands, as the paper's
       theta_ref) -->
  <include file="$(find launch_scripts)/launch/method.launch">
    <arg name="model_path" value="$(arg model_path)"/>
    <arg name="controller_model_path" value="$(arg controller_model_path)"/>
    <arg name="adapted_model_path" value="$(arg adapted_model_path)"/>
    <arg name="state_path" value="$(arg state_path)"/>
    <arg name="initial_label" value="$(arg initial_label)"/>
    <arg name="joint_states" value="/musashi/joint_states"/>
    <arg name="command" value="/musashi/command"/>
    <arg name="perception" value="$(arg perception)"/>
    <arg name="cloud" value="/head_camera/depth_registered/points"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="change_detection" value="$(arg change_detection)"/>
    <arg name="command_source" value="command"/>
    <arg name="model_check_period" value="$(arg model_check_period)"/>
    <arg name="refine" value="$(arg refine)"/>
    <arg name="iterations" value="$(arg iterations)"/>
    <arg name="controller_direction" value="$(arg controller_direction)"/>
    <arg name="controller_mode" value="$(arg controller_mode)"/>
    <arg name="arrival_tolerance" value="$(arg arrival_tolerance)"/>
    <!-- the elastic body's sway at rest is not measured yet: arrival by position as before -->
    <arg name="rest_velocity" value="0"/>
    <arg name="tool_frame" value="l_hand_tool_frame"/>
    <arg name="geometric_l_tool" value="0.5"/>
    <arg name="geometric_phi_tool" value="0.5236"/>
    <arg name="geometric_psi_tool" value="0.0"/>
    <!-- the baseline knows u only, as TBNPB does: the springy wrist is taken straight -->
    <arg name="geometric_fixed_joints"
         value="$(eval '{l_wrist_r_joint: 0.0, l_wrist_p_joint: 0.0}' if controller_mode == 'geometric' else '{}')"/>
    <!-- the MusashiLarm's tip box in base_link and its head camera (the defaults are the PR2's) -->
    <arg name="workspace_min" value="[0.4, -0.3, -0.7]"/>
    <arg name="workspace_max" value="[1.4, 0.9, 0.5]"/>
    <arg name="keep_out_frame" value="head_camera_link"/>
    <arg name="output" value="$(arg output)"/>
  </include>
</launch>
