<launch>
  <!-- What both demos run beside their robot's graph (pr2_demo.launch, musashi_demo.launch): the
       duster task through the controller, the recorder that pushes the tool partway, writes
       results_dir and ends the launch, the grasping-state display and, if asked, rviz. The defaults are the PR2's. -->
  <arg name="task" default="pr2_duster_task.yaml" doc="the duster task's parameters (a file in config/)"/>
  <arg name="joints" default="" doc="the joints of u as a YAML list (empty: the PR2's arm)"/>
  <arg name="robot" default="the simulated PR2" doc="the summary's name of the robot"/>
  <arg name="simulator" default="/pr2_sim" doc="the simulator's namespace (its apply_disturbance)"/>
  <arg name="push_force" default="8.0" doc="[N] down, or [fx, fy, fz]"/>
  <arg name="push_frame" default="r_gripper_tool_frame"/>
  <arg name="push_duration" default="0.1" doc="[s]"/>
  <arg name="duration" default="150.0" doc="seconds to record before the demo ends"/>
  <arg name="push_at" default="70.0" doc="when the tool is pushed [s]; negative: never"/>
  <arg name="results_dir" default="$(optenv TBNPB_RESULTS /tmp/tbnpb_results)/demo" doc="where the outputs are written"/>
  <arg name="panel_origin" default="[0.05, 0.9, 1.3]" doc="[x, y, z] of the PB panel in base_link [m]"/>
  <arg name="panel_yaw" default="0.95" doc="[rad] the direction the panel faces"/>
  <arg name="panel_size" default="0.5" doc="[m]"/>
  <arg name="rviz" default="false"/>
  <arg name="rviz_config" default="pr2_demo.rviz" doc="the rviz configuration (rviz/)"/>

  <node pkg="launch_scripts" type="duster_task" name="duster_task" output="screen">
    <rosparam file="$(find launch_scripts)/config/$(arg task)" command="load"/>
    <rosparam if="$(eval joints != '')" param="joints" subst_value="true">$(arg joints)</rosparam>
    <param name="cycles" value="0"/>
  </node>
  <node pkg="launch_scripts" type="demo_recorder" name="demo_recorder" required="true" output="screen">
    <param name="robot" value="$(arg robot)"/>
    <param name="simulator" value="$(arg simulator)"/>
    <param name="duration" value="$(arg duration)"/>
    <param name="push_at" value="$(arg push_at)"/>
    <rosparam param="push_force" subst_value="true">$(arg push_force)</rosparam>
    <param name="push_frame" value="$(arg push_frame)"/>
    <param name="push_duration" value="$(arg push_duration)"/>
    <param name="results_dir" value="$(arg results_dir)"/>
  </node>
  <!-- the PB trajectory, the state and the errors as rviz markers (/tbnpb/state_markers) -->
  <node pkg="launch_scripts" type="state_display" name="state_display">
    <param name="target_topic" value="/duster_task/target"/>
    <rosparam param="panel_origin" subst_value="true">$(arg panel_origin)</rosparam>
    <param name="panel_yaw" value="$(arg panel_yaw)"/>
    <param name="panel_size" value="$(arg panel_size)"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find launch_scripts)/rviz/$(arg rviz_config)"/>
</launch>
