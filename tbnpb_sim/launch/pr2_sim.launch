<launch>
  <!-- The PR2 + duster simulator: the robot model and tf (robot_state_publisher) and the
       simulator node. (launch_scripts/launch/sim.launch adds rviz.) -->
  <arg name="use_sim_time" default="false" doc="publish /clock and run on simulated time"/>
  <arg name="real_time_factor" default="1.0" doc="0 = as fast as possible (needs use_sim_time)"/>
  <arg name="clock_rate" default="1000.0" doc="[Hz] of /clock with use_sim_time (lower for fast runs)"/>
  <arg name="camera_rate" default="15.0" doc="[Hz] of the head camera's cloud"/>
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

  <param name="/use_sim_time" value="$(arg use_sim_time)"/>
  <include file="$(find tbnpb_sim)/launch/robot_model.launch"/>
  <node pkg="tbnpb_sim" type="pr2_sim" name="pr2_sim" output="$(arg output)" required="true">
    <rosparam file="$(find tbnpb_sim)/config/pr2_sim.yaml" command="load"/>
    <rosparam if="$(eval profile == 'real')" file="$(arg real_profile)" command="load"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="clock_rate" value="$(arg clock_rate)"/>
    <param name="camera_rate" value="$(arg camera_rate)"/>
    <param name="tool_type" value="$(arg tool_type)"/>
    <param name="l_tool" value="$(arg l_tool)"/>
    <param name="phi_tool" value="$(arg phi_tool)"/>
    <param name="camera_width" value="$(arg camera_width)"/>
    <param name="camera_height" value="$(arg camera_height)"/>
    <param name="control_mode" value="$(arg control_mode)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="lock_step_start_paused" value="$(arg lock_step_start_paused)"/>
    <param name="lock_step_timeout" value="$(arg lock_step_timeout)"/>
  </node>
</launch>
