<launch>
  <!-- The MusashiLarm model on /robot_description and its tf tree from /musashi/joint_states
       (musashi_bridge's measured angles of every joint). -->
  <arg name="urdf" default="$(find tbnpb_sim)/urdf/musashi_larm.urdf"/>
  <param name="robot_description" textfile="$(arg urdf)"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="musashi_state_publisher">
    <param name="publish_frequency" value="50.0"/>
    <remap from="joint_states" to="/musashi/joint_states"/>
  </node>
</launch>
