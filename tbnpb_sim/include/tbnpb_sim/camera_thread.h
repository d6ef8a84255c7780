// A head camera that renders in a thread of its own (pr2_sim's ~camera_thread, on the wall
// clock), without ROS: the physics keeps real time whatever rendering costs, a frame offered
// while the last one is still waiting or being rendered is dropped (counted), as a camera's
// driver drops what it cannot send, and each rendered frame is handed to `send` when it is
// done, to be stamped then (a Kinect's driver stamps a frame on arrival, after its exposure).
#pragma once

#include <Eigen/Geometry>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "tbnpb_sim/camera.h"

namespace tbnpb_sim {

class CameraThread {
 public:
  using Send = std::function<void(const DepthImage&)>;

  // Renders through `camera` (kept; used by this thread only), with its noise when `noise`.
  CameraThread(DepthCamera& camera, bool noise, Send send);
  ~CameraThread();  // stops and joins the thread (a frame being rendered is finished first)
  CameraThread(const CameraThread&) = delete;
  CameraThread& operator=(const CameraThread&) = delete;

  // The scene and the camera's pose as they are now, for the next frame; false when it was
  // dropped.
  bool offer(std::vector<Primitive> scene, const Eigen::Isometry3d& pose);
  uint64_t sent() const { return sent_.load(); }
  uint64_t dropped() const { return dropped_.load(); }

 private:
  void loop();

  DepthCamera& camera_;
  const bool noise_;
  const Send send_;
  DepthImage image_;  // this thread's
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<Primitive> scene_;  // the frame handed over (mutex_)
  Eigen::Isometry3d pose_ = Eigen::Isometry3d::Identity();
  bool pending_ = false, rendering_ = false, stop_ = false;
  std::atomic<uint64_t> sent_{0}, dropped_{0};
  std::thread thread_;  // last: started once the rest is there
};

}  // namespace tbnpb_sim
