// musashi_bridge's parameters in one place, read once (musashi_bridge_node.cpp) and checked
// here without ROS (tbnpb_musashi_lcm_test).
#pragma once

#include <string>
#include <vector>

namespace tbnpb_musashi {

struct BridgeOptions {
  // the commanded joints: the shoulder's three and the elbow's two (the wrist follows the tool)
  std::vector<std::string> joints = {"l_shoulder_p_joint", "l_shoulder_r_joint", "l_shoulder_y_joint",
                                     "l_elbow_p_joint", "l_elbow_y_joint"};
  std::string lcm_url = "udpm://239.255.76.67:7667?ttl=0";
  std::string command_channel = "MUSASHI_MUSCLE_COMMAND";
  std::string state_channel = "MUSASHI_MUSCLE_STATE";
  std::string conversion_service = "musashi_muscle_conversion/joint_to_muscle";
  double command_rate = 100.0;  // [Hz] of ROS time: the trajectory is sampled this often
  double resend_rate = 10.0;    // [Hz] of wall time: the last command again once a trajectory ended
  double stale_after = 0.5;     // [s] a muscle state older than this is an ERROR on /diagnostics

  // Empty when the options can run the bridge; otherwise what is wrong, naming the parameters.
  std::string validate() const;
};

}  // namespace tbnpb_musashi
