#include "tbnpb_perception/ros/tip_output.h"

#include <algorithm>
#include <cmath>

#include <tbnpb_common/lock_step.h>
#include <tf2/exceptions.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

namespace tbnpb_perception {

TipOutput::TipOutput(const std::string& target_frame, double tf_timeout, double surface_offset)
    : target_frame_(target_frame), timeout_(std::max(tf_timeout, 0.0)), surface_offset_(surface_offset) {
  if (!target_frame_.empty()) {
    buffer_ = std::make_unique<tf2_ros::Buffer>();
    listener_ = std::make_unique<tf2_ros::TransformListener>(*buffer_);
  }
}

std::unique_ptr<TipOutput> TipOutput::fromParams(const ros::NodeHandle& pnh, const std::string& name) {
  std::string target_frame;
  double tf_timeout, surface_offset;
  pnh.param<std::string>("target_frame", target_frame, "base_link");
  pnh.param("tf_timeout", tf_timeout, 0.1);
  pnh.param("surface_offset", surface_offset, 0.0);
  if (!std::isfinite(tf_timeout) || tf_timeout < 0.0 || tf_timeout > 10.0 || !std::isfinite(surface_offset) ||
      std::abs(surface_offset) > 1.0) {
    ROS_ERROR_NAMED(name,
                    "%s: ~tf_timeout must lie in [0, 10] s and ~surface_offset in [-1, 1] m (got %g, %g); "
                    "using 0.1 and 0",
                    name.c_str(), tf_timeout, surface_offset);
    tf_timeout = 0.1;
    surface_offset = 0.0;
  }
  auto out = std::make_unique<TipOutput>(target_frame, tf_timeout, surface_offset);
  // simulated time stands until the frame is processed: tf is waited for on the wall clock
  if (tbnpb_common::LockStep::enabledIn(pnh)) out->waitInWallTime(pnh.param("lock_step_tf_timeout", 1.0));
  return out;
}

void TipOutput::transform(const geometry_msgs::PointStamped& in, geometry_msgs::PointStamped* out) {
  if (wall_timeout_ <= 0.0) {
    *out = buffer_->transform(in, target_frame_, timeout_);
    return;
  }
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(wall_timeout_);
  while (!buffer_->canTransform(target_frame_, in.header.frame_id, in.header.stamp, ros::Duration(0)) &&
         ros::WallTime::now() < deadline) {
    ros::WallDuration(0.0005).sleep();
  }
  *out = buffer_->transform(in, target_frame_, ros::Duration(0));  // throws with the reason if it never came
}

bool TipOutput::toTarget(const std_msgs::Header& cloud_header, const TipResult& result,
                         geometry_msgs::PointStamped* out, std::string* why) {
  if (!result.found()) {
    *why = toString(result.status);
    return false;
  }
  Eigen::Vector3d c = result.centroid;
  if (surface_offset_ != 0.0 && c.norm() > 1e-9) c += surface_offset_ * c.normalized();
  geometry_msgs::PointStamped in;
  in.header = cloud_header;
  in.point.x = c.x();
  in.point.y = c.y();
  in.point.z = c.z();
  if (target_frame_.empty() || target_frame_ == cloud_header.frame_id) {
    *out = in;
    return true;
  }
  if (cloud_header.frame_id.empty()) {
    *why = "the cloud has no frame_id";
    return false;
  }
  try {
    transform(in, out);
  } catch (const tf2::TransformException& e) {
    *why = std::string("no transform from '") + cloud_header.frame_id + "' to '" + target_frame_ +
           "' at the cloud's stamp: " + e.what();
    return false;
  }
  return true;
}

visualization_msgs::Marker tipMarker(const geometry_msgs::PointStamped& tip, const TipResult& result,
                                     const std::string& ns) {
  visualization_msgs::Marker m;
  m.header = tip.header;
  m.ns = ns;
  m.id = 0;
  m.type = visualization_msgs::Marker::SPHERE;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.position = tip.point;
  m.pose.orientation.w = 1.0;
  const double d = std::max(result.extent.maxCoeff(), 0.01);
  m.scale.x = m.scale.y = m.scale.z = d;
  m.color.r = 0.1f;
  m.color.g = 0.9f;
  m.color.b = 0.2f;
  m.color.a = 0.7f;
  m.lifetime = ros::Duration(1.0);
  return m;
}

}  // namespace tbnpb_perception
