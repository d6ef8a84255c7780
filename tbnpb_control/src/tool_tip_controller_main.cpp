#include <ros/ros.h>

#include <cstdio>

#include "tbnpb_control/tool_tip_controller.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "tool_tip_controller");
  try {
    tbnpb_control::ToolTipController node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::AsyncSpinner spinner(2);  // goals run while joint states and the grasping state come in
    spinner.start();
    ros::waitForShutdown();
  } catch (const std::exception& e) {
    ROS_FATAL("tool_tip_controller: %s", e.what());
    std::fprintf(stderr, "tool_tip_controller: %s\n", e.what());
    return 1;
  }
  return 0;
}
