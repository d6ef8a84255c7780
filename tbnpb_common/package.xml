<?xml version="1.0"?>
<package format="3">
  <name>tbnpb_common</name>
  <version>0.1.0</version>
  <description>
    What the stack's nodes share beyond its interfaces: lock step in one place (the graph's
    acknowledgements, the simulator's gate and its link over ROS, the experiment's clock in
    Python), the input counter behind every node's diagnostics, and the Python clients the tools
    and tests use (goal_client, diagnostics_reader).
  </description>
  <maintainer email="maintainers@users.noreply.tbnpb.example">tbnpb maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>diagnostic_updater</depend>
  <depend>tbnpb_msgs</depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>actionlib</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
</package>
