<launch>
  <!-- The PR2 + duster simulator: the robot model and tf (robot_state_publisher) and the
       simulator node. (launch_scripts/launch/pr2_sim.launch adds rviz.)

       interface:=robot puts the simulator behind what a real PR2 offers, and nothing else:
       /joint_states, /r_arm_controller/command, /kinect_head/depth_registered/points at the
       Kinect's 30 Hz, /robot_description and tf from robot_state_publisher, the wall clock at
       real time (no /clock), the arm held within its soft limits. The simulator's own services,
       ground truth and markers go under /simulator/ (e.g. /simulator/pr2_sim/set_grasp_state,
       /simulator/tbnpb_sim/ground_truth/tool_tip), which no node of the stack is told about:
       only the scoring and the test operator use them. -->
  <arg name="interface" default="simulator" doc="simulator (its services under /pr2_sim) or robot (a real PR2's interface only)"/>
  <arg name="robot" value="$(eval interface == 'robot')"/>
  <arg name="use_sim_time" default="false" doc="publish /clock and run on simulated time (not with interface:=robot)"/>
  <arg name="real_time_factor" default="1.0" doc="0 = as fast as possible (needs use_sim_time)"/>
  <arg name="clock_rate" default="1000.0" doc="[Hz] of /clock with use_sim_time (lower for fast runs)"/>
  <arg name="camera_rate" default="$(eval 30.0 if interface == 'robot' else 15.0)" doc="[Hz] of the head camera's cloud (the Kinect's 30 behind the robot interface)"/>
  <arg name="tool_type" default="normal"/>
  <arg name="l_tool" default="0.5"/>
  <arg name="phi_tool" default="0.5236" doc="[rad]"/>
  <arg name="camera_width" default="640"/>
  <arg name="camera_height" default="480"/>
  <arg name="control_mode" default="pd" doc="pd or kinematic"/>
  <arg name="profile" default="sim" doc="sim, or real: a real PR2 (config/real_profile.yaml)"/>
  <arg name="real_profile" default="$(find tbnpb_sim)/config/real_profile.yaml"
       doc="the real profile's file (profile:=real); another one for a part of its errors"/>
  <arg name="seed" default="1"/>
  <arg name="lock_step_timeout" default="2.0" doc="[s] of wall time to wait for a node in lock step"/>
  <arg name="lock_step_start_paused" default="false"
       doc="in lock step (/tbnpb/lock_step): start paused, republishing the first state until ~pause false"/>
  <arg name="output" default="log"/>

  <param name="/use_sim_time" value="$(eval use_sim_time and not robot)"/>
  <include file="$(find tbnpb_description)/launch/pr2_model.launch"/>
  <!-- the node, in /simulator/ behind the robot interface (pr2_sim_node.xml) -->
  <group if="$(arg robot)" ns="simulator">
    <include file="$(find tbnpb_sim)/launch/pr2_sim_node.xml" pass_all_args="true"/>
  </group>
  <include unless="$(arg robot)" file="$(find tbnpb_sim)/launch/pr2_sim_node.xml" pass_all_args="true"/>
</launch>
