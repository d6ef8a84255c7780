<launch>
  <!-- The MusashiLarm on its simulator: the model and tf (musashi_model.launch), musashi_sim (its
       muscles on LCM), and the robot's own low level on top (tbnpb_musashi's musashi_low_level.launch:
       the joint-muscle conversion service and the bridge between LCM and ROS).
       Command the arm with a trajectory_msgs/JointTrajectory on /musashi/command; read
       /musashi/joint_states, /musashi/muscle_states and the bridge's /diagnostics.
       (launch_scripts/launch/musashi_sim.launch adds rviz.) -->
  <arg name="use_sim_time" default="false" doc="publish /clock and run on simulated time"/>
  <arg name="real_time_factor" default="1.0" doc="0 = as fast as possible (needs use_sim_time)"/>
  <arg name="camera_rate" default="15.0" doc="[Hz] of the head camera's cloud"/>
  <arg name="lcm_url" default="udpm://239.255.76.67:7667?ttl=0" doc="the simulator's and the bridge's LCM"/>
  <arg name="grasp_name" default="" doc="grasp1..grasp4 (a free grasp), or empty for the geometric grasp below"/>
  <arg name="phi_tool" default="0.5236" doc="[rad] of the geometric grasp"/>
  <arg name="psi_tool" default="0.0" doc="[rad] of the geometric grasp"/>
  <arg name="seed" default="1"/>
  <arg name="free_grasp_seed" default="1" doc="grasp1..grasp4 are drawn from it"/>
  <arg name="respawn" default="false" doc="restart the simulator when it dies (tests of the bridge)"/>
  <arg name="output" default="log"/>
  <arg name="lock_step_timeout" default="2.0" doc="[s] of wall time the simulator waits for a node in lock step"/>
  <arg name="lock_step_start_paused" default="false"
       doc="in lock step (/tbnpb/lock_step): the simulator starts paused, republishing its first state until ~pause false"/>
  <arg name="tf_rate" default="50.0" doc="[Hz] of robot_state_publisher at most (400: tf for every joint state)"/>
  <arg name="urdf" default="$(find tbnpb_description)/urdf/musashi_larm.urdf" doc="the arm's URDF (on /robot_description)"/>

  <include file="$(find tbnpb_description)/launch/musashi_model.launch">
    <arg name="urdf" value="$(arg urdf)"/>
    <arg name="tf_rate" value="$(arg tf_rate)"/>
  </include>
  <include file="$(find tbnpb_sim)/launch/musashi_sim_node.launch">
    <arg name="use_sim_time" value="$(arg use_sim_time)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="camera_rate" value="$(arg camera_rate)"/>
    <arg name="lcm_url" value="$(arg lcm_url)"/>
    <arg name="grasp_name" value="$(arg grasp_name)"/>
    <arg name="phi_tool" value="$(arg phi_tool)"/>
    <arg name="psi_tool" value="$(arg psi_tool)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="free_grasp_seed" value="$(arg free_grasp_seed)"/>
    <arg name="respawn" value="$(arg respawn)"/>
    <arg name="output" value="$(arg output)"/>
    <arg name="lock_step_timeout" value="$(arg lock_step_timeout)"/>
    <arg name="lock_step_start_paused" value="$(arg lock_step_start_paused)"/>
  </include>
  <include file="$(find tbnpb_musashi)/launch/musashi_low_level.launch">
    <arg name="lcm_url" value="$(arg lcm_url)"/>
    <arg name="output" value="$(arg output)"/>
  </include>
</launch>
