// Conversions of the simulator nodes (pr2_sim, musashi_sim): the grasp as a message, the camera
// image as an organised XYZRGB cloud, the tool and the MusashiLarm's muscles as rviz markers, the
// MusashiLarm's muscle state as its boards send it on LCM.
#pragma once

#include <ros/time.h>
#include <sensor_msgs/PointCloud2.h>
#include <tbnpb_msgs/GraspState.h>
#include <visualization_msgs/MarkerArray.h>
#include <tbnpb_lcm/muscle_state_t.hpp>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "tbnpb_sim/camera.h"
#include "tbnpb_sim/duster.h"
#include "tbnpb_sim/musashi_sim.h"

namespace tbnpb_sim {

tbnpb_msgs::GraspState toMsg(const GraspState& g);
// PCL's packed-rgb layout: x, y, z, rgb as four float32 (16 bytes a point), organised.
void toCloud(const DepthImage& image, const std::string& frame, const ros::Time& stamp, sensor_msgs::PointCloud2& c);
// Sticks as cylinders, the cloth as spheres, in `frame` (the shapes' frame), namespace tbnpb_sim_tool.
visualization_msgs::MarkerArray toolMarkers(const std::vector<Capsule>& shapes, const std::string& frame,
                                            const ros::Time& stamp);
// Each muscle a line strip through its path (origin, via points, insertion, in `frame`), yellow
// when slack to red at `red_at` [N] of tension (colours nothing else in the scene has), namespace
// tbnpb_sim_muscles.
visualization_msgs::MarkerArray muscleMarkers(const std::vector<std::vector<Eigen::Vector3d>>& paths,
                                              const Eigen::VectorXd& tensions, double red_at, const std::string& frame,
                                              const ros::Time& stamp);

// tbnpb_lcm.muscle_state_t at `utime` [us]: the wire lengths and tensions in the model's muscle
// order, the measured angles of every movable joint (kinematics().joints() order).
tbnpb_lcm::muscle_state_t muscleState(const MusashiSim& sim, int64_t utime);

}  // namespace tbnpb_sim
