<launch>
  <!-- The demo graph: the simulated PR2 holding a duster (tbnpb_sim), tool-tip perception on
       its head camera (tbnpb_perception), an arm motion source, and a recorder that pushes the
       tool partway and writes results_dir, ending the launch. (Learning and control join this
       graph as they land.) -->
  <arg name="rviz" default="false" doc="open rviz with the saved configuration"/>
  <arg name="duration" default="20.0" doc="seconds to record before the demo ends"/>
  <arg name="push_at" default="10.0" doc="when the tool is pushed [s]; negative: never"/>
  <arg name="results_dir" default="$(optenv TBNPB_RESULTS /tmp/tbnpb_results)/demo" doc="where the outputs are written"/>
  <arg name="camera_width" default="640"/>
  <arg name="camera_height" default="480"/>

  <include file="$(find tbnpb_sim)/launch/pr2_sim.launch">
    <arg name="camera_width" value="$(arg camera_width)"/>
    <arg name="camera_height" value="$(arg camera_height)"/>
  </include>
  <!-- the head camera's cloud -> /tool_tip/measured in base_link; the tip lies 2/3 of a cloth
       ball's radius behind the surface the camera sees (tbnpb_perception/README.md) -->
  <include file="$(find tbnpb_perception)/launch/tool_tip_perception.launch">
    <arg name="surface_offset" value="0.0167"/>
  </include>
  <node pkg="launch_scripts" type="arm_motion" name="arm_motion">
    <remap from="command" to="/r_arm_controller/command"/>
  </node>
  <node pkg="launch_scripts" type="demo_recorder" name="demo_recorder" required="true" output="screen">
    <param name="duration" value="$(arg duration)"/>
    <param name="push_at" value="$(arg push_at)"/>
    <param name="results_dir" value="$(arg results_dir)"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find launch_scripts)/rviz/demo.rviz"/>
</launch>
