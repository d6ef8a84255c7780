<launch>
  <!-- The method's nodes, the same on every robot and simulator: perception of the tool tip
       (tbnpb_perception), the learning node that estimates p online (tbnpb_learning) and the
       controller that moves the tip (tbnpb_control). The robot's graph includes this file with
       its topics, frames and tool: pr2_graph.launch (the simulated PR2), musashi_graph.launch (the
       simulated MusashiLarm), pr2_robot.launch (a real PR2). The defaults are the PR2's. -->
  <!-- models and state -->
  <arg name="model_path" default="" doc="the TBNPB model (required)"/>
  <arg name="controller_model_path" default="$(arg model_path)"
       doc="the model file the controller follows (the learning node's adapted_model_path in mode W)"/>
  <arg name="adapted_model_path" default=""/>
  <arg name="state_path" default="" doc="where p is kept across restarts (empty: not kept)"/>
  <arg name="initial_label" default="" doc="the trained state p starts at (empty: the PB table's centre)"/>
  <!-- the robot's topics -->
  <arg name="joint_states" default="/joint_states"/>
  <arg name="command" default="/r_arm_controller/command" doc="the arm's trajectory command"/>
  <!-- perception -->
  <arg name="perception" default="true" doc="false: the learning node sees the simulator's ground truth instead"/>
  <arg name="cloud" default="/kinect_head/depth_registered/points" doc="the head camera's organised XYZRGB cloud"/>
  <arg name="manager" default="tool_tip_perception_manager"/>
  <arg name="launch_manager" default="true" doc="false: load perception into an existing manager (the camera driver's)"/>
  <arg name="perception_params" default="$(find tbnpb_perception)/config/tool_tip_perception.yaml"/>
  <!-- the tip lies 2/3 of a cloth ball's radius (25 mm) behind the surface the camera sees -->
  <arg name="surface_offset" default="0.0167" doc="[m] the tip behind the cloth's visible surface"/>
  <!-- learning -->
  <arg name="mode" default="p" doc="updater mode: p (the paper's), W (the baseline) or gauss_newton (p fitted)"/>
  <arg name="change_detection" default="false" doc="the updater drops the old grasp's samples on a detected change"/>
  <arg name="command_source" default="joint_states" doc="u from the joint states (the PR2) or the command (the MusashiLarm)"/>
  <arg name="continuous_joints" default="[]" doc="joints the robot reports unwrapped"/>
  <arg name="pair_at_rest_window" default="0.0" doc="[s] pair only tips seen with the arm at rest over this long (0: every tip)"/>
  <!-- control: the refined line search with 30 iterations (tbnpb_control/README.md: about 1 cm
       instead of about 4 cm of optimiser error); refine:=false iterations:=10 are the paper's -->
  <arg name="refine" default="true"/>
  <arg name="iterations" default="30"/>
  <arg name="controller_direction" default="gradient" doc="the controller's: gradient (the paper's) or gauss_newton"/>
  <arg name="controller_mode" default="tbnpb" doc="tbnpb (the method), or geometric: the geometric baseline"/>
  <arg name="model_check_period" default="1.0" doc="[s] the controller checks its model file this often"/>
  <arg name="joint_limits" default="soft" doc="plan within the safety controllers' soft limits (soft: a real PR2) or the URDF's hard ones"/>
  <arg name="arrival_tolerance" default="0.01" doc="[rad] the controller counts the arm arrived this close"/>
  <arg name="rest_velocity" default="0.02" doc="[rad/s] arrived also means slower than this (0: by position only)"/>
  <arg name="tool_frame" default="r_gripper_tool_frame"/>
  <arg name="geometric_l_tool" default="0.5"/>
  <arg name="geometric_phi_tool" default="0.5236"/>
  <arg name="geometric_psi_tool" default="0.0"/>
  <arg name="geometric_fixed_joints" default="{}"/>
  <arg name="workspace_min" default="[0.3, -0.6, 0.9]" doc="the tip's box in the model's frame [m]"/>
  <arg name="workspace_max" default="[1.3, 0.6, 2.0]"/>
  <arg name="keep_out_frame" default="head_mount_kinect_rgb_link" doc="the head camera, which the tool keeps away from"/>
  <arg name="output" default="log"/>

  <include if="$(arg perception)" file="$(find tbnpb_perception)/launch/tool_tip_perception.launch">
    <arg name="input" value="$(arg cloud)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="launch_manager" value="$(arg launch_manager)"/>
    <arg name="params" value="$(arg perception_params)"/>
    <arg name="surface_offset" value="$(arg surface_offset)"/>
  </include>
  <include file="$(find tbnpb_learning)/launch/learning.launch">
    <arg name="model_path" value="$(arg model_path)"/>
    <arg name="adapted_model_path" value="$(arg adapted_model_path)"/>
    <arg name="state_path" value="$(arg state_path)"/>
    <arg name="initial_label" value="$(arg initial_label)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="change_detection" value="$(arg change_detection)"/>
    <arg name="command_source" value="$(arg command_source)"/>
    <arg name="command" value="$(arg command)"/>
    <arg name="joint_states" value="$(arg joint_states)"/>
    <arg name="measured_tip" value="$(eval '/tool_tip/measured' if arg('perception') else '/tbnpb_sim/ground_truth/tool_tip')"/>
    <arg name="continuous_joints" value="$(arg continuous_joints)"/>
    <arg name="pair_at_rest_window" value="$(arg pair_at_rest_window)"/>
    <arg name="output" value="$(arg output)"/>
  </include>
  <include file="$(find tbnpb_control)/launch/tool_tip_controller.launch">
    <arg name="model_path" value="$(arg controller_model_path)"/>
    <arg name="command" value="$(arg command)"/>
    <arg name="joint_states" value="$(arg joint_states)"/>
    <arg name="model_check_period" value="$(arg model_check_period)"/>
    <arg name="refine" value="$(arg refine)"/>
    <arg name="iterations" value="$(arg iterations)"/>
    <arg name="direction" value="$(arg controller_direction)"/>
    <arg name="mode" value="$(arg controller_mode)"/>
    <arg name="joint_limits" value="$(arg joint_limits)"/>
    <arg name="arrival_tolerance" value="$(arg arrival_tolerance)"/>
    <arg name="rest_velocity" value="$(arg rest_velocity)"/>
    <arg name="tool_frame" value="$(arg tool_frame)"/>
    <arg name="geometric_l_tool" value="$(arg geometric_l_tool)"/>
    <arg name="geometric_phi_tool" value="$(arg geometric_phi_tool)"/>
    <arg name="geometric_psi_tool" value="$(arg geometric_psi_tool)"/>
    <arg name="geometric_fixed_joints" value="$(arg geometric_fixed_joints)"/>
    <arg name="workspace_min" value="$(arg workspace_min)"/>
    <arg name="workspace_max" value="$(arg workspace_max)"/>
    <arg name="keep_out_frame" value="$(arg keep_out_frame)"/>
    <arg name="output" value="$(arg output)"/>
  </include>
</launch>
