<launch>
  <!-- The ReachToolTip action server (/tbnpb/controller/reach): optimises the joint command
       through the model with the learning node's current p and sends it to the arm. -->
  <arg name="model_path" default="" doc="the model file the learning node uses (required)"/>
  <arg name="command" default="/r_arm_controller/command"/>
  <arg name="model_check_period" default="1.0" doc="[s] how often the model file is checked for changes"/>
  <arg name="refine" default="false" doc="beyond the paper: adapt the line-search range near the target"/>
  <arg name="iterations" default="10" doc="N_control_epoch (the paper: 10)"/>
  <arg name="output" default="log"/>
  <node ns="tbnpb" pkg="tbnpb_control" type="tool_tip_controller" name="controller" output="$(arg output)">
    <param name="model_path" value="$(arg model_path)"/>
    <rosparam file="$(find tbnpb_control)/config/controller.yaml" command="load"/>
    <param name="model_check_period" value="$(arg model_check_period)"/>
    <param name="refine" value="$(arg refine)"/>
    <param name="iterations" value="$(arg iterations)"/>
    <remap from="joint_states" to="/joint_states"/>
    <remap from="robot_description" to="/robot_description"/>
    <remap from="command" to="$(arg command)"/>
  </node>
</launch>
