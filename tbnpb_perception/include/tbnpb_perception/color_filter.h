// Colour and region filter on XYZRGB points: a pure per-point HSV test and a fast whole-cloud pass.
// No ROS: the nodelets wrap these functions.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <Eigen/Core>

namespace tbnpb_perception {

/// A colour in HSV exactly as pcl::PointXYZRGBtoXYZHSV computes it: h in degrees [0, 360), s and v in [0, 1]
/// (grey: h = 0; black: h = s = 0).
struct Hsv {
  float h = 0.f, s = 0.f, v = 0.f;
};

inline Hsv rgbToHsv(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  Hsv out;
  const std::uint8_t mx = std::max(r, std::max(g, b));
  const std::uint8_t mn = std::min(r, std::min(g, b));
  out.v = static_cast<float>(mx) / 255.f;
  if (mx == 0) return out;
  const float diff = static_cast<float>(mx - mn);
  out.s = diff / static_cast<float>(mx);
  if (mn == mx) return out;
  if (mx == r)
    out.h = 60.f * (static_cast<float>(g - b) / diff);
  else if (mx == g)
    out.h = 60.f * (2.f + static_cast<float>(b - r) / diff);
  else
    out.h = 60.f * (4.f + static_cast<float>(r - g) / diff);
  if (out.h < 0.f) out.h += 360.f;
  return out;
}

/// Bounds on each HSV channel, inclusive. h_min > h_max selects the hue range that wraps through 0 degrees
/// (h >= h_min or h <= h_max, e.g. 340..20 for red); h_min <= h_max selects h_min <= h <= h_max.
struct HsvRange {
  float h_min = 0.f, h_max = 360.f;  // [deg], each in [0, 360]
  float s_min = 0.f, s_max = 1.f;    // [0, 1]
  float v_min = 0.f, v_max = 1.f;    // [0, 1]
};

/// The colour test, a pure function of one colour.
inline bool hsvInRange(const Hsv& c, const HsvRange& r) {
  if (c.s < r.s_min || c.s > r.s_max || c.v < r.v_min || c.v > r.v_max) return false;
  if (r.h_min <= r.h_max) return c.h >= r.h_min && c.h <= r.h_max;
  return c.h >= r.h_min || c.h <= r.h_max;
}

inline bool colourPasses(std::uint8_t r, std::uint8_t g, std::uint8_t b, const HsvRange& range) {
  return hsvInRange(rgbToHsv(r, g, b), range);
}

/// Spatial limits in the cloud's own frame (the camera's optical frame for the head camera).
struct Region {
  bool crop_enabled = false;                                                             // apply the box below
  float min_x = -1.f, max_x = 1.f, min_y = -1.f, max_y = 1.f, min_z = 0.f, max_z = 3.f;  // [m]
  float min_range = 0.f;                                                                 // distance from the origin [m]
  float max_range = std::numeric_limits<float>::infinity();                              // [m]
};

inline bool regionContains(const Region& g, float x, float y, float z) {
  if (g.crop_enabled && (x < g.min_x || x > g.max_x || y < g.min_y || y > g.max_y || z < g.min_z || z > g.max_z))
    return false;
  if (g.min_range > 0.f || std::isfinite(g.max_range)) {
    const float d2 = x * x + y * y + z * z;
    if (d2 < g.min_range * g.min_range || d2 > g.max_range * g.max_range) return false;
  }
  return true;
}

struct FilterParams {
  HsvRange hsv;
  Region region;
  float voxel_leaf = 0.f;  // voxel-grid leaf size after filtering [m]; 0 disables downsampling
};

/// Throws std::invalid_argument with a sentence when the parameters make no sense (a minimum above its maximum,
/// a hue outside [0, 360], a negative or non-finite leaf size, ...).
void validate(const FilterParams& params);

/// A read-only strided view on packed points with float x, y, z and a packed rgb (b, g, r bytes in memory order, as
/// in pcl::PointXYZRGB and in a little-endian sensor_msgs/PointCloud2 "rgb"/"rgba" field). No copy.
struct CloudView {
  const std::uint8_t* data = nullptr;
  std::uint32_t width = 0, height = 0;  // height > 1: organised
  std::uint32_t point_step = 0, row_step = 0;
  std::uint32_t off_x = 0, off_y = 4, off_z = 8, off_rgb = 16;

  std::size_t size() const { return static_cast<std::size_t>(width) * height; }
  const std::uint8_t* point(std::size_t i) const {
    return data + (i / width) * static_cast<std::size_t>(row_step) + (i % width) * point_step;
  }
  Eigen::Vector3f xyz(std::size_t i) const {
    const std::uint8_t* p = point(i);
    float v[3];
    std::memcpy(&v[0], p + off_x, 4);
    std::memcpy(&v[1], p + off_y, 4);
    std::memcpy(&v[2], p + off_z, 4);
    return {v[0], v[1], v[2]};
  }
};

/// The view on a pcl::PointCloud<pcl::PointXYZRGB> (which must outlive the view).
CloudView viewOf(const pcl::PointCloud<pcl::PointXYZRGB>& cloud);

/// The colour + region filter over whole clouds. The colour test gives exactly colourPasses(); a table over
/// (max, max - min) decides saturation and value, and the hue is computed only for colours that pass both.
class ColorFilter {
 public:
  explicit ColorFilter(const FilterParams& params = FilterParams());
  /// Validates (std::invalid_argument) and rebuilds the table.
  void setParams(const FilterParams& params);
  const FilterParams& params() const { return params_; }

  bool colourPasses(std::uint8_t r, std::uint8_t g, std::uint8_t b) const {
    const std::uint8_t mx = std::max(r, std::max(g, b));
    const std::uint8_t mn = std::min(r, std::min(g, b));
    if (!sv_table_[(static_cast<unsigned>(mx) << 8) | static_cast<unsigned>(mx - mn)]) return false;
    if (full_hue_) return true;
    return hsvInRange(rgbToHsv(r, g, b), params_.hsv);
  }

  /// Finite points of the view that pass colour and region, in row-major order: their indices into the view and
  /// (when points is not null) their coordinates. Outputs are cleared first.
  void filter(const CloudView& view, std::vector<std::uint32_t>* indices, std::vector<Eigen::Vector3f>* points) const;

 private:
  FilterParams params_;
  bool full_hue_ = true;
  std::vector<std::uint8_t> sv_table_;  // [max << 8 | (max - min)] -> saturation and value pass
};

/// Number of points with finite x, y, z (for diagnosing clouds where nothing passed).
std::size_t countFinite(const CloudView& view);

/// A filtered pcl cloud: organised (same width and height, rejected points set to NaN, is_dense false) or not
/// (only the passing points, height 1). Voxel downsampling is not applied here (see voxelDownsample).
pcl::PointCloud<pcl::PointXYZRGB> filterCloud(const pcl::PointCloud<pcl::PointXYZRGB>& cloud,
                                              const FilterParams& params, bool keep_organized);

/// pcl::VoxelGrid over the points (leaf > 0), in place.
void voxelDownsample(std::vector<Eigen::Vector3f>* points, float leaf);

}  // namespace tbnpb_perception
