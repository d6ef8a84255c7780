<launch>
  <!-- The demo: the simulated PR2 dusting with the whole tbnpb graph (tbnpb_graph.launch:
       simulator, perception, learning, control), driven by the duster task. The recorder pushes
       the tool partway (its grasp slips), writes results_dir and ends the launch. -->
  <arg name="rviz" default="false" doc="open rviz with the saved configuration"/>
  <arg name="model_path" default="" doc="the TBNPB model (required; launch_scripts/demo passes models/stage1.tbnpb)"/>
  <arg name="profile" default="sim" doc="simulator profile: sim (the stage-1 model's) or real"/>
  <arg name="duration" default="150.0" doc="seconds to record before the demo ends"/>
  <arg name="push_at" default="70.0" doc="when the tool is pushed [s]; negative: never"/>
  <arg name="results_dir" default="$(optenv TBNPB_RESULTS /tmp/tbnpb_results)/demo" doc="where the outputs are written"/>
  <arg name="camera_width" default="640"/>
  <arg name="camera_height" default="480"/>
  <arg name="initial_label" default="l500_phi30" doc="trained state p starts at (empty: the centre of the PB table)"/>

  <include file="$(find launch_scripts)/launch/tbnpb_graph.launch">
    <arg name="model_path" value="$(arg model_path)"/>
    <arg name="profile" value="$(arg profile)"/>
    <arg name="initial_label" value="$(arg initial_label)"/>
    <arg name="camera_width" value="$(arg camera_width)"/>
    <arg name="camera_height" value="$(arg camera_height)"/>
  </include>
  <node pkg="launch_scripts" type="duster_task" name="duster_task" output="screen">
    <rosparam file="$(find launch_scripts)/config/duster_task.yaml" command="load"/>
    <param name="cycles" value="0"/>
  </node>
  <node pkg="launch_scripts" type="demo_recorder" name="demo_recorder" required="true" output="screen">
    <param name="duration" value="$(arg duration)"/>
    <param name="push_at" value="$(arg push_at)"/>
    <param name="results_dir" value="$(arg results_dir)"/>
  </node>
  <!-- the PB trajectory, the state and the errors as rviz markers (/tbnpb/state_markers) -->
  <node pkg="launch_scripts" type="state_display" name="state_display">
    <param name="target_topic" value="/duster_task/target"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find launch_scripts)/rviz/demo.rviz"/>
</launch>
