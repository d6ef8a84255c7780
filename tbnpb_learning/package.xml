<?xml version="1.0"?>
<package format="3">
  <name>tbnpb_learning</name>
  <version>0.1.0</version>
  <description>The learning side of TBNPB over ROS: the learning node (estimate/update services, the online grasping-state update on perceived tips), bag I/O, the train, inspect and replay tools, and the benchmark. The method itself is libtbnpb_core (tbnpb_core).</description>
  <maintainer email="maintainers@users.noreply.tbnpb.example">tbnpb maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>tbnpb_msgs</depend>
  <depend>tbnpb_common</depend>
  <depend>tbnpb_core</depend>
  <depend>roscpp</depend>
  <depend>rosbag</depend>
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
  <exec_depend>tbnpb_description</exec_depend>  <!-- make_kinematic_dataset's default URDF -->
  <test_depend>rostest</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>python3-numpy</test_depend>
</package>
