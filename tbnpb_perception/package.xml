<?xml version="1.0"?>
<package format="3">
  <name>tbnpb_perception</name>
  <version>0.1.0</version>
  <description>Tool-tip perception: colour filter, Euclidean clustering and the centre of the largest cluster on the head depth camera's point cloud (a PCL core library without ROS, and nodelets: ColorFilter, EuclideanClustering, ToolTipCentroid and the fused ToolTipDetector).</description>
  <maintainer email="maintainers@users.noreply.tbnpb.example">tbnpb maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>tbnpb_msgs</depend>
  <depend>tbnpb_common</depend>
  <depend>roscpp</depend>
  <depend>roslib</depend>  <!-- calibrate_color: the package's own parameter file -->
  <depend>nodelet</depend>
  <depend>nodelet_topic_tools</depend>
  <depend>pluginlib</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>diagnostic_updater</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>std_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>pcl_conversions</depend>
  <depend>libpcl-all-dev</depend>
  <depend>eigen</depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>trajectory_msgs</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>roslaunch</test_depend>
  <test_depend>rosgraph</test_depend>
  <test_depend>diagnostic_msgs</test_depend>
  <test_depend>tbnpb_sim</test_depend>  <!-- calibrate_color.test: the simulator's camera and ground truth -->
  <test_depend>python3-numpy</test_depend>
  <test_depend>python3-yaml</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
