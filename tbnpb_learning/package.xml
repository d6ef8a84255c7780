<?xml version="1.0"?>
<package format="3">
  <name>tbnpb_learning</name>
  <version>0.1.0</version>
  <description>The TBNPB core: an Eigen MLP x_tool = h(u, p) with parametric bias, its trainer and the online grasping-state updater (libtbnpb_core, no ROS), with the learning node and the train CLI on top.</description>
  <maintainer email="maintainers@users.noreply.tbnpb.example">tbnpb maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>tbnpb_msgs</depend>
  <depend>roscpp</depend>
  <depend>rosbag</depend>
  <depend>actionlib</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>tf2</depend>  <!-- replay: tf2::BufferCore over the bag's transforms -->
  <depend>tf2_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>trajectory_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>std_srvs</depend>
  <depend>diagnostic_updater</depend>
  <depend>eigen</depend>
  <depend>libopencv-dev</depend>
  <depend>tbnpb_kinematics</depend>
  <depend>roslib</depend>
  <exec_depend>tbnpb_sim</exec_depend>  <!-- make_kinematic_dataset's default URDF -->
  <test_depend>rostest</test_depend>
  <test_depend>tbnpb_sim</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>python3-numpy</test_depend>
</package>
