// tbnpb_perception/EuclideanClustering: ~input PointCloud2 (x, y, z; e.g. ColorFilter's output) -> ~output
// PointCloud2, the points of the largest cluster (same fields as the input, unorganised), and ~cluster_num
// std_msgs/Int32, the number of clusters within the size limits. /diagnostics: InputDiagnostics.
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <dynamic_reconfigure/server.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Int32.h>
#include <pluginlib/class_list_macros.hpp>

#include "tbnpb_perception/EuclideanClusteringConfig.h"
#include "tbnpb_perception/ros/cloud_bridge.h"
#include "tbnpb_perception/ros/config_params.h"
#include "tbnpb_perception/ros/input_diagnostics.h"
#include "tbnpb_perception/ros/lazy_nodelet.h"

namespace tbnpb_perception {

class EuclideanClusteringNodelet : public LazyNodelet {
 protected:
  void onInit() override {
    NodeletLazy::onInit();
    diag_ = std::make_unique<InputDiagnostics>(*nh_, *pnh_, getName(), "cluster");
    pub_ = advertise<sensor_msgs::PointCloud2>(*pnh_, "output", 1);
    num_pub_ = advertise<std_msgs::Int32>(*pnh_, "cluster_num", 1);
    server_ = std::make_shared<dynamic_reconfigure::Server<EuclideanClusteringConfig>>(*pnh_);
    server_->setCallback([this](EuclideanClusteringConfig& c, std::uint32_t) { configure(c); });
    onInitPostProcess();
  }

  void subscribe() override {
    sub_ = pnh_->subscribe("input", 1, &EuclideanClusteringNodelet::callback, this);
    diag_->setSubscribed(true);
  }
  void unsubscribe() override {
    sub_.shutdown();
    diag_->setSubscribed(false);
  }

  void configure(const EuclideanClusteringConfig& config) {
    std::lock_guard<std::mutex> lock(mutex_);
    const ClusterParams p = clusterParamsFrom(config);
    try {
      validate(p);
      params_ = p;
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
    if (!makeXyzView(*msg, &view, &why)) {
      NODELET_WARN_THROTTLE(5.0, "ignoring the cloud in frame '%s': %s", msg->header.frame_id.c_str(), why.c_str());
      diag_->refused(InputDiagnostics::Refusal::kBadFormat, why);
      return;
    }
    points_.clear();
    index_.clear();
    for (std::size_t i = 0; i < view.size(); ++i) {
      const Eigen::Vector3f p = view.xyz(i);
      if (!p.allFinite()) continue;
      points_.push_back(p);
      index_.push_back(static_cast<std::uint32_t>(i));
    }
    if (points_.empty()) {
      NODELET_WARN_THROTTLE(5.0, "ignoring a cloud without finite points (%zu points)", view.size());
      if (view.size() == 0)
        diag_->refused(InputDiagnostics::Refusal::kEmptyCloud, "the cloud has no points");
      else
        diag_->refused(InputDiagnostics::Refusal::kNoFinitePoint, "every point is NaN");
      return;
    }
    try {
      clusterer_.cluster(points_, params_, &clusters_);
    } catch (const std::invalid_argument& e) {
      NODELET_WARN_THROTTLE(5.0, "clustering failed: %s", e.what());
      diag_->refused(InputDiagnostics::Refusal::kBadFormat, e.what());
      return;
    }
    std_msgs::Int32 num;
    num.data = static_cast<int>(clusters_.size());
    num_pub_.publish(num);
    if (clusters_.empty()) {
      NODELET_INFO_THROTTLE(10.0, "no cluster of %d to %d points among %zu points", params_.min_size, params_.max_size,
                            points_.size());
      diag_->nothingFound("no cluster within the size limits");
      return;
    }
    selected_.clear();
    for (const int k : clusters_.front()) selected_.push_back(index_[k]);
    sensor_msgs::PointCloud2::Ptr out(new sensor_msgs::PointCloud2);
    selectPoints(*msg, selected_, out.get());
    pub_.publish(out);
    diag_->published();
  }

  std::mutex mutex_;  // parameters and buffers, shared by the config and cloud callbacks
  std::unique_ptr<InputDiagnostics> diag_;
  ClusterParams params_;
  std::string invalid_;
  EuclideanClusterer clusterer_;
  std::vector<Eigen::Vector3f> points_;
  std::vector<std::uint32_t> index_, selected_;
  std::vector<std::vector<int>> clusters_;
  ros::Publisher pub_, num_pub_;
  ros::Subscriber sub_;
  std::shared_ptr<dynamic_reconfigure::Server<EuclideanClusteringConfig>> server_;
};

}  // namespace tbnpb_perception

PLUGINLIB_EXPORT_CLASS(tbnpb_perception::EuclideanClusteringNodelet, nodelet::Nodelet)
