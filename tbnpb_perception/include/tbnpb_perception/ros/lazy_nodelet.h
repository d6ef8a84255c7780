// The base of the package's nodelets: nodelet_topic_tools::NodeletLazy (subscribe to the input only while
// someone listens), plus a check every second for a subscriber its connection callbacks missed: one that
// connects while the publishers are being set up, such as a node already listening when perception is
// restarted.
#pragma once

#include <nodelet_topic_tools/nodelet_lazy.h>
#include <ros/ros.h>

namespace tbnpb_perception {

class LazyNodelet : public nodelet_topic_tools::NodeletLazy {
 protected:
  void onInitPostProcess() override {
    NodeletLazy::onInitPostProcess();
    recheck_ =
        pnh_->createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { subscribeIfMissed(); });
  }

 private:
  void subscribeIfMissed() {
    boost::mutex::scoped_lock lock(connection_mutex_);
    if (!lazy_ || connection_status_ == nodelet_topic_tools::SUBSCRIBED) return;
    for (const ros::Publisher& pub : publishers_) {
      if (pub.getNumSubscribers() > 0) {
        NODELET_INFO("a subscriber connected during start-up: subscribing to the input now");
        subscribe();
        connection_status_ = nodelet_topic_tools::SUBSCRIBED;
        ever_subscribed_ = true;
        return;
      }
    }
  }

  ros::WallTimer recheck_;
};

}  // namespace tbnpb_perception
