<launch>
  <!-- The demo: the simulated PR2 dusting with the whole tbnpb graph (pr2_graph.launch:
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
  <!-- the precise modes by default (docs/RESULTS.md, "Defaults"); the paper's: mode:=p
       change_detection:=false controller_direction:=gradient -->
  <arg name="mode" default="gauss_newton" doc="updater: gauss_newton (p fitted), p (the paper's) or W"/>
  <arg name="change_detection" default="true" doc="the updater drops the old grasp's samples on a detected change"/>
  <arg name="controller_direction" default="gauss_newton" doc="the controller's: gauss_newton or gradient (the paper's)"/>
  <!-- the simulated PR2 here has no safety controller (pr2_sim's ~soft_limits is on only behind
       the robot interface): the controller plans to the limits it has, the hard ones, as the
       paper's simulator did; within the soft ones the duster task's targets at y -0.25 to -0.35 m
       were out of reach (the plans stopped 33-107 mm short of them, no descent) and the demo
       missed them by about 100 mm (control at rest, the 10 s before the push: 79.5 mm soft,
       12.0 mm hard) -->
  <arg name="joint_limits" default="hard" doc="the controller plans within the URDF's hard limits (hard) or its safety controllers' soft ones (soft: a real PR2, pr2_robot.launch)"/>
  <arg name="lock_step" default="false"
       doc="on simulated time, at most real time, that waits for the nodes to process each joint state and frame (the demo's rostest: its counts then do not depend on the machine's load)"/>

  <include file="$(find launch_scripts)/launch/pr2_graph.launch">
    <arg name="model_path" value="$(arg model_path)"/>
    <arg name="profile" value="$(arg profile)"/>
    <arg name="initial_label" value="$(arg initial_label)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="change_detection" value="$(arg change_detection)"/>
    <arg name="controller_direction" value="$(arg controller_direction)"/>
    <arg name="joint_limits" value="$(arg joint_limits)"/>
    <arg name="camera_width" value="$(arg camera_width)"/>
    <arg name="camera_height" value="$(arg camera_height)"/>
    <arg name="use_sim_time" value="$(arg lock_step)"/>
    <arg name="lock_step" value="$(arg lock_step)"/>
  </include>
  <!-- the PR2's push: 8 N down in the gripper's frame for 0.1 s (its grasp slips); the PB panel
       beside the robot, state_display's defaults -->
  <include file="$(find launch_scripts)/launch/demo_task.launch">
    <arg name="task" value="pr2_duster_task.yaml"/>
    <arg name="robot" value="the simulated PR2"/>
    <arg name="simulator" value="/pr2_sim"/>
    <arg name="push_force" value="8.0"/>
    <arg name="push_frame" value="r_gripper_tool_frame"/>
    <arg name="push_duration" value="0.1"/>
    <arg name="duration" value="$(arg duration)"/>
    <arg name="push_at" value="$(arg push_at)"/>
    <arg name="results_dir" value="$(arg results_dir)"/>
    <arg name="panel_origin" value="[0.05, 0.9, 1.3]"/>
    <arg name="panel_yaw" value="0.95"/>
    <arg name="panel_size" value="0.5"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="rviz_config" value="pr2_demo.rviz"/>
  </include>
</launch>
