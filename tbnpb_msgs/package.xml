<?xml version="1.0"?>
<package format="3">
  <name>tbnpb_msgs</name>
  <version>0.1.0</version>
  <description>
    Messages, services and actions shared by the tbnpb stack (tool-tip learning with
    parametric bias), the LCM types of the MusashiLarm low level, and the format of the grasp
    labels they carry (grasp_label.h, grasp_label.py). Interfaces only.
  </description>
  <maintainer email="maintainers@users.noreply.tbnpb.example">tbnpb maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <build_depend>lcm</build_depend>
  <build_export_depend>message_runtime</build_export_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>actionlib_msgs</depend>

  <test_depend>rostest</test_depend>
  <test_depend>roscpp</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>actionlib</test_depend>
  <!-- test_roundtrip.py also uses tbnpb_common.goal_client from the workspace (tbnpb_common depends on
       this package, so it cannot be declared here) -->
</package>
