// CameraThread (pr2_sim's ~camera_thread): frames rendered beside the caller, one at a time, the
// ones offered while it is busy dropped and counted.
#include <gtest/gtest.h>

#include <chrono>
#include <mutex>
#include <thread>

#include "tbnpb_sim/camera_thread.h"

using tbnpb_sim::CameraParams;
using tbnpb_sim::CameraThread;
using tbnpb_sim::DepthCamera;
using tbnpb_sim::DepthImage;
using tbnpb_sim::Primitive;

namespace {

// Polls `done` for at most 5 s of wall time.
template <class Done>
bool within5s(Done done) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

}  // namespace

TEST(CameraThread, SendsEachFrameItRendersAndDropsWhatComesWhileBusy) {
  DepthCamera camera(CameraParams().scaled(320, 240));
  std::mutex mutex;
  int valid = -1;
  CameraThread thread(camera, false, [&](const DepthImage& image) {
    std::lock_guard<std::mutex> lock(mutex);
    valid = image.valid;
  });
  // a wall 2 m ahead of the optical frame (z forward) fills the view
  const std::vector<Primitive> wall = {Primitive::plane({0, 0, 2}, {0, 0, -1}, {0.5f, 0.5f, 0.5f})};
  EXPECT_TRUE(thread.offer(wall, Eigen::Isometry3d::Identity()));
  EXPECT_FALSE(thread.offer(wall, Eigen::Isometry3d::Identity())) << "the first is still waiting or rendering";
  ASSERT_TRUE(within5s([&] { return thread.sent() == 1; }));
  EXPECT_EQ(thread.dropped(), 1u);
  {
    std::lock_guard<std::mutex> lock(mutex);
    EXPECT_EQ(valid, 320 * 240) << "every pixel sees the wall";
  }
  ASSERT_TRUE(within5s([&] { return thread.offer(wall, Eigen::Isometry3d::Identity()); })) << "free again";
  EXPECT_TRUE(within5s([&] { return thread.sent() == 2; }));
}
