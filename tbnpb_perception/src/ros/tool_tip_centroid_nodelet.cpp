// tbnpb_perception/ToolTipCentroid: ~input PointCloud2 (one cluster, e.g. EuclideanClustering's output) ->
// ~output geometry_msgs/PointStamped, the centroid of its finite points in ~target_frame (default base_link,
// through tf2 at the cloud's stamp, waiting at most ~tf_timeout seconds; ~surface_offset moves it that far behind
// the visible surface along the viewing ray), and ~marker (visualization_msgs/Marker). /diagnostics: InputDiagnostics.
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
#include "tbnpb_perception/ros/input_diagnostics.h"
#include "tbnpb_perception/ros/lazy_nodelet.h"
#include "tbnpb_perception/ros/tip_output.h"

namespace tbnpb_perception {

class ToolTipCentroidNodelet : public LazyNodelet {
 protected:
  void onInit() override {
    NodeletLazy::onInit();
    diag_ = std::make_unique<InputDiagnostics>(*nh_, *pnh_, getName(), "tip");
    output_ = TipOutput::fromParams(*pnh_, getName());
    pub_ = advertise<geometry_msgs::PointStamped>(*pnh_, "output", 1);
    marker_pub_ = advertise<visualization_msgs::Marker>(*pnh_, "marker", 1);
    onInitPostProcess();
  }

  void subscribe() override {
    sub_ = pnh_->subscribe("input", 1, &ToolTipCentroidNodelet::callback, this);
    diag_->setSubscribed(true);
  }
  void unsubscribe() override {
    sub_.shutdown();
    diag_->setSubscribed(false);
  }

  void callback(const sensor_msgs::PointCloud2::ConstPtr& msg) {
    diag_->received();
    TipResult result;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      CloudView view;
      std::string why;
      if (!makeXyzView(*msg, &view, &why)) {
        NODELET_WARN_THROTTLE(5.0, "ignoring the cloud in frame '%s': %s", msg->header.frame_id.c_str(), why.c_str());
        diag_->refused(InputDiagnostics::Refusal::kBadFormat, why);
        return;
      }
      points_.clear();
      for (std::size_t i = 0; i < view.size(); ++i) {
        const Eigen::Vector3f p = view.xyz(i);
        if (p.allFinite()) points_.push_back(p);
      }
      if (points_.empty()) {
        NODELET_WARN_THROTTLE(5.0, "ignoring a cluster without finite points (%zu points)", view.size());
        if (view.size() == 0)
          diag_->refused(InputDiagnostics::Refusal::kEmptyCloud, "the cluster has no points");
        else
          diag_->refused(InputDiagnostics::Refusal::kNoFinitePoint, "every point is NaN");
        return;
      }
      clusterStats(points_, nullptr, &result);
    }
    std::string why;
    if (!output_->publish(msg->header, result, pub_, marker_pub_, getName(), &why)) {
      NODELET_WARN_THROTTLE(5.0, "tip not published: %s", why.c_str());
      diag_->refused(InputDiagnostics::Refusal::kNoTransform, why);
      return;
    }
    diag_->published();
  }

  std::mutex mutex_;  // the point buffer (callbacks may run on several threads)
  std::unique_ptr<InputDiagnostics> diag_;
  std::vector<Eigen::Vector3f> points_;
  std::unique_ptr<TipOutput> output_;
  ros::Publisher pub_, marker_pub_;
  ros::Subscriber sub_;
};

}  // namespace tbnpb_perception

PLUGINLIB_EXPORT_CLASS(tbnpb_perception::ToolTipCentroidNodelet, nodelet::Nodelet)
