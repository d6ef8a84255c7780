// dynamic_reconfigure configs -> core parameters (the .cfg files share their field names).
#pragma once

#include "tbnpb_perception/tool_tip.h"

namespace tbnpb_perception {

template <class Config>
FilterParams filterParamsFrom(const Config& c) {
  FilterParams p;
  p.hsv.h_min = static_cast<float>(c.h_min);
  p.hsv.h_max = static_cast<float>(c.h_max);
  p.hsv.s_min = static_cast<float>(c.s_min);
  p.hsv.s_max = static_cast<float>(c.s_max);
  p.hsv.v_min = static_cast<float>(c.v_min);
  p.hsv.v_max = static_cast<float>(c.v_max);
  p.region.crop_enabled = c.crop_enabled;
  p.region.min_x = static_cast<float>(c.crop_min_x);
  p.region.max_x = static_cast<float>(c.crop_max_x);
  p.region.min_y = static_cast<float>(c.crop_min_y);
  p.region.max_y = static_cast<float>(c.crop_max_y);
  p.region.min_z = static_cast<float>(c.crop_min_z);
  p.region.max_z = static_cast<float>(c.crop_max_z);
  p.region.min_range = static_cast<float>(c.min_range);
  p.region.max_range = static_cast<float>(c.max_range);
  p.voxel_leaf = static_cast<float>(c.voxel_leaf);
  return p;
}

template <class Config>
ClusterParams clusterParamsFrom(const Config& c) {
  ClusterParams p;
  p.tolerance = static_cast<float>(c.cluster_tolerance);
  p.min_size = c.min_cluster_size;
  p.max_size = c.max_cluster_size;
  return p;
}

}  // namespace tbnpb_perception
