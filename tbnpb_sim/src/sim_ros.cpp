#include "tbnpb_sim/sim_ros.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cstring>

namespace tbnpb_sim {

tbnpb_msgs::GraspState toMsg(const GraspState& g) {
  tbnpb_msgs::GraspState m;
  m.tool_type = g.tool_type;
  m.l_tool = g.l_tool;
  m.phi_tool = g.phi_tool;
  m.psi_tool = g.psi_tool;
  m.label = g.label();
  return m;
}

void toCloud(const DepthImage& image, const std::string& frame, const ros::Time& stamp, sensor_msgs::PointCloud2& c) {
  c.header.stamp = stamp;
  c.header.frame_id = frame;
  c.height = static_cast<uint32_t>(image.height);
  c.width = static_cast<uint32_t>(image.width);
  c.is_dense = false;
  c.is_bigendian = false;
  c.fields.clear();
  const char* names[4] = {"x", "y", "z", "rgb"};
  for (uint32_t i = 0; i < 4; ++i) {
    sensor_msgs::PointField f;
    f.name = names[i];
    f.offset = 4 * i;
    f.datatype = sensor_msgs::PointField::FLOAT32;
    f.count = 1;
    c.fields.push_back(f);
  }
  c.point_step = 16;
  c.row_step = c.point_step * c.width;
  c.data.resize(static_cast<size_t>(c.row_step) * c.height);
  const size_t n = static_cast<size_t>(image.width) * static_cast<size_t>(image.height);
  for (size_t k = 0; k < n; ++k) {
    uint8_t* p = &c.data[16 * k];
    std::memcpy(p, &image.xyz[3 * k], 12);
    // PCL's packed rgb: 0x00RRGGBB in a float's bytes
    const uint32_t rgb =
        (uint32_t(image.rgb[3 * k]) << 16) | (uint32_t(image.rgb[3 * k + 1]) << 8) | uint32_t(image.rgb[3 * k + 2]);
    std::memcpy(p + 12, &rgb, 4);
  }
}

visualization_msgs::MarkerArray toolMarkers(const std::vector<Capsule>& shapes, const std::string& frame,
                                            const ros::Time& stamp) {
  visualization_msgs::MarkerArray arr;
  int id = 0;
  for (const Capsule& c : shapes) {
    visualization_msgs::Marker m;
    m.header.stamp = stamp;
    m.header.frame_id = frame;
    m.ns = "tbnpb_sim_tool";
    m.id = id++;
    m.type = c.length > 0 ? visualization_msgs::Marker::CYLINDER : visualization_msgs::Marker::SPHERE;
    m.pose.position.x = c.center.x();
    m.pose.position.y = c.center.y();
    m.pose.position.z = c.center.z();
    const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), c.axis);
    m.pose.orientation.w = q.w();
    m.pose.orientation.x = q.x();
    m.pose.orientation.y = q.y();
    m.pose.orientation.z = q.z();
    m.scale.x = m.scale.y = 2 * c.radius;
    m.scale.z = c.length > 0 ? c.length : 2 * c.radius;
    m.color.r = c.color.x();
    m.color.g = c.color.y();
    m.color.b = c.color.z();
    m.color.a = 1.0f;
    m.lifetime = ros::Duration(0.5);
    arr.markers.push_back(m);
  }
  return arr;
}

visualization_msgs::MarkerArray muscleMarkers(const std::vector<std::vector<Eigen::Vector3d>>& paths,
                                              const Eigen::VectorXd& tensions, double red_at, const std::string& frame,
                                              const ros::Time& stamp) {
  visualization_msgs::MarkerArray arr;
  for (size_t m = 0; m < paths.size(); ++m) {
    visualization_msgs::Marker mk;
    mk.header.stamp = stamp;
    mk.header.frame_id = frame;
    mk.ns = "tbnpb_sim_muscles";
    mk.id = static_cast<int>(m);
    mk.type = visualization_msgs::Marker::LINE_STRIP;
    mk.pose.orientation.w = 1.0;
    mk.scale.x = 0.008;
    const double a = std::min(1.0, tensions[static_cast<Eigen::Index>(m)] / red_at);
    mk.color.r = 1.0f;
    mk.color.g = static_cast<float>(1 - a);
    mk.color.b = 0.0f;
    mk.color.a = 1.0f;
    mk.lifetime = ros::Duration(0.5);
    for (const Eigen::Vector3d& p : paths[m]) {
      geometry_msgs::Point g;
      g.x = p.x();
      g.y = p.y();
      g.z = p.z();
      mk.points.push_back(g);
    }
    arr.markers.push_back(mk);
  }
  return arr;
}

tbnpb_lcm::muscle_state_t muscleState(const MusashiSim& sim, int64_t utime) {
  tbnpb_lcm::muscle_state_t s;
  s.utime = utime;
  const Eigen::VectorXd& l = sim.wireLengths();
  const Eigen::VectorXd& f = sim.tensions();
  s.n = static_cast<int32_t>(l.size());
  s.lengths.assign(l.data(), l.data() + l.size());
  s.tensions.assign(f.data(), f.data() + f.size());
  const Eigen::VectorXd q = sim.jointAngles();
  for (size_t j = 0; j < sim.kinematics().joints().size(); ++j) {
    s.joint_names.push_back(sim.kinematics().joints()[j].name);
    s.joint_angles.push_back(q[static_cast<Eigen::Index>(j)]);
  }
  s.n_joints = static_cast<int32_t>(s.joint_names.size());
  return s;
}

}  // namespace tbnpb_sim
