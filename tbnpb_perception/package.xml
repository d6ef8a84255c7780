<?xml version="1.0"?>
<package format="3">
  <name>tbnpb_perception</name>
  <version>0.1.0</version>
  <description>Tool-tip perception: colour filter, Euclidean clustering and the centre of the largest cluster on the head depth camera's point cloud (PCL library and nodelets).</description>
  <maintainer email="maintainers@users.noreply.tbnpb.example">tbnpb maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>tbnpb_msgs</depend>
</package>
