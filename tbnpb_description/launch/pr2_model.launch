<launch>
  <!-- The PR2 model on /robot_description and its tf tree from /joint_states. -->
  <arg name="urdf" default="$(find tbnpb_description)/urdf/pr2_arm.urdf"/>
  <param name="robot_description" textfile="$(arg urdf)"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher">
    <!-- above the joint states' 100 Hz: tf for every one of them (in lock step the detector's
         frame waits for the tf of its own time, and simulated time for the detector) -->
    <param name="publish_frequency" value="200.0"/>
  </node>
</launch>
