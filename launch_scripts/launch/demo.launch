<launch>
  <!-- The demo graph: the PR2 model, a joint-state source sweeping the right arm, tf, and a
       recorder that writes the tool frame's trajectory to results_dir and ends the launch.
       (The simulator, perception, learning and control nodes join this graph as they land.) -->
  <arg name="rviz" default="false" doc="open rviz with the saved configuration"/>
  <arg name="duration" default="20.0" doc="seconds to record before the demo ends"/>
  <arg name="results_dir" default="$(optenv TBNPB_RESULTS /tmp/tbnpb_results)/demo" doc="where the outputs are written"/>

  <include file="$(find tbnpb_sim)/launch/robot_model.launch"/>
  <node pkg="launch_scripts" type="joint_sweep" name="joint_sweep"/>
  <node pkg="launch_scripts" type="demo_recorder" name="demo_recorder" required="true" output="screen">
    <param name="duration" value="$(arg duration)"/>
    <param name="results_dir" value="$(arg results_dir)"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find launch_scripts)/rviz/demo.rviz"/>
</launch>
