// sensor_msgs/PointCloud2 <-> the core's CloudView, without converting the cloud.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <sensor_msgs/PointCloud2.h>
#include <Eigen/Core>

#include "tbnpb_perception/color_filter.h"

namespace tbnpb_perception {

/// A view on msg's bytes (msg must outlive it). False, with a sentence in *why, when the cloud lacks float32
/// x, y, z, lacks an rgb/rgba field (float32 or uint32), is big-endian or its sizes do not add up. An empty cloud
/// gives a valid view of size 0.
bool makeView(const sensor_msgs::PointCloud2& msg, CloudView* view, std::string* why);

/// A view on x, y, z only (for clusters, whose colour no longer matters); same checks except rgb.
bool makeXyzView(const sensor_msgs::PointCloud2& msg, CloudView* view, std::string* why);

/// The listed points of in, bytes copied, as an unorganised cloud with the same fields and header.
void selectPoints(const sensor_msgs::PointCloud2& in, const std::vector<std::uint32_t>& indices,
                  sensor_msgs::PointCloud2* out);

/// A copy of in that keeps only the listed points: the others get NaN x, y, z (organised output).
void maskPoints(const sensor_msgs::PointCloud2& in, const std::vector<std::uint32_t>& indices,
                sensor_msgs::PointCloud2* out);

/// A float32 x, y, z cloud (height 1) from points.
void xyzCloud(const std::vector<Eigen::Vector3f>& points, sensor_msgs::PointCloud2* out);

}  // namespace tbnpb_perception
