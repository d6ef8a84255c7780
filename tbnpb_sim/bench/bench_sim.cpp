// Physics steps per second and real-time factor of the arm + duster (1 kHz), and camera frame
// times at 640x480 and 320x240, with the real-time factor of physics + camera at 15 Hz.
// Prints one JSON line.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "tbnpb_sim/pr2_sim.h"

using namespace tbnpb_sim;
using Clock = std::chrono::steady_clock;

int main() {
  const RobotModel model = RobotModel::fromFile(TBNPB_SIM_URDF);
  SimParams sp;
  sp.initial = {{"torso_lift_joint", 0.3}, {"head_tilt_joint", 0.5}};
  Pr2Sim sim(model, sp, {}, GraspState());
  // Keep the arm moving: a slow sweep of two joints.
  std::string why;
  Trajectory t;
  t.joints = {"r_shoulder_pan_joint", "r_elbow_flex_joint"};
  for (int i = 1; i <= 20; ++i) {
    t.times.push_back(0.5 * i);
    t.positions.push_back({-0.8 + 0.6 * std::sin(0.7 * i), -1.0 + 0.5 * std::cos(0.9 * i)});
  }
  sim.setTrajectory(t, why);
  const int steps = 10000;
  auto t0 = Clock::now();
  for (int i = 0; i < steps; ++i) sim.step();
  const double physics_s = std::chrono::duration<double>(Clock::now() - t0).count();

  auto frame_ms = [&](int w, int h) {
    DepthCamera cam(CameraParams().scaled(w, h));
    DepthImage img;
    std::vector<double> ms;
    for (int i = 0; i < 15; ++i) {
      for (int k = 0; k < 66; ++k) sim.step();
      const auto a = Clock::now();
      sim.render(cam, img);
      ms.push_back(1e3 * std::chrono::duration<double>(Clock::now() - a).count());
    }
    std::sort(ms.begin(), ms.end());
    return ms[ms.size() / 2];
  };
  const double vga = frame_ms(640, 480), qvga = frame_ms(320, 240);
  const double step_s = physics_s / steps;
  const double rtf = sp.dt / step_s;
  // one simulated second: 1000 steps + 15 frames
  const double rtf_cam = 1.0 / (1000 * step_s + 15 * vga / 1e3);
  std::printf(
      "{\"bench\": \"tbnpb_sim\", \"physics_steps_per_s\": %.0f, \"physics_real_time_factor\": %.1f, "
      "\"camera_640x480_ms\": %.2f, \"camera_320x240_ms\": %.2f, \"real_time_factor_with_camera_15hz_640x480\": "
      "%.2f}\n",
      1.0 / step_s, rtf, vga, qvga, rtf_cam);
  return 0;
}
