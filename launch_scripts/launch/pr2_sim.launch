<launch>
  <!-- The PR2 + duster simulator with rviz: watch the arm, the swinging duster and the camera
       cloud; push the tool with
         rosservice call /pr2_sim/apply_disturbance "{force: {z: -20}, frame_id: base_link, duration: 0.3}" -->
  <arg name="rviz" default="true"/>
  <arg name="tool_type" default="normal"/>
  <arg name="l_tool" default="0.5"/>
  <arg name="phi_tool" default="0.5236"/>
  <arg name="camera_width" default="640"/>
  <arg name="camera_height" default="480"/>
  <include file="$(find tbnpb_sim)/launch/pr2_sim.launch">
    <arg name="tool_type" value="$(arg tool_type)"/>
    <arg name="l_tool" value="$(arg l_tool)"/>
    <arg name="phi_tool" value="$(arg phi_tool)"/>
    <arg name="camera_width" value="$(arg camera_width)"/>
    <arg name="camera_height" value="$(arg camera_height)"/>
  </include>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find launch_scripts)/rviz/pr2_demo.rviz"/>
</launch>
