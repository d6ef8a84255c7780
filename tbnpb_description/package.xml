<?xml version="1.0"?>
<package format="3">
  <name>tbnpb_description</name>
  <version>0.1.0</version>
  <description>The robots' descriptions: the PR2's right arm with its head camera (pr2_arm.urdf) and the MusashiLarm (musashi_larm.urdf), and the launch files that put each on /robot_description with its tf tree.</description>
  <maintainer email="maintainers@users.noreply.tbnpb.example">tbnpb maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <test_depend>roslaunch</test_depend>
</package>
