#include "tbnpb_sim/camera_thread.h"

#include <utility>

namespace tbnpb_sim {

CameraThread::CameraThread(DepthCamera& camera, bool noise, Send send)
    : camera_(camera), noise_(noise), send_(std::move(send)), thread_([this] { loop(); }) {}

CameraThread::~CameraThread() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

bool CameraThread::offer(std::vector<Primitive> scene, const Eigen::Isometry3d& pose) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (pending_ || rendering_) {
    ++dropped_;
    return false;
  }
  scene_ = std::move(scene);
  pose_ = pose;
  pending_ = true;
  cv_.notify_one();
  return true;
}

void CameraThread::loop() {
  std::vector<Primitive> scene;
  Eigen::Isometry3d pose;
  while (true) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [this] { return pending_ || stop_; });
      if (stop_) return;
      scene.swap(scene_);
      pose = pose_;
      pending_ = false;
      rendering_ = true;
    }
    camera_.render(scene, pose, image_, noise_);
    send_(image_);
    ++sent_;
    std::lock_guard<std::mutex> lock(mutex_);
    rendering_ = false;
  }
}

}  // namespace tbnpb_sim
