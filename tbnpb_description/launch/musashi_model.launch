<launch>
  <!-- The MusashiLarm model on /robot_description and its tf tree from /musashi/joint_states
       (musashi_bridge's measured angles of every joint). -->
  <arg name="urdf" default="$(find tbnpb_description)/urdf/musashi_larm.urdf"/>
  <arg name="tf_rate" default="50.0"
       doc="[Hz] at most; above the muscle states' 200 Hz gives tf for every joint state (lock step: the detector's frame waits for the tf of its own time)"/>
  <param name="robot_description" textfile="$(arg urdf)"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="musashi_state_publisher">
    <param name="publish_frequency" value="$(arg tf_rate)"/>
    <remap from="joint_states" to="/musashi/joint_states"/>
  </node>
</launch>
