<launch>
  <!-- The learning node: estimates the tool tip with a TBNPB model and updates the grasping
       state p online from measured tips. Topics under /tbnpb/, services under /tbnpb/learning/. -->
  <arg name="model_path" default="" doc="model file written by `rosrun tbnpb_learning train` (required)"/>
  <arg name="state_path" default="" doc="where p is kept across restarts (empty: not kept)"/>
  <arg name="adapted_model_path" default="" doc="mode W: the model with the adapted weights is written here after each update"/>
  <arg name="initial_label" default="" doc="trained state to start from (empty: centre of the PB table)"/>
  <arg name="command_source" default="joint_states" doc="joint_states or command (trajectory_msgs/JointTrajectory)"/>
  <arg name="joint_states" default="/joint_states"/>
  <arg name="command" default="/r_arm_controller/command"/>
  <arg name="measured_tip" default="/tool_tip/measured"/>
  <arg name="mode" default="p"
       doc="p: update the grasping state by momentum SGD (the method); W: update the weights (baseline); gauss_newton: fit p"/>
  <arg name="change_detection" default="false" doc="drop the old grasp's samples when a grasp change is detected"/>
  <arg name="continuous_joints" default="[]"
       doc="YAML list of u's continuous joints, wrapped to within pi of the model's training mean (a real PR2 reports r_forearm_roll_joint and r_wrist_roll_joint unwrapped)"/>
  <arg name="pair_at_rest_window" default="0.0" doc="[s] pair only tips seen with the arm at rest over this long before their stamp (a camera that stamps on arrival); 0: off"/>
  <arg name="update" default="true" doc="update the grasping state online (false: p stays where it is set, e.g. a planner's)"/>
  <arg name="output" default="log"/>

  <node ns="tbnpb" pkg="tbnpb_learning" type="tbnpb_learning_node" name="learning" output="$(arg output)">
    <param name="model_path" value="$(arg model_path)"/>
    <param name="state_path" value="$(arg state_path)"/>
    <param name="adapted_model_path" value="$(arg adapted_model_path)"/>
    <param name="initial_label" value="$(arg initial_label)"/>
    <param name="command_source" value="$(arg command_source)"/>
    <param name="mode" value="$(arg mode)"/>
    <rosparam file="$(find tbnpb_learning)/config/updater.yaml" command="load"/>
    <param unless="$(arg update)" name="enabled" value="false"/>
    <param name="pair_at_rest_window" value="$(arg pair_at_rest_window)"/>
    <param name="change_detection" value="$(arg change_detection)"/>
    <rosparam param="continuous_joints" subst_value="true">$(arg continuous_joints)</rosparam>
    <remap from="joint_states" to="$(arg joint_states)"/>
    <remap from="command" to="$(arg command)"/>
    <remap from="tool_tip/measured" to="$(arg measured_tip)"/>
  </node>
</launch>
