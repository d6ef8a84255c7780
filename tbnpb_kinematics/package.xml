<?xml version="1.0"?>
<package format="3">
  <name>tbnpb_kinematics</name>
  <version>0.1.0</version>
  <description>The stack's one robot kinematics, from the URDF through KDL (kdl_parser, orocos_kdl), no ROS: the whole link tree (poses, joint axes, limits), one chain base -> tool frame with its Jacobian, and the method's rigid-tool tip rule; plus the analytic PR2 arm as a test oracle.</description>
  <maintainer email="maintainers@users.noreply.tbnpb.example">tbnpb maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>kdl_parser</depend>
  <depend>liborocos-kdl-dev</depend>
  <depend>liburdfdom-dev</depend>
  <depend>eigen</depend>
  <test_depend>tbnpb_description</test_depend>  <!-- the robots' URDFs for the tests and the benchmark -->
</package>
