<launch>
  <!-- The MusashiLarm simulator node alone (its muscles on LCM; see tbnpb_sim/README.md).
       tbnpb_sim/launch/musashi.launch adds the model, the conversion service and the bridge. -->
  <arg name="use_sim_time" default="false" doc="publish /clock and run on simulated time"/>
  <arg name="real_time_factor" default="1.0" doc="0 = as fast as possible (needs use_sim_time)"/>
  <arg name="camera_rate" default="15.0" doc="[Hz] of the head camera's cloud"/>
  <arg name="lcm_url" default="udpm://239.255.76.67:7667?ttl=0" doc="ttl=0 keeps LCM on this host"/>
  <arg name="grasp_name" default="" doc="grasp1..grasp4, or empty for the geometric grasp below"/>
  <arg name="phi_tool" default="0.5236" doc="[rad]"/>
  <arg name="psi_tool" default="0.0" doc="[rad]"/>
  <arg name="free_grasp_seed" default="1" doc="grasp1..grasp4 are drawn from it"/>
  <arg name="seed" default="1"/>
  <arg name="respawn" default="false" doc="restart the simulator when it dies (tests of the bridge)"/>
  <arg name="output" default="log"/>
  <arg name="lock_step_timeout" default="2.0" doc="[s] of wall time to wait for a node in lock step"/>
  <arg name="lock_step_start_paused" default="false"
       doc="in lock step (/tbnpb/lock_step): start paused, republishing the first state until ~pause false"/>
  <node pkg="tbnpb_sim" type="musashi_sim" name="musashi_sim" output="$(arg output)" respawn="$(arg respawn)"
        required="$(eval not respawn)">
    <rosparam file="$(find tbnpb_sim)/config/musashi_sim.yaml" command="load"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="camera_rate" value="$(arg camera_rate)"/>
    <param name="lcm_url" value="$(arg lcm_url)"/>
    <param name="grasp_name" value="$(arg grasp_name)"/>
    <param name="phi_tool" value="$(arg phi_tool)"/>
    <param name="psi_tool" value="$(arg psi_tool)"/>
    <param name="free_grasp_seed" value="$(arg free_grasp_seed)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="lock_step_timeout" value="$(arg lock_step_timeout)"/>
    <param name="lock_step_start_paused" value="$(arg lock_step_start_paused)"/>
  </node>
  <param name="/use_sim_time" value="$(arg use_sim_time)"/>
</launch>
