// The tip's way out: into the target frame through tf2 at the cloud's stamp, as a PointStamped and a marker.
#pragma once

#include <memory>
#include <string>

#include <geometry_msgs/PointStamped.h>
#include <ros/ros.h>
#include <std_msgs/Header.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/Marker.h>

#include "tbnpb_perception/tool_tip.h"

namespace tbnpb_perception {

class TipOutput {
 public:
  /// target_frame empty: publish in the cloud's frame. tf_timeout: longest wait for the transform [s].
  /// surface_offset [m]: move the centroid this far away from the cloud frame's origin (the camera) along its
  /// viewing ray, from the centre of the visible surface towards the centre of the object (about 2/3 of the
  /// radius for a ball); 0 publishes the centroid itself.
  TipOutput(const std::string& target_frame, double tf_timeout, double surface_offset = 0.0);

  /// From the private parameters ~target_frame (base_link), ~tf_timeout (0.1 s, within [0, 10]) and
  /// ~surface_offset (0 m, within [-1, 1]); out-of-range values are reported (logged as `name`) and replaced by
  /// the defaults.
  static std::unique_ptr<TipOutput> fromParams(const ros::NodeHandle& pnh, const std::string& name);

  /// The tip of result (in cloud_header's frame, at its stamp) in the target frame. False, with why, when the cloud
  /// has no frame or tf cannot transform (unknown frame, extrapolation, timeout).
  bool toTarget(const std_msgs::Header& cloud_header, const TipResult& result, geometry_msgs::PointStamped* out,
                std::string* why);

  /// toTarget, then publish the tip on tip_pub (a ros::Publisher, or a tbnpb_common::PassOnPublisher) and, when
  /// someone listens, its marker (namespace ns) on marker_pub. False, with why, when nothing was published.
  template <class TipPublisher>
  bool publish(const std_msgs::Header& cloud_header, const TipResult& result, const TipPublisher& tip_pub,
               const ros::Publisher& marker_pub, const std::string& ns, std::string* why);

  const std::string& targetFrame() const { return target_frame_; }

  /// Wait for the transform in wall time, at most `seconds` (lock-step simulation: simulated time stands still
  /// until this frame is processed, so a wait in ROS time would never end); <= 0 goes back to ROS time.
  void waitInWallTime(double seconds) { wall_timeout_ = seconds; }

 private:
  // In target_frame_, waiting as configured; throws tf2::TransformException.
  void transform(const geometry_msgs::PointStamped& in, geometry_msgs::PointStamped* out);

  std::string target_frame_;
  ros::Duration timeout_;
  double wall_timeout_ = 0.0;
  double surface_offset_;
  std::unique_ptr<tf2_ros::Buffer> buffer_;
  std::unique_ptr<tf2_ros::TransformListener> listener_;
};

/// A sphere at the tip, as wide as the cluster's largest extent (at least 1 cm), shown for one second.
visualization_msgs::Marker tipMarker(const geometry_msgs::PointStamped& tip, const TipResult& result,
                                     const std::string& ns);

template <class TipPublisher>
bool TipOutput::publish(const std_msgs::Header& cloud_header, const TipResult& result, const TipPublisher& tip_pub,
                        const ros::Publisher& marker_pub, const std::string& ns, std::string* why) {
  geometry_msgs::PointStamped tip;
  if (!toTarget(cloud_header, result, &tip, why)) return false;
  tip_pub.publish(tip);
  if (marker_pub.getNumSubscribers() > 0) marker_pub.publish(tipMarker(tip, result, ns));
  return true;
}

}  // namespace tbnpb_perception
