<?xml version="1.0"?>
<package format="3">
  <name>tbnpb_msgs</name>
  <version>0.1.0</version>
  <description>
    Messages, services and actions shared by the tbnpb stack (tool-tip learning with
    parametric bias), and the LCM types of the MusashiLarm low level.
  </description>
  <maintainer email="maintainers@users.noreply.tbnpb.example">tbnpb maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <build_depend>lcm</build_depend>
  <build_export_depend>message_runtime</build_export_depend>
  <exec_depend>message_runtime</exec_depend>
  <!-- include/tbnpb_msgs/lock_step.h -->
  <build_export_depend>roscpp</build_export_depend>
  <exec_depend>roscpp</exec_depend>
  <!-- goal_client, diagnostics_reader (Python) -->
  <exec_depend>rospy</exec_depend>
  <exec_depend>actionlib</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>

  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>actionlib_msgs</depend>

  <test_depend>rostest</test_depend>
  <test_depend>roscpp</test_depend>
</package>
