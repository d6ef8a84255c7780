// The straightforward PCL pipeline the detector is checked and benchmarked against:
// pcl::ConditionalRemoval (one HSV comparison per bound, through pcl::PointXYZRGBtoXYZHSV; crop box as
// pcl::FieldComparison; range as a comparison on the norm) -> pcl::VoxelGrid (when leaf > 0) ->
// pcl::EuclideanClusterExtraction (kd-tree) -> pcl::compute3DCentroid of the largest cluster.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "tbnpb_perception/tool_tip.h"

namespace tbnpb_perception {

TipResult referenceDetect(const pcl::PointCloud<pcl::PointXYZRGB>::ConstPtr& cloud, const DetectorParams& params);

}  // namespace tbnpb_perception
