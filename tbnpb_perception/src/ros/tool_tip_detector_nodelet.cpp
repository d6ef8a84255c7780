// tbnpb_perception/ToolTipDetector: the whole chain (colour + region filter, voxel grid, Euclidean clustering,
// centroid of the largest cluster) in one callback, reading the PointCloud2 in place. ~input PointCloud2 (XYZRGB)
// -> ~output geometry_msgs/PointStamped in ~target_frame (default base_link, tf2 at the cloud's stamp, waiting at
// most ~tf_timeout seconds; ~surface_offset moves it that far behind the visible surface along the viewing ray),
// ~marker (visualization_msgs/Marker) and ~cluster_num (std_msgs/Int32). The dynamic parameters are those of
// ColorFilter and EuclideanClustering together. /diagnostics: InputDiagnostics (the clouds, the tip, refusals).
#include <cmath>
#include <memory>
#include <mutex>
#include <string>

#include <dynamic_reconfigure/server.h>
#include <geometry_msgs/PointStamped.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Int32.h>
#include <tbnpb_common/lock_step.h>
#include <visualization_msgs/Marker.h>
#include <pluginlib/class_list_macros.hpp>

#include "tbnpb_perception/ToolTipDetectorConfig.h"
#include "tbnpb_perception/ros/cloud_bridge.h"
#include "tbnpb_perception/ros/config_params.h"
#include "tbnpb_perception/ros/input_diagnostics.h"
#include "tbnpb_perception/ros/lazy_nodelet.h"
#include "tbnpb_perception/ros/tip_output.h"

namespace tbnpb_perception {

class ToolTipDetectorNodelet : public LazyNodelet {
 protected:
  void onInit() override {
    NodeletLazy::onInit();
    diag_ = std::make_unique<InputDiagnostics>(*nh_, *pnh_, getName(), "tip");
    output_ = TipOutput::fromParams(*pnh_, getName());
    lock_step_ = tbnpb_common::LockStep(*nh_, getName());
    // the tip goes to the learning node: in lock step passed on with the frame that gave it
    pub_ = tbnpb_common::PassOnPublisher(advertise<geometry_msgs::PointStamped>(*pnh_, "output", 1), "tip");
    marker_pub_ = advertise<visualization_msgs::Marker>(*pnh_, "marker", 1);
    num_pub_ = advertise<std_msgs::Int32>(*pnh_, "cluster_num", 1);
    server_ = std::make_shared<dynamic_reconfigure::Server<ToolTipDetectorConfig>>(*pnh_);
    server_->setCallback([this](ToolTipDetectorConfig& c, std::uint32_t) { configure(c); });
    onInitPostProcess();
  }

  void subscribe() override {
    // each frame acknowledged as "cloud" when the callback returns (in lock step)
    sub_ = lock_step_.subscribe(*pnh_, "input", 1, "cloud", &ToolTipDetectorNodelet::callback, this,
                                ros::TransportHints().tcpNoDelay());
    diag_->setSubscribed(true);
  }
  void unsubscribe() override {
    sub_.shutdown();
    diag_->setSubscribed(false);
  }

  void configure(const ToolTipDetectorConfig& config) {
    std::lock_guard<std::mutex> lock(mutex_);
    DetectorParams p;
    p.filter = filterParamsFrom(config);
    p.cluster = clusterParamsFrom(config);
    try {
      detector_.setParams(p);
      invalid_.clear();
    } catch (const std::invalid_argument& e) {
      invalid_ = e.what();
      NODELET_ERROR("rejected parameters: %s; nothing is published until they are fixed", e.what());
    }
    diag_->setInvalidParameters(invalid_);
  }

  void callback(const sensor_msgs::PointCloud2::ConstPtr& msg) {
    diag_->received();
    TipResult result;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!invalid_.empty()) {
        NODELET_WARN_THROTTLE(5.0, "invalid parameters (%s): nothing published", invalid_.c_str());
        diag_->refused(InputDiagnostics::Refusal::kInvalidParameters, invalid_);
        return;
      }
      CloudView view;
      std::string why;
      if (!makeView(*msg, &view, &why)) {
        NODELET_WARN_THROTTLE(5.0, "ignoring the cloud in frame '%s': %s", msg->header.frame_id.c_str(), why.c_str());
        diag_->refused(InputDiagnostics::Refusal::kBadFormat, why);
        return;
      }
      try {
        result = detector_.detect(view);
      } catch (const std::invalid_argument& e) {
        NODELET_WARN_THROTTLE(5.0, "detection failed: %s", e.what());
        diag_->refused(InputDiagnostics::Refusal::kBadFormat, e.what());
        return;
      }
    }
    switch (result.status) {
      case TipStatus::kFound:
        break;
      case TipStatus::kEmptyCloud:
      case TipStatus::kNoFinitePoint:
        NODELET_WARN_THROTTLE(5.0, "ignoring the cloud: %s", toString(result.status));
        diag_->refused(result.status == TipStatus::kEmptyCloud ? InputDiagnostics::Refusal::kEmptyCloud
                                                               : InputDiagnostics::Refusal::kNoFinitePoint,
                       toString(result.status));
        return;
      default:
        NODELET_INFO_THROTTLE(10.0, "no tool tip: %s (%zu points passed the filter)", toString(result.status),
                              result.num_filtered);
        diag_->nothingFound(toString(result.status));
        if (num_pub_.getNumSubscribers() > 0) publishNum(result);
        return;
    }
    std::string why;
    if (!output_->publish(msg->header, result, pub_, marker_pub_, getName(), &why)) {
      NODELET_WARN_THROTTLE(5.0, "tip not published: %s", why.c_str());
      diag_->refused(InputDiagnostics::Refusal::kNoTransform, why);
      return;
    }
    diag_->published();
    if (num_pub_.getNumSubscribers() > 0) publishNum(result);
  }

  void publishNum(const TipResult& result) {
    std_msgs::Int32 num;
    num.data = static_cast<int>(result.num_clusters);
    num_pub_.publish(num);
  }

  std::mutex mutex_;  // the detector's parameters and buffers, shared by the config and cloud callbacks
  std::unique_ptr<InputDiagnostics> diag_;
  ToolTipDetector detector_;
  std::string invalid_;
  std::unique_ptr<TipOutput> output_;
  tbnpb_common::PassOnPublisher pub_;
  ros::Publisher marker_pub_, num_pub_;
  ros::Subscriber sub_;
  tbnpb_common::LockStep lock_step_;  // /tbnpb/lock_step
  std::shared_ptr<dynamic_reconfigure::Server<ToolTipDetectorConfig>> server_;
};

}  // namespace tbnpb_perception

PLUGINLIB_EXPORT_CLASS(tbnpb_perception::ToolTipDetectorNodelet, nodelet::Nodelet)
