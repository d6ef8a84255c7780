<?xml version="1.0"?>
<package format="3">
  <name>tbnpb_musashi</name>
  <version>0.1.0</version>
  <description>The MusashiLarm's robot side: its nominal muscle routes and the joint-muscle mapping (no ODE), the muscle-length conversion service, the LCM codec and the bridge between ROS joint trajectories and the boards' LCM muscle commands and states. The simulator (tbnpb_sim's musashi_sim) and the robot both run behind it.</description>
  <maintainer email="maintainers@users.noreply.tbnpb.example">tbnpb maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>trajectory_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>tbnpb_msgs</depend>
  <depend>tbnpb_common</depend>
  <depend>tbnpb_kinematics</depend>
  <depend>eigen</depend>
  <depend>lcm</depend>
  <depend>liburdfdom-dev</depend>
  <exec_depend>tbnpb_description</exec_depend>
  <test_depend>roslaunch</test_depend>
</package>
