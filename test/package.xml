<?xml version="1.0"?>
<package format="3">
  <name>tbnpb_test</name>
  <version>0.1.0</version>
  <description>Integration rostests of whole tbnpb node graphs (simulator, perception, learning, control), headless and bounded in time.</description>
  <maintainer email="maintainers@users.noreply.tbnpb.example">tbnpb maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <test_depend>rostest</test_depend>
  <test_depend>launch_scripts</test_depend>
  <test_depend>tbnpb_sim</test_depend>
  <test_depend>tbnpb_perception</test_depend>
  <test_depend>tbnpb_learning</test_depend>
  <test_depend>tbnpb_control</test_depend>
  <test_depend>tbnpb_msgs</test_depend>
  <test_depend>tbnpb_common</test_depend>
  <test_depend>tbnpb_description</test_depend>
  <test_depend>actionlib</test_depend>
  <test_depend>rosnode</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>sensor_msgs</test_depend>
  <test_depend>trajectory_msgs</test_depend>
  <test_depend>tf2_ros</test_depend>
  <test_depend>robot_state_publisher</test_depend>
</package>
