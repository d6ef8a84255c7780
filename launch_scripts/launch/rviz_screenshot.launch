<launch>
  <!-- A PNG of rviz (headless, under Xvfb) with a saved config, then the launch ends.
       Against a running graph:
         roslaunch launch_scripts rviz_screenshot.launch
       or bringing up the simulator, perception, state_display and (with a model) the learning node:
         roslaunch launch_scripts rviz_screenshot.launch graph:=true model_path:=/path/model.tbnpb -->
  <arg name="config" default="$(find launch_scripts)/rviz/pr2_demo.rviz" doc="rviz config"/>
  <arg name="output" default="$(optenv TBNPB_RESULTS /tmp/tbnpb_results)/rviz/demo.png" doc="PNG to write"/>
  <arg name="settle" default="3.0" doc="seconds after rviz's displays came up before the shot"/>
  <arg name="timeout" default="60.0" doc="give up when rviz is not up after this many seconds"/>
  <arg name="graph" default="false" doc="also start the simulator, perception and state_display"/>
  <arg name="model_path" default="" doc="with graph:=true, a model for the learning node (empty: none)"/>
  <arg name="initial_label" default=""/>

  <group if="$(arg graph)">
    <include file="$(find tbnpb_sim)/launch/pr2_sim.launch"/>
    <include file="$(find tbnpb_perception)/launch/tool_tip_perception.launch">
      <arg name="surface_offset" value="0.0167"/>
    </include>
    <include unless="$(eval model_path == '')" file="$(find tbnpb_learning)/launch/learning.launch">
      <arg name="model_path" value="$(arg model_path)"/>
      <arg name="initial_label" value="$(arg initial_label)"/>
    </include>
    <node pkg="launch_scripts" type="state_display" name="state_display"/>
  </group>

  <node pkg="launch_scripts" type="rviz_screenshot" name="rviz_screenshot" output="screen" required="true"
        args="--config $(arg config) --output $(arg output) --settle $(arg settle) --timeout $(arg timeout)"/>
</launch>
