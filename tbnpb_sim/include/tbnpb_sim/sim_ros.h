// Conversions the simulator nodes share (pr2_sim, musashi_sim): the grasp as a message, the
// camera image as an organised XYZRGB cloud, the tool as rviz markers.
#pragma once

#include <ros/time.h>
#include <sensor_msgs/PointCloud2.h>
#include <tbnpb_msgs/GraspState.h>
#include <visualization_msgs/MarkerArray.h>

#include <string>
#include <vector>

#include "tbnpb_sim/camera.h"
#include "tbnpb_sim/duster.h"

namespace tbnpb_sim {

tbnpb_msgs::GraspState toMsg(const GraspState& g);
// PCL's packed-rgb layout: x, y, z, rgb as four float32 (16 bytes a point), organised.
void toCloud(const DepthImage& image, const std::string& frame, const ros::Time& stamp, sensor_msgs::PointCloud2& c);
// Sticks as cylinders, the cloth as spheres, in `frame` (the shapes' frame), namespace tbnpb_sim_tool.
visualization_msgs::MarkerArray toolMarkers(const std::vector<Capsule>& shapes, const std::string& frame,
                                            const ros::Time& stamp);

}  // namespace tbnpb_sim
