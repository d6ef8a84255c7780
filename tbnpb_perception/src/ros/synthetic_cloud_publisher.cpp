// Publishes synthetic organised XYZRGB frames of the head camera looking at a red tool tip among clutter (the
// core's makeScene), with the tip moving on a circle, and the ground truth of each frame.
//   ~points     sensor_msgs/PointCloud2 in ~frame_id
//   ~tip_truth  geometry_msgs/PointStamped, the centroid of the tip's visible points, same stamp and frame
// Parameters: ~rate [Hz] (10), ~width/~height [px] (320x240; intrinsics scale with the width), ~frame_id
// (head_mount_kinect_rgb_optical_frame), ~amplitude [m] (0.05), ~period [s] (4), ~seed (1).
#include <cmath>
#include <string>

#include <geometry_msgs/PointStamped.h>
#include <pcl_conversions/pcl_conversions.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>

#include "tbnpb_perception/synthetic_scene.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "synthetic_cloud_publisher");
  ros::NodeHandle pnh("~");
  double rate, amplitude, period;
  int width, height, seed;
  std::string frame_id;
  pnh.param("rate", rate, 10.0);
  pnh.param("width", width, 320);
  pnh.param("height", height, 240);
  pnh.param<std::string>("frame_id", frame_id, "head_mount_kinect_rgb_optical_frame");
  pnh.param("amplitude", amplitude, 0.05);
  pnh.param("period", period, 4.0);
  pnh.param("seed", seed, 1);
  if (!(rate > 0.0) || width < 8 || height < 8 || !(period > 0.0)) {
    ROS_FATAL("need rate > 0, width and height >= 8 and period > 0 (got rate %g, %dx%d, period %g)", rate, width,
              height, period);
    return 1;
  }
  ros::Publisher cloud_pub = pnh.advertise<sensor_msgs::PointCloud2>("points", 1);
  ros::Publisher truth_pub = pnh.advertise<geometry_msgs::PointStamped>("tip_truth", 10);

  tbnpb_perception::SceneParams sp;
  sp.width = width;
  sp.height = height;
  const double scale = width / 640.0;
  sp.fx = sp.fy = 525.0 * scale;
  sp.cx = (width - 1) / 2.0;
  sp.cy = (height - 1) / 2.0;
  const Eigen::Vector3f centre = sp.tip_center;
  ros::Rate loop(rate);
  const ros::Time start = ros::Time::now();
  for (std::uint32_t frame = 0; ros::ok(); ++frame) {
    const ros::Time stamp = ros::Time::now();
    const double phase = 2.0 * M_PI * (stamp - start).toSec() / period;
    sp.tip_center = centre + Eigen::Vector3f(static_cast<float>(amplitude * std::cos(phase)),
                                             static_cast<float>(amplitude * std::sin(phase)), 0.f);
    sp.seed = static_cast<std::uint32_t>(seed) + frame;
    const tbnpb_perception::Scene scene = tbnpb_perception::makeScene(sp);
    sensor_msgs::PointCloud2::Ptr msg(new sensor_msgs::PointCloud2);
    pcl::toROSMsg(*scene.cloud, *msg);
    msg->header.stamp = stamp;
    msg->header.frame_id = frame_id;
    geometry_msgs::PointStamped truth;
    truth.header = msg->header;
    truth.point.x = scene.tip_centroid.x();
    truth.point.y = scene.tip_centroid.y();
    truth.point.z = scene.tip_centroid.z();
    truth_pub.publish(truth);
    cloud_pub.publish(msg);
    ros::spinOnce();
    loop.sleep();
  }
  return 0;
}
