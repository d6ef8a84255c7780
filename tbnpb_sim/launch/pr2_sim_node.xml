<launch>
  <!-- The pr2_sim node with its parameters: included by pr2_sim.launch (every argument comes from
       there, documented there), in the namespace it chooses. A fragment, not a launch file of its
       own (hence .xml: roslaunch's file check would ask for its arguments). -->
  <arg name="interface"/>
  <arg name="robot"/>
  <arg name="use_sim_time"/>
  <arg name="real_time_factor"/>
  <arg name="clock_rate"/>
  <arg name="camera_rate"/>
  <arg name="tool_type"/>
  <arg name="l_tool"/>
  <arg name="phi_tool"/>
  <arg name="camera_width"/>
  <arg name="camera_height"/>
  <arg name="control_mode"/>
  <arg name="profile"/>
  <arg name="real_profile"/>
  <arg name="seed"/>
  <arg name="lock_step_timeout"/>
  <arg name="lock_step_start_paused"/>
  <arg name="output"/>

  <node pkg="tbnpb_sim" type="pr2_sim" name="pr2_sim" output="$(arg output)" required="true">
    <rosparam file="$(find tbnpb_sim)/config/pr2_sim.yaml" command="load"/>
    <rosparam if="$(eval profile == 'real')" file="$(arg real_profile)" command="load"/>
    <param name="real_time_factor" value="$(eval 1.0 if robot else real_time_factor)"/>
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
    <param name="soft_limits" value="$(arg robot)"/>
    <param name="camera_thread" value="$(arg robot)"/>
    <param name="motors" value="$(arg robot)"/>
    <!-- behind the robot interface: what a real PR2 offers keeps its global name -->
    <remap if="$(arg robot)" from="joint_states" to="/joint_states"/>
    <remap if="$(arg robot)" from="r_arm_controller/command" to="/r_arm_controller/command"/>
    <remap if="$(arg robot)" from="kinect_head/depth_registered/points" to="/kinect_head/depth_registered/points"/>
    <remap if="$(arg robot)" from="robot_description" to="/robot_description"/>
    <remap if="$(arg robot)" from="pr2_ethercat/motors_halted" to="/pr2_ethercat/motors_halted"/>
    <remap if="$(arg robot)" from="pr2_ethercat/halt_motors" to="/pr2_ethercat/halt_motors"/>
    <remap if="$(arg robot)" from="pr2_ethercat/reset_motors" to="/pr2_ethercat/reset_motors"/>
  </node>
</launch>
