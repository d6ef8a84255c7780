#include "tbnpb_perception/ros/cloud_bridge.h"

#include <cstring>
#include <limits>

#include <sensor_msgs/point_cloud2_iterator.h>

namespace tbnpb_perception {

namespace {

const sensor_msgs::PointField* field(const sensor_msgs::PointCloud2& msg, const std::string& name) {
  for (const sensor_msgs::PointField& f : msg.fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

bool xyzFields(const sensor_msgs::PointCloud2& msg, CloudView* v, std::string* why) {
  if (msg.is_bigendian) {
    *why = "big-endian clouds are not supported";
    return false;
  }
  const char* names[] = {"x", "y", "z"};
  std::uint32_t* offsets[] = {&v->off_x, &v->off_y, &v->off_z};
  for (int a = 0; a < 3; ++a) {
    const sensor_msgs::PointField* f = field(msg, names[a]);
    if (!f || f->datatype != sensor_msgs::PointField::FLOAT32 || f->count < 1) {
      *why = std::string("the cloud has no float32 '") + names[a] + "' field";
      return false;
    }
    if (f->offset + 4 > msg.point_step) {
      *why = std::string("field '") + names[a] + "' lies beyond point_step";
      return false;
    }
    *offsets[a] = f->offset;
  }
  const std::size_t n = static_cast<std::size_t>(msg.width) * msg.height;
  if (n > 0 && (static_cast<std::size_t>(msg.row_step) < static_cast<std::size_t>(msg.width) * msg.point_step ||
                msg.data.size() < static_cast<std::size_t>(msg.row_step) * msg.height)) {
    *why = "the cloud's data is shorter than height x row_step (or row_step < width x point_step)";
    return false;
  }
  v->data = msg.data.empty() ? nullptr : msg.data.data();
  v->width = msg.width;
  v->height = msg.height;
  v->point_step = msg.point_step;
  v->row_step = msg.row_step;
  return true;
}

}  // namespace

bool makeXyzView(const sensor_msgs::PointCloud2& msg, CloudView* view, std::string* why) {
  CloudView v;
  if (!xyzFields(msg, &v, why)) return false;
  v.off_rgb = v.off_x;  // unused
  *view = v;
  return true;
}

bool makeView(const sensor_msgs::PointCloud2& msg, CloudView* view, std::string* why) {
  CloudView v;
  if (!xyzFields(msg, &v, why)) return false;
  const sensor_msgs::PointField* rgb = field(msg, "rgb");
  if (!rgb) rgb = field(msg, "rgba");
  if (!rgb || (rgb->datatype != sensor_msgs::PointField::FLOAT32 && rgb->datatype != sensor_msgs::PointField::UINT32)) {
    *why = "the cloud has no rgb/rgba field (float32 or uint32): a colour filter needs XYZRGB points";
    return false;
  }
  if (rgb->offset + 4 > msg.point_step) {
    *why = "field 'rgb' lies beyond point_step";
    return false;
  }
  v.off_rgb = rgb->offset;
  *view = v;
  return true;
}

void selectPoints(const sensor_msgs::PointCloud2& in, const std::vector<std::uint32_t>& indices,
                  sensor_msgs::PointCloud2* out) {
  out->header = in.header;
  out->fields = in.fields;
  out->is_bigendian = in.is_bigendian;
  out->point_step = in.point_step;
  out->height = indices.empty() ? 0 : 1;
  out->width = static_cast<std::uint32_t>(indices.size());
  out->row_step = out->width * out->point_step;
  out->is_dense = true;
  out->data.resize(static_cast<std::size_t>(out->row_step));
  std::uint8_t* dst = out->data.data();
  for (const std::uint32_t i : indices) {
    const std::size_t row = i / in.width, col = i % in.width;
    std::memcpy(dst, &in.data[row * in.row_step + col * in.point_step], in.point_step);
    dst += in.point_step;
  }
}

void maskPoints(const sensor_msgs::PointCloud2& in, const std::vector<std::uint32_t>& indices,
                sensor_msgs::PointCloud2* out) {
  *out = in;
  CloudView v;
  std::string why;
  if (!makeXyzView(in, &v, &why)) return;
  std::vector<std::uint8_t> keep(v.size(), 0);
  for (const std::uint32_t i : indices) keep[i] = 1;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (keep[i]) continue;
    std::uint8_t* p = &out->data[(i / in.width) * in.row_step + (i % in.width) * in.point_step];
    std::memcpy(p + v.off_x, &nan, 4);
    std::memcpy(p + v.off_y, &nan, 4);
    std::memcpy(p + v.off_z, &nan, 4);
  }
  out->is_dense = indices.size() == v.size();
}

void xyzCloud(const std::vector<Eigen::Vector3f>& points, sensor_msgs::PointCloud2* out) {
  sensor_msgs::PointCloud2Modifier mod(*out);
  mod.setPointCloud2FieldsByString(1, "xyz");
  mod.resize(points.size());
  out->height = 1;
  out->width = static_cast<std::uint32_t>(points.size());
  out->row_step = out->width * out->point_step;
  out->is_dense = true;
  sensor_msgs::PointCloud2Iterator<float> x(*out, "x");
  for (const Eigen::Vector3f& p : points) {
    x[0] = p.x();
    x[1] = p.y();
    x[2] = p.z();
    ++x;
  }
}

}  // namespace tbnpb_perception
