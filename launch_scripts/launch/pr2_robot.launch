<launch>
  <!-- The method's nodes on a real PR2, beside the robot's own bringup: perception, the learning
       node and the controller, and (duster_task:=true) the duster task. No simulator, no
       /clock, no robot description of its own: the stack takes from the robot only
         /joint_states                                 sensor_msgs/JointState
         /r_arm_controller/command                     trajectory_msgs/JointTrajectory (sent)
         /kinect_head/depth_registered/points          sensor_msgs/PointCloud2, organised XYZRGB
         /tf, /tf_static                               the robot's robot_state_publisher
         /robot_description                            the robot's URDF (its soft limits too)
         /pr2_ethercat/motors_halted                   std_msgs/Bool (the controller stops on it)
       and the wall clock (docs/REAL_ROBOT.md). On the simulator behind the same interface:
         roslaunch tbnpb_sim pr2_sim.launch interface:=robot
         roslaunch launch_scripts pr2_robot.launch model_path:=$PWD/models/stage2.tbnpb duster_task:=true -->
  <arg name="model_path" default="" doc="the TBNPB model (required; launch_scripts/train_models writes models/stage{1,2}.tbnpb; stage 2 is fine-tuned on the robot's data)"/>
  <arg name="initial_label" default="" doc="the trained state p starts at (empty: the PB table's centre)"/>
  <arg name="state_path" default="" doc="where p is kept across restarts (empty: not kept)"/>
  <arg name="mode" default="p" doc="updater mode: p (the paper's) or gauss_newton"/>
  <arg name="change_detection" default="false"/>
  <arg name="controller_direction" default="gradient" doc="gradient (the paper's) or gauss_newton"/>
  <arg name="refine" default="true"/>
  <arg name="iterations" default="30"/>
  <arg name="pair_at_rest_window" default="0.1" doc="[s] the learning node pairs only tips seen with the arm at rest over this long (0: every tip)"/>
  <!-- perception: the robot's cloud, best in one nodelet manager with the camera driver (a 640 x
       480 XYZRGB cloud is about 10 MB a frame at 30 Hz): manager:=/kinect_head/kinect_head_nodelet_manager
       launch_manager:=false on the robot's own machine -->
  <arg name="cloud" default="/kinect_head/depth_registered/points"/>
  <arg name="manager" default="tool_tip_perception_manager"/>
  <arg name="launch_manager" default="true"/>
  <arg name="perception_params" default="$(find tbnpb_perception)/config/tool_tip_perception.yaml"
       doc="the colour thresholds of the cloth (rosrun tbnpb_perception calibrate_color writes one for a real cloth)"/>
  <arg name="surface_offset" default="0.0167" doc="[m] the tip behind the cloth's visible surface"/>
  <arg name="duster_task" default="false" doc="also run the duster task (its reference posture from working_posture)"/>
  <arg name="cycles" default="0" doc="the duster task's cycles (0: until stopped)"/>
  <arg name="working_posture" default="$(find launch_scripts)/config/pr2_working_posture.yaml"/>
  <arg name="record" default="false" doc="also run demo_recorder, scored on the perceived tip; say when you push the tool by hand (Enter in its terminal is not available under roslaunch: rostopic pub -1 /demo_recorder/pushed std_msgs/Empty)"/>
  <arg name="record_duration" default="0" doc="[s] of recording (0: until the launch is stopped, then it writes)"/>
  <arg name="results_dir" default="$(optenv TBNPB_RESULTS /tmp/tbnpb_results)/robot" doc="where demo_recorder writes"/>
  <arg name="output" default="log"/>

  <include file="$(find launch_scripts)/launch/method.launch">
    <arg name="model_path" value="$(arg model_path)"/>
    <arg name="state_path" value="$(arg state_path)"/>
    <arg name="initial_label" value="$(arg initial_label)"/>
    <arg name="cloud" value="$(arg cloud)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="launch_manager" value="$(arg launch_manager)"/>
    <arg name="perception_params" value="$(arg perception_params)"/>
    <arg name="surface_offset" value="$(arg surface_offset)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="change_detection" value="$(arg change_detection)"/>
    <!-- the PR2 reports its roll joints unwrapped (the controller wraps them too) -->
    <arg name="continuous_joints" value="[r_forearm_roll_joint, r_wrist_roll_joint]"/>
    <!-- a Kinect's driver stamps a frame on arrival, tens of milliseconds after its exposure:
         a tip pairs only when the arm stood still (within 8 mrad) over the 0.1 s before -->
    <arg name="pair_at_rest_window" value="$(arg pair_at_rest_window)"/>
    <arg name="refine" value="$(arg refine)"/>
    <arg name="iterations" value="$(arg iterations)"/>
    <arg name="controller_direction" value="$(arg controller_direction)"/>
    <!-- a real PR2's safety controllers hold the arm within the URDF's soft limits -->
    <arg name="joint_limits" value="soft"/>
    <arg name="output" value="$(arg output)"/>
  </include>
  <node if="$(arg duster_task)" pkg="launch_scripts" type="duster_task" name="duster_task" output="screen">
    <rosparam file="$(find launch_scripts)/config/pr2_duster_task.yaml" command="load"/>
    <rosparam ns="working_posture" file="$(arg working_posture)" command="load"/>
    <param name="cycles" value="$(arg cycles)"/>
  </node>
  <!-- the figures on the perceived tip (a robot has no ground truth), the push by hand logged
       when it is said; not required: the graph goes on once a timed recording is written -->
  <node if="$(arg record)" pkg="launch_scripts" type="demo_recorder" name="demo_recorder" output="screen">
    <param name="robot" value="the PR2"/>
    <param name="score_on" value="perceived"/>
    <param name="push" value="manual"/>
    <param name="duration" value="$(arg record_duration)"/>
    <param name="results_dir" value="$(arg results_dir)"/>
  </node>
</launch>
