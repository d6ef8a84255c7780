// musashi_conversion_bench: the MusashiLarm's muscle-length conversion through ROS and in process.
//
// Against a running musashi_muscle_conversion (launch_scripts/scripts/musashi_conversion_bench
// starts one on a master of its own): `--calls` conversions of random postures within the limits
// through one persistent client (as musashi_bridge calls it), each answer checked, and the median
// of JointMuscleMapping::convert() in this process over the same postures, built from the
// robot_description the node uses. Prints one JSON line on stdout (progress on stderr):
//   {"bench": "musashi_conversion", "ros_calls_per_s": ..., "in_process_us": ..., ...}
//
//   rosrun tbnpb_musashi musashi_conversion_bench [--calls N] [--service NAME]
#include <ros/ros.h>
#include <tbnpb_msgs/JointToMuscle.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "tbnpb_kinematics/tree_kinematics.h"
#include "tbnpb_musashi/muscles.h"

namespace {

using Clock = std::chrono::steady_clock;

const std::vector<std::string> kJoints = {"l_shoulder_p_joint", "l_shoulder_r_joint", "l_shoulder_y_joint",
                                          "l_elbow_p_joint", "l_elbow_y_joint"};
constexpr int kPostures = 256;           // distinct random postures, cycled
constexpr int kInProcessCalls = 100000;  // each timed alone; the median is robust to preemption

int fail(const std::string& why) {
  std::fprintf(stderr, "musashi_conversion_bench: %s\n", why.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "musashi_conversion_bench", ros::init_options::AnonymousName);
  int calls = 5000;
  std::string service = "/musashi_muscle_conversion/joint_to_muscle";
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--calls") && i + 1 < argc) {
      calls = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--service") && i + 1 < argc) {
      service = argv[++i];
    } else {
      return fail(std::string("unknown argument '") + argv[i] + "' (--calls N, --service NAME)");
    }
  }
  if (calls < 1) return fail("--calls must be >= 1");
  ros::NodeHandle nh;
  std::string urdf;
  if (!nh.getParam("robot_description", urdf)) return fail("no robot_description on the master");

  try {
    const tbnpb_kinematics::TreeKinematics kin(urdf);
    const tbnpb_musashi::MuscleGeometry geometry(kin, tbnpb_musashi::musashiMuscleRoutes());
    const tbnpb_musashi::JointMuscleMapping mapping(geometry, tbnpb_musashi::MuscleParams().margin);

    // random postures within the limits (a fixed seed: the same work every run)
    std::mt19937 rng(1);
    std::vector<std::vector<double>> postures(kPostures);
    for (auto& q : postures) {
      for (const std::string& name : kJoints) {
        const int j = kin.jointIndex(name);
        if (j < 0) return fail("the URDF has no joint " + name);
        const auto& joint = kin.joints()[static_cast<size_t>(j)];
        q.push_back(std::uniform_real_distribution<double>(joint.lower, joint.upper)(rng));
      }
    }

    // through ROS: one persistent connection, every answer checked
    if (!ros::service::waitForService(service, ros::Duration(30.0))) return fail(service + " did not come up in 30 s");
    ros::ServiceClient client = nh.serviceClient<tbnpb_msgs::JointToMuscle>(service, /*persistent=*/true);
    tbnpb_msgs::JointToMuscle srv;
    srv.request.joint_names = kJoints;
    for (int i = 0; i < 50; ++i) {  // warm-up: the connection and the server's buffers
      srv.request.joint_angles = postures[static_cast<size_t>(i % kPostures)];
      if (!client.call(srv) || !srv.response.success) return fail("warm-up call failed: " + srv.response.message);
    }
    std::fprintf(stderr, "musashi_conversion_bench: %d calls to %s\n", calls, service.c_str());
    const auto t0 = Clock::now();
    for (int i = 0; i < calls; ++i) {
      srv.request.joint_angles = postures[static_cast<size_t>(i % kPostures)];
      if (!client.call(srv)) return fail("call " + std::to_string(i) + " failed (the service went away?)");
      if (!srv.response.success || srv.response.muscle_lengths.size() != geometry.size()) {
        return fail("call " + std::to_string(i) + " refused: " + srv.response.message);
      }
    }
    const double ros_s = std::chrono::duration<double>(Clock::now() - t0).count();

    // in process: the same conversion the node makes, each call timed
    Eigen::VectorXd lengths;
    std::string why;
    std::vector<double> us(kInProcessCalls);
    for (int i = 0; i < kInProcessCalls; ++i) {
      const auto& q = postures[static_cast<size_t>(i % kPostures)];
      const auto a = Clock::now();
      const bool ok = mapping.convert(kJoints, q, lengths, why);
      us[static_cast<size_t>(i)] = std::chrono::duration<double, std::micro>(Clock::now() - a).count();
      if (!ok) return fail("in-process convert refused: " + why);
    }
    std::nth_element(us.begin(), us.begin() + kInProcessCalls / 2, us.end());
    const double median_us = us[kInProcessCalls / 2];

    std::printf(
        "{\"bench\": \"musashi_conversion\", \"ros_calls_per_s\": %.0f, \"in_process_us\": %.2f, \"calls\": %d, "
        "\"in_process_calls\": %d, \"muscles\": %zu, \"targets\": {\"ros_calls_per_s\": 2000, \"in_process_us\": "
        "20}}\n",
        calls / ros_s, median_us, calls, kInProcessCalls, geometry.size());
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  return 0;
}
