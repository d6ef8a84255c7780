<?xml version="1.0"?>
<package format="3">
  <name>tbnpb_control</name>
  <version>0.1.0</version>
  <description>Tool-tip control: optimises the joint command through the TBNPB network (library, no ROS), the ReachToolTip action server, and the geometric-model baseline.</description>
  <maintainer email="maintainers@users.noreply.tbnpb.example">tbnpb maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>tbnpb_msgs</depend>
  <depend>tbnpb_common</depend>
  <depend>tbnpb_core</depend>
  <depend>roscpp</depend>
  <depend>actionlib</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>trajectory_msgs</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>diagnostic_updater</depend>
  <depend>liburdfdom-dev</depend>
  <depend>tbnpb_kinematics</depend>
  <depend>eigen</depend>
  <exec_depend>rospy</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>tbnpb_sim</test_depend>  <!-- controller.test runs on the simulated PR2 -->
  <test_depend>tbnpb_description</test_depend>
  <test_depend>tbnpb_learning</test_depend>  <!-- make_kinematic_dataset and train make the test models -->
  <test_depend>actionlib</test_depend>
  <test_depend>diagnostic_msgs</test_depend>
</package>
