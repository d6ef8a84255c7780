<?xml version="1.0"?>
<package format="3">
  <name>tbnpb_sim</name>
  <version>0.1.0</version>
  <description>ODE simulators: a PR2 arm holding a duster with the head depth camera, the musculoskeletal MusashiLarm with its muscle-length service and LCM low level; and the robot model (URDF) they share.</description>
  <maintainer email="maintainers@users.noreply.tbnpb.example">tbnpb maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>tbnpb_msgs</depend>
  <depend>tbnpb_common</depend>
  <depend>tbnpb_musashi</depend>  <!-- the muscle mapping; the bridge and conversion its MusashiLarm runs behind -->
  <depend>roscpp</depend>
  <depend>rosgraph_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>trajectory_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>visualization_msgs</depend>
  <depend>eigen</depend>
  <depend>libode-dev</depend>
  <depend>liburdfdom-dev</depend>
  <depend>tbnpb_kinematics</depend>
  <depend>lcm</depend>
  <depend>diagnostic_updater</depend>
  <depend>tbnpb_description</depend>  <!-- the URDFs and their launch files -->
  <test_depend>rostest</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>tf2_ros</test_depend>
  <test_depend>rosnode</test_depend>
  <test_depend>diagnostic_msgs</test_depend>
</package>
