#include "tbnpb_perception/color_filter.h"

#include <stdexcept>
#include <string>

#include <pcl/filters/voxel_grid.h>

namespace tbnpb_perception {

namespace {

void checkPair(float lo, float hi, const char* name, float lo_bound, float hi_bound) {
  if (!std::isfinite(lo) || !std::isfinite(hi))
    throw std::invalid_argument(std::string("the bounds of ") + name + " must be finite");
  if (lo < lo_bound || hi > hi_bound)
    throw std::invalid_argument(std::string("the bounds of ") + name + " must lie in [" + std::to_string(lo_bound) +
                                ", " + std::to_string(hi_bound) + "]");
  if (lo > hi)
    throw std::invalid_argument(std::string("the minimum of ") + name + " (" + std::to_string(lo) +
                                ") is above its maximum (" + std::to_string(hi) + ")");
}

}  // namespace

void validate(const FilterParams& p) {
  const HsvRange& h = p.hsv;
  if (!std::isfinite(h.h_min) || !std::isfinite(h.h_max) || h.h_min < 0.f || h.h_max < 0.f || h.h_min > 360.f ||
      h.h_max > 360.f)
    throw std::invalid_argument("the hue bounds must lie in [0, 360] degrees (h_min > h_max wraps through 0)");
  checkPair(h.s_min, h.s_max, "saturation", 0.f, 1.f);
  checkPair(h.v_min, h.v_max, "value", 0.f, 1.f);
  const Region& g = p.region;
  if (g.crop_enabled) {
    const float inf = std::numeric_limits<float>::max();
    checkPair(g.min_x, g.max_x, "the crop box's x", -inf, inf);
    checkPair(g.min_y, g.max_y, "the crop box's y", -inf, inf);
    checkPair(g.min_z, g.max_z, "the crop box's z", -inf, inf);
  }
  if (!std::isfinite(g.min_range) || g.min_range < 0.f || std::isnan(g.max_range) || g.max_range < g.min_range)
    throw std::invalid_argument("the range limits need 0 <= min_range <= max_range (max_range may be infinite)");
  if (!std::isfinite(p.voxel_leaf) || p.voxel_leaf < 0.f)
    throw std::invalid_argument("the voxel leaf size must be finite and >= 0 (0 disables the voxel grid)");
}

CloudView viewOf(const pcl::PointCloud<pcl::PointXYZRGB>& cloud) {
  CloudView v;
  v.data = reinterpret_cast<const std::uint8_t*>(cloud.points.data());
  v.width = cloud.width;
  v.height = cloud.height;
  if (static_cast<std::size_t>(v.width) * v.height != cloud.size()) {  // inconsistent header: treat as a list
    v.width = static_cast<std::uint32_t>(cloud.size());
    v.height = cloud.empty() ? 0 : 1;
  }
  v.point_step = sizeof(pcl::PointXYZRGB);
  v.row_step = v.point_step * v.width;
  v.off_x = offsetof(pcl::PointXYZRGB, x);
  v.off_y = offsetof(pcl::PointXYZRGB, y);
  v.off_z = offsetof(pcl::PointXYZRGB, z);
  v.off_rgb = offsetof(pcl::PointXYZRGB, rgb);
  return v;
}

ColorFilter::ColorFilter(const FilterParams& params) : sv_table_(256 * 256, 0) { setParams(params); }

void ColorFilter::setParams(const FilterParams& params) {
  validate(params);
  params_ = params;
  const HsvRange& r = params.hsv;
  full_hue_ = r.h_min <= 0.f && r.h_max >= 360.f;  // every hue rgbToHsv can give, [0, 360], passes
  for (unsigned mx = 0; mx < 256; ++mx) {
    for (unsigned d = 0; d < 256; ++d) {
      bool pass = false;
      if (d <= mx) {
        // Same arithmetic as rgbToHsv.
        const float v = static_cast<float>(mx) / 255.f;
        const float s = mx == 0 ? 0.f : static_cast<float>(d) / static_cast<float>(mx);
        pass = s >= r.s_min && s <= r.s_max && v >= r.v_min && v <= r.v_max;
      }
      sv_table_[(mx << 8) | d] = pass ? 1 : 0;
    }
  }
}

void ColorFilter::filter(const CloudView& view, std::vector<std::uint32_t>* indices,
                         std::vector<Eigen::Vector3f>* points) const {
  if (indices) indices->clear();
  if (points) points->clear();
  if (!view.data || view.size() == 0) return;
  const Region& g = params_.region;
  const bool region_trivial = !g.crop_enabled && g.min_range <= 0.f && !std::isfinite(g.max_range);
  for (std::uint32_t row = 0; row < view.height; ++row) {
    const std::uint8_t* p = view.data + static_cast<std::size_t>(row) * view.row_step;
    const std::uint32_t base = row * view.width;
    for (std::uint32_t col = 0; col < view.width; ++col, p += view.point_step) {
      const std::uint8_t* c = p + view.off_rgb;
      if (!colourPasses(c[2], c[1], c[0])) continue;
      float x, y, z;
      std::memcpy(&x, p + view.off_x, 4);
      std::memcpy(&y, p + view.off_y, 4);
      std::memcpy(&z, p + view.off_z, 4);
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) continue;
      if (!region_trivial && !regionContains(g, x, y, z)) continue;
      if (indices) indices->push_back(base + col);
      if (points) points->emplace_back(x, y, z);
    }
  }
}

std::size_t countFinite(const CloudView& view) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < view.size(); ++i) {
    const Eigen::Vector3f p = view.xyz(i);
    if (std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z())) ++n;
  }
  return n;
}

pcl::PointCloud<pcl::PointXYZRGB> filterCloud(const pcl::PointCloud<pcl::PointXYZRGB>& cloud,
                                              const FilterParams& params, bool keep_organized) {
  const ColorFilter filter(params);
  std::vector<std::uint32_t> idx;
  filter.filter(viewOf(cloud), &idx, nullptr);
  pcl::PointCloud<pcl::PointXYZRGB> out;
  out.header = cloud.header;
  out.sensor_origin_ = cloud.sensor_origin_;
  out.sensor_orientation_ = cloud.sensor_orientation_;
  if (keep_organized) {
    out = cloud;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    std::vector<std::uint8_t> keep(cloud.size(), 0);
    for (const std::uint32_t i : idx) keep[i] = 1;
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (!keep[i]) out[i].x = out[i].y = out[i].z = nan;
    }
    out.is_dense = idx.size() == cloud.size();
    return out;
  }
  out.reserve(idx.size());
  for (const std::uint32_t i : idx) out.push_back(cloud[i]);
  out.width = static_cast<std::uint32_t>(out.size());
  out.height = 1;
  out.is_dense = true;
  return out;
}

void voxelDownsample(std::vector<Eigen::Vector3f>* points, float leaf) {
  if (leaf <= 0.f || points->empty()) return;
  pcl::PointCloud<pcl::PointXYZ>::Ptr in(new pcl::PointCloud<pcl::PointXYZ>);
  in->reserve(points->size());
  for (const Eigen::Vector3f& p : *points) in->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(in);
  grid.setLeafSize(leaf, leaf, leaf);
  pcl::PointCloud<pcl::PointXYZ> out;
  grid.filter(out);
  points->clear();
  for (const pcl::PointXYZ& p : out) points->emplace_back(p.x, p.y, p.z);
}

}  // namespace tbnpb_perception
