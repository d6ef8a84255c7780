// tbnpb_perception/ToolTipCentroid: ~input PointCloud2 (one cluster, e.g. EuclideanClustering's output) ->
// ~output geometry_msgs/PointStamped, the centroid of its finite points in ~target_frame (default base_link,
// through tf2 at the cloud's stamp, waiting at most ~tf_timeout seconds; ~surface_offset moves it that far behind
// the visible surface along the viewing ray), and ~marker (visualization_msgs/Marker).
#include <cmath>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <geometry_msgs/PointStamped.h>
#include <sensor_msgs/PointCloud2.h>
#include <visualization_msgs/Marker.h>
#include <pluginlib/class_list_macros.hpp>

#include "tbnpb_perception/ros/cloud_bridge.h"
#include "tbnpb_perception/ros/lazy_nodelet.h"
#include "tbnpb_perception/ros/tip_output.h"

namespace tbnpb_perception {

class ToolTipCentroidNodelet : public LazyNodelet {
 protected:
  void onInit() override {
    NodeletLazy::onInit();
    output_ = TipOutput::fromParams(*pnh_, getName());
    pub_ = advertise<geometry_msgs::PointStamped>(*pnh_, "output", 1);
    marker_pub_ = advertise<visualization_msgs::Marker>(*pnh_, "marker", 1);
    onInitPostProcess();
  }

  void subscribe() override { sub_ = pnh_->subscribe("input", 1, &ToolTipCentroidNodelet::callback, this); }
  void unsubscribe() override { sub_.shutdown(); }

  void callback(const sensor_msgs::PointCloud2::ConstPtr& msg) {
    TipResult result;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      CloudView view;
      std::string why;
      if (!makeXyzView(*msg, &view, &why)) {
        NODELET_WARN_THROTTLE(5.0, "ignoring the cloud in frame '%s': %s", msg->header.frame_id.c_str(), why.c_str());
        return;
      }
      points_.clear();
      for (std::size_t i = 0; i < view.size(); ++i) {
        const Eigen::Vector3f p = view.xyz(i);
        if (p.allFinite()) points_.push_back(p);
      }
      if (points_.empty()) {
        NODELET_WARN_THROTTLE(5.0, "ignoring a cluster without finite points (%zu points)", view.size());
        return;
      }
      clusterStats(points_, nullptr, &result);
    }
    std::string why;
    if (!output_->publish(msg->header, result, pub_, marker_pub_, getName(), &why)) {
      NODELET_WARN_THROTTLE(5.0, "tip not published: %s", why.c_str());
      return;
    }
  }

  std::mutex mutex_;  // the point buffer (callbacks may run on several threads)
  std::vector<Eigen::Vector3f> points_;
  std::unique_ptr<TipOutput> output_;
  ros::Publisher pub_, marker_pub_;
  ros::Subscriber sub_;
};

}  // namespace tbnpb_perception

PLUGINLIB_EXPORT_CLASS(tbnpb_perception::ToolTipCentroidNodelet, nodelet::Nodelet)
