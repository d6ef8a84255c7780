// Synthetic organised XYZRGB frames of a pinhole depth camera (optical frame: z forward, x right, y down) looking
// at a coloured tool tip among clutter, with ground truth. For tests, the benchmark and the test publisher.
#pragma once

#include <cstdint>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <Eigen/Core>

namespace tbnpb_perception {

struct SceneParams {
  int width = 640, height = 480;
  double fx = 525.0, fy = 525.0, cx = 319.5, cy = 239.5;  // Kinect-like intrinsics [px]
  Eigen::Vector3f tip_center{0.05f, -0.05f, 0.9f};        // centre of the tip sphere [m]
  float tip_radius = 0.025f;                              // [m]
  std::uint8_t tip_r = 220, tip_g = 25, tip_b = 35;       // tip colour (red, hue ~357 deg)
  bool distractor = true;                                 // a smaller sphere of the tip's colour elsewhere
  bool clutter = true;         // boxes and spheres of other colours (orange, magenta, green, ...)
  float nan_fraction = 0.05f;  // pixels set to NaN at random (plus a NaN band at the left edge)
  float depth_noise = 0.001f;  // standard deviation along the ray [m]
  int colour_noise = 8;        // uniform +-noise on each channel
  std::uint32_t seed = 1;
};

struct Scene {
  pcl::PointCloud<pcl::PointXYZRGB>::Ptr cloud;
  Eigen::Vector3d tip_centroid = Eigen::Vector3d::Zero();  // mean of the finite points on the tip [m]
  std::size_t tip_points = 0;
  Eigen::Vector3d distractor_centroid = Eigen::Vector3d::Zero();
  std::size_t distractor_points = 0;
};

Scene makeScene(const SceneParams& params);

}  // namespace tbnpb_perception
