#include <ros/ros.h>

#include <cstdio>

#include "tbnpb_learning/learning_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "tbnpb_learning");
  try {
    tbnpb::LearningNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("%s: %s", ros::this_node::getName().c_str(), e.what());
    std::fprintf(stderr, "%s: %s\n", ros::this_node::getName().c_str(), e.what());
    return 1;
  }
  return 0;
}
