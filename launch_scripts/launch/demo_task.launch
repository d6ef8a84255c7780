<launch>
  <!-- What both demos run beside their robot's graph (demo.launch, musashi_demo.launch): the
       duster task through the controller, the recorder that pushes the tool partway, writes
       results_dir and ends the launch, the grasping-state display and, if asked, rviz. -->
  <arg name="task" doc="the duster task's parameters (a file in config/)"/>
  <arg name="joints" default="" doc="the joints of u as a YAML list (empty: the PR2's arm)"/>
  <arg name="robot" doc="the summary's name of the robot"/>
  <arg name="simulator" doc="the simulator's namespace (its apply_disturbance)"/>
  <arg name="push_force" doc="[N] down, or [fx, fy, fz]"/>
  <arg name="push_frame"/>
  <arg name="push_duration" doc="[s]"/>
  <arg name="duration" doc="seconds to record before the demo ends"/>
  <arg name="push_at" doc="when the tool is pushed [s]; negative: never"/>
  <arg name="results_dir" doc="where the outputs are written"/>
  <arg name="panel_origin" doc="[x, y, z] of the PB panel in base_link [m]"/>
  <arg name="panel_yaw" doc="[rad] the direction the panel faces"/>
  <arg name="panel_size" doc="[m]"/>
  <arg name="rviz" default="false"/>
  <arg name="rviz_config" doc="the rviz configuration (rviz/)"/>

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
