<launch>
  <!-- The simulated PR2 as a robot, and the person at it: tbnpb_sim's pr2_sim.launch
       interface:=robot (only what a real PR2 offers; the simulator's own services and ground
       truth under /simulator/) and test_operator, which re-seats the tool when a collection on
       the robot interface asks for a grasp. Then run the method as on a real PR2 (docs/REAL_ROBOT.md,
       "Trying it without a robot"): pr2_collect_data.launch interface:=robot, pr2_robot.launch. -->
  <arg name="profile" default="real" doc="sim, or real: a real PR2's errors (tbnpb_sim/config/real_profile.yaml), as stage 2's data"/>
  <arg name="seed" default="2"/>
  <arg name="l_tool" default="0.5"/>
  <arg name="phi_tool" default="0.5236"/>
  <arg name="operator" default="true" doc="run the test operator (false: answer the prompts yourself)"/>
  <include file="$(find tbnpb_sim)/launch/pr2_sim.launch">
    <arg name="interface" value="robot"/>
    <arg name="profile" value="$(arg profile)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="l_tool" value="$(arg l_tool)"/>
    <arg name="phi_tool" value="$(arg phi_tool)"/>
  </include>
  <node if="$(arg operator)" pkg="launch_scripts" type="test_operator" name="test_operator" output="screen"/>
</launch>
