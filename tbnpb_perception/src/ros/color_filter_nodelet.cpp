// tbnpb_perception/ColorFilter: ~input PointCloud2 (XYZRGB) -> ~output PointCloud2, the points that pass the HSV
// filter and the region limits (organised with NaN for the rest when ~keep_organized, the same fields as the
// input; x, y, z only when a voxel grid is on). /diagnostics: InputDiagnostics.
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <dynamic_reconfigure/server.h>
#include <sensor_msgs/PointCloud2.h>
#include <pluginlib/class_list_macros.hpp>

#include "tbnpb_perception/ColorFilterConfig.h"
#include "tbnpb_perception/ros/cloud_bridge.h"
#include "tbnpb_perception/ros/config_params.h"
#include "tbnpb_perception/ros/input_diagnostics.h"
#include "tbnpb_perception/ros/lazy_nodelet.h"

namespace tbnpb_perception {

class ColorFilterNodelet : public LazyNodelet {
 protected:
  void onInit() override {
    NodeletLazy::onInit();
    diag_ = std::make_unique<InputDiagnostics>(*nh_, *pnh_, getName(), "cloud");
    pnh_->param("keep_organized", keep_organized_, false);
    pub_ = advertise<sensor_msgs::PointCloud2>(*pnh_, "output", 1);
    server_ = std::make_shared<dynamic_reconfigure::Server<ColorFilterConfig>>(*pnh_);
    server_->setCallback([this](ColorFilterConfig& c, std::uint32_t) { configure(c); });
    onInitPostProcess();
  }

  void subscribe() override {
    sub_ = pnh_->subscribe("input", 1, &ColorFilterNodelet::callback, this);
    diag_->setSubscribed(true);
  }
  void unsubscribe() override {
    sub_.shutdown();
    diag_->setSubscribed(false);
  }

  void configure(const ColorFilterConfig& config) {
    std::lock_guard<std::mutex> lock(mutex_);
    try {
      filter_.setParams(filterParamsFrom(config));
      invalid_.clear();
    } catch (const std::invalid_argument& e) {
      invalid_ = e.what();
      NODELET_ERROR("rejected parameters: %s; nothing is published until they are fixed", e.what());
    }
    diag_->setInvalidParameters(invalid_);
  }

  void callback(const sensor_msgs::PointCloud2::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    diag_->received();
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
    if (view.size() == 0) {
      NODELET_WARN_THROTTLE(5.0, "ignoring an empty cloud");
      diag_->refused(InputDiagnostics::Refusal::kEmptyCloud, "the cloud has no points");
      return;
    }
    const float leaf = filter_.params().voxel_leaf;
    filter_.filter(view, &indices_, leaf > 0.f ? &points_ : nullptr);
    if (indices_.empty()) {
      if (countFinite(view) == 0) {
        NODELET_WARN_THROTTLE(5.0, "ignoring a cloud whose points are all NaN");
        diag_->refused(InputDiagnostics::Refusal::kNoFinitePoint, "every point is NaN");
      } else {
        NODELET_INFO_THROTTLE(10.0, "no point passes the colour and region filter");
        diag_->nothingFound("no point passes the colour and region filter");
      }
      return;
    }
    sensor_msgs::PointCloud2::Ptr out(new sensor_msgs::PointCloud2);
    if (leaf > 0.f) {
      voxelDownsample(&points_, leaf);
      xyzCloud(points_, out.get());
      out->header = msg->header;
    } else if (keep_organized_) {
      maskPoints(*msg, indices_, out.get());
    } else {
      selectPoints(*msg, indices_, out.get());
    }
    pub_.publish(out);
    diag_->published();
  }

  std::mutex mutex_;  // the filter's parameters and buffers, shared by the config and cloud callbacks
  std::unique_ptr<InputDiagnostics> diag_;
  ColorFilter filter_;
  std::string invalid_;
  bool keep_organized_ = false;
  std::vector<std::uint32_t> indices_;
  std::vector<Eigen::Vector3f> points_;
  ros::Publisher pub_;
  ros::Subscriber sub_;
  std::shared_ptr<dynamic_reconfigure::Server<ColorFilterConfig>> server_;
};

}  // namespace tbnpb_perception

PLUGINLIB_EXPORT_CLASS(tbnpb_perception::ColorFilterNodelet, nodelet::Nodelet)
