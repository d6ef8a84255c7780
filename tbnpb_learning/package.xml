<?xml version="1.0"?>
<package format="3">
  <name>tbnpb_learning</name>
  <version>0.1.0</version>
  <description>The TBNPB core: an Eigen MLP x_tool = h(u, p) with parametric bias, its trainer and the online grasping-state updater (libtbnpb_core, no ROS), with the learning node and the train CLI on top.</description>
  <maintainer email="maintainers@users.noreply.tbnpb.example">tbnpb maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>tbnpb_msgs</depend>
</package>
