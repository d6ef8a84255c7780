<launch>
  <!-- The MusashiLarm's low level on the ROS side, the same behind the robot's boards and behind
       musashi_sim: the joint-muscle conversion service and the bridge between ROS and the
       boards' LCM. Command the arm with a trajectory_msgs/JointTrajectory on /musashi/command;
       read /musashi/joint_states, /musashi/muscle_states and the bridge's /diagnostics. Needs
       /robot_description (tbnpb_description's musashi_model.launch). -->
  <arg name="lcm_url" default="udpm://239.255.76.67:7667?ttl=0" doc="the boards' (or the simulator's) LCM"/>
  <arg name="output" default="log"/>

  <node pkg="tbnpb_musashi" type="musashi_muscle_conversion" name="musashi_muscle_conversion" output="$(arg output)"
        required="true"/>
  <node pkg="tbnpb_musashi" type="musashi_bridge" name="musashi_bridge" output="$(arg output)" required="true">
    <param name="lcm_url" value="$(arg lcm_url)"/>
  </node>
</launch>
