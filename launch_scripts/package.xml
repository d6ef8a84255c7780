<?xml version="1.0"?>
<package format="3">
  <name>launch_scripts</name>
  <version>0.1.0</version>
  <description>Entry points of the tbnpb stack: setup, demo, test and lint scripts, launch files, rviz configuration and the experiment runners.</description>
  <maintainer email="maintainers@users.noreply.tbnpb.example">tbnpb maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>tbnpb_msgs</exec_depend>
  <exec_depend>tbnpb_common</exec_depend>
  <exec_depend>tbnpb_description</exec_depend>
  <exec_depend>tbnpb_musashi</exec_depend>
  <exec_depend>tbnpb_sim</exec_depend>
  <exec_depend>tbnpb_perception</exec_depend>
  <exec_depend>tbnpb_learning</exec_depend>
  <exec_depend>tbnpb_control</exec_depend>
  <exec_depend>actionlib</exec_depend>
  <exec_depend>dynamic_reconfigure</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>diagnostic_updater</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>trajectory_msgs</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <test_depend>rostest</test_depend>
</package>
