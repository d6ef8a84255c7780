<launch>
  <!-- The MusashiLarm simulator with rviz: the arm, its muscles coloured by tension, the duster
       and the head camera's cloud. Move it with
         rostopic pub -1 /musashi/command trajectory_msgs/JointTrajectory "{joint_names: [l_elbow_p_joint],
           points: [{positions: [-1.4], time_from_start: {secs: 2}}]}" -->
  <arg name="rviz" default="true"/>
  <arg name="use_sim_time" default="false"/>
  <arg name="real_time_factor" default="1.0"/>
  <arg name="camera_rate" default="15.0"/>
  <arg name="lcm_url" default="udpm://239.255.76.67:7667?ttl=0"/>
  <arg name="output" default="log"/>
  <include file="$(find tbnpb_sim)/launch/musashi.launch">
    <arg name="use_sim_time" value="$(arg use_sim_time)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="camera_rate" value="$(arg camera_rate)"/>
    <arg name="lcm_url" value="$(arg lcm_url)"/>
    <arg name="output" value="$(arg output)"/>
  </include>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find launch_scripts)/rviz/musashi.rviz"/>
</launch>
