<launch>
  <!-- The ReachToolTip action server (/tbnpb/controller/reach): optimises the joint command
       through the model with the learning node's current p and sends it to the arm. The
       defaults are the PR2's; the MusashiLarm's values are in launch_scripts/launch/musashi_graph.launch. -->
  <arg name="model_path" default="" doc="the model file the learning node uses (required)"/>
  <arg name="command" default="/r_arm_controller/command"/>
  <arg name="joint_states" default="/joint_states" doc="sensor_msgs/JointState with (at least) the model's joints"/>
  <arg name="model_check_period" default="1.0" doc="[s] how often the model file is checked for changes"/>
  <arg name="refine" default="false" doc="beyond the paper: adapt the line-search range near the target"/>
  <arg name="iterations" default="10" doc="N_control_epoch (the paper: 10)"/>
  <arg name="direction" default="gradient"
       doc="gradient (the paper's) or gauss_newton: damped least squares on the tip residual"/>
  <arg name="arrival_tolerance" default="0.01" doc="[rad] the arm has arrived when every joint is this close"/>
  <arg name="rest_velocity" default="0.02"
       doc="[rad/s] ... and slower than this on every joint, the trajectory's time over (0: no rest test)"/>
  <arg name="mode" default="tbnpb" doc="tbnpb, or geometric: the baseline (a rigid tool on the URDF, numerical IK)"/>
  <arg name="tool_frame" default="r_gripper_tool_frame" doc="the geometric mode's frame that holds the tool"/>
  <arg name="geometric_l_tool" default="0.5" doc="[m] the geometric mode's tool"/>
  <arg name="geometric_phi_tool" default="0.5236" doc="[rad]"/>
  <arg name="geometric_psi_tool" default="0.0" doc="[rad]"/>
  <arg name="geometric_fixed_joints" default="{}"
       doc="YAML map joint: position [rad] of chain joints outside u that the geometric mode holds (others follow joint_states)"/>
  <arg name="joint_limits" default="soft"
       doc="soft: plan within the URDF's safety_controller soft limits (a real PR2's safety controllers stop the arm there); hard: the hard limits"/>
  <arg name="enable_streaming" default="false" doc="track ~target (geometry_msgs/PointStamped) at all (~enable_streaming SetBool switches it)"/>
  <arg name="motors_halted" default="/pr2_ethercat/motors_halted" doc="std_msgs/Bool, true while the motors are halted (run-stop)"/>
  <arg name="workspace_min" default="[0.3, -0.6, 0.9]"
       doc="[m] the tool tip's box in the model's frame (the PR2's default contains the duster task); targets, plans and their paths outside it are refused"/>
  <arg name="workspace_max" default="[1.3, 0.6, 2.0]" doc="[m]"/>
  <arg name="keep_out_frame" default="head_mount_kinect_rgb_link"
       doc="a keep-out sphere about this frame's origin (the head camera; empty: none)"/>
  <arg name="keep_out_radius" default="0.25" doc="[m]"/>
  <arg name="output" default="log"/>
  <node ns="tbnpb" pkg="tbnpb_control" type="tool_tip_controller" name="controller" output="$(arg output)">
    <param name="model_path" value="$(arg model_path)"/>
    <rosparam file="$(find tbnpb_control)/config/controller.yaml" command="load"/>
    <param name="model_check_period" value="$(arg model_check_period)"/>
    <param name="refine" value="$(arg refine)"/>
    <param name="iterations" value="$(arg iterations)"/>
    <param name="direction" value="$(arg direction)"/>
    <param name="arrival_tolerance" value="$(arg arrival_tolerance)"/>
    <param name="rest_velocity" value="$(arg rest_velocity)"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="tool_frame" value="$(arg tool_frame)"/>
    <param name="geometric_l_tool" value="$(arg geometric_l_tool)"/>
    <param name="geometric_phi_tool" value="$(arg geometric_phi_tool)"/>
    <param name="geometric_psi_tool" value="$(arg geometric_psi_tool)"/>
    <rosparam param="geometric_fixed_joints" subst_value="true">$(arg geometric_fixed_joints)</rosparam>
    <param name="joint_limits" value="$(arg joint_limits)"/>
    <param name="enable_streaming" value="$(arg enable_streaming)"/>
    <rosparam param="workspace_min" subst_value="true">$(arg workspace_min)</rosparam>
    <rosparam param="workspace_max" subst_value="true">$(arg workspace_max)</rosparam>
    <param name="keep_out_frame" value="$(arg keep_out_frame)"/>
    <param name="keep_out_radius" value="$(arg keep_out_radius)"/>
    <remap from="motors_halted" to="$(arg motors_halted)"/>
    <remap from="joint_states" to="$(arg joint_states)"/>
    <remap from="robot_description" to="/robot_description"/>
    <remap from="command" to="$(arg command)"/>
  </node>
</launch>
