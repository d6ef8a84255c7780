<?xml version="1.0"?>
<package format="3">
  <name>tbnpb_core</name>
  <version>0.1.0</version>
  <description>The TBNPB method without ROS (Eigen, OpenMP): the MLP x_tool = h(u, p) with parametric bias, its model file, datasets, trainer, the online grasping-state updater and tip pairing. libtbnpb_core, which tbnpb_learning and tbnpb_control build on.</description>
  <maintainer email="maintainers@users.noreply.tbnpb.example">tbnpb maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>eigen</depend>
  <depend>tbnpb_msgs</depend>  <!-- grasp_label.h, header only -->
  <test_depend>tbnpb_kinematics</test_depend>  <!-- the analytic PR2 oracle (header only) -->
</package>
