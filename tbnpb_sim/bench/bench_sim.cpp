// Physics steps per second and real-time factor of the arm + duster (1 kHz), the time a step
// spends in the robot's forward kinematics (every link through KDL, tbnpb_kinematics, as
// Pr2Sim::step calls it), and camera frame times at 640x480 and 320x240, with the real-time
// factor of physics + camera at 15 Hz; the same
// for the MusashiLarm (ODE arm, 15 muscles, duster in the hand, Astra S at 640x480) with
// --musashi (launch_scripts/scripts/musashi_bench merges it with the conversion's figures).
// Prints one JSON line.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include <fstream>
#include <sstream>

#include "tbnpb_sim/musashi_sim.h"
#include "tbnpb_sim/pr2_sim.h"

using namespace tbnpb_sim;
using Clock = std::chrono::steady_clock;

// The median time [ms] to render one frame of the simulation's scene, over 15 frames 66 steps apart
// (the arm moves between them).
template <class Sim>
double medianFrameMs(Sim& sim, const CameraParams& params) {
  DepthCamera cam(params);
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
}

// The MusashiLarm: physics alone (median of 5 runs of 3000 steps while the arm moves between
// postures) and physics + one 640x480 frame every 1/15 s.
void benchMusashi() {
  std::ifstream f(TBNPB_MUSASHI_URDF);
  std::stringstream ss;
  ss << f.rdbuf();
  MusashiParams p;
  p.initial = musashiWorkingPosture();
  MusashiSim sim(ss.str(), p);
  const std::vector<std::string> joints = p.commanded_joints;
  std::vector<double> step_us;
  std::string why;
  for (int run = 0; run < 5; ++run) {
    std::vector<double> q;
    for (const auto& j : joints) q.push_back(p.initial.at(j) + 0.2 * std::sin(1.3 * run + j.size()));
    sim.commandJoints(joints, q, why);
    const auto a = Clock::now();
    for (int i = 0; i < 3000; ++i) sim.step();
    step_us.push_back(1e6 * std::chrono::duration<double>(Clock::now() - a).count() / 3000);
  }
  std::sort(step_us.begin(), step_us.end());
  const double us = step_us[step_us.size() / 2];
  const double frame = medianFrameMs(sim, astraSCamera());
  const double rtf = p.dt / (us * 1e-6);
  const double rtf_cam = 1.0 / (1000 * us * 1e-6 + 15 * frame / 1e3);
  std::printf(
      "{\"bench\": \"tbnpb_sim_musashi\", \"muscles\": %zu, \"physics_step_us\": %.1f, "
      "\"physics_real_time_factor\": %.1f, \"camera_640x480_ms\": %.2f, "
      "\"real_time_factor_with_camera_15hz_640x480\": %.2f}\n",
      sim.muscles().size(), us, rtf, frame, rtf_cam);
}

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "--musashi") {
    benchMusashi();
    return 0;
  }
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
  // The forward kinematics of one step: every link's pose at the arm's current joint positions.
  std::vector<double> fk_us;
  size_t links = 0;
  const JointPositions q = sim.positions();
  for (int run = 0; run < 5; ++run) {
    const auto a = Clock::now();
    for (int i = 0; i < 2000; ++i) links += model.forwardKinematics(q).size();
    fk_us.push_back(1e6 * std::chrono::duration<double>(Clock::now() - a).count() / 2000);
  }
  std::sort(fk_us.begin(), fk_us.end());

  const double vga = medianFrameMs(sim, CameraParams().scaled(640, 480));
  const double qvga = medianFrameMs(sim, CameraParams().scaled(320, 240));
  const double step_s = physics_s / steps;
  const double rtf = sp.dt / step_s;
  // one simulated second: 1000 steps + 15 frames
  const double rtf_cam = 1.0 / (1000 * step_s + 15 * vga / 1e3);
  std::printf(
      "{\"bench\": \"tbnpb_sim\", \"physics_steps_per_s\": %.0f, \"physics_real_time_factor\": %.1f, "
      "\"forward_kinematics_us\": %.2f, \"forward_kinematics_links\": %zu, "
      "\"camera_640x480_ms\": %.2f, \"camera_320x240_ms\": %.2f, \"real_time_factor_with_camera_15hz_640x480\": "
      "%.2f}\n",
      1.0 / step_s, rtf, fk_us[fk_us.size() / 2], links / 10000, vga, qvga, rtf_cam);
  return 0;
}
