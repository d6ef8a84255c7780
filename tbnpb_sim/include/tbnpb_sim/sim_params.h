// The simulators' configurations from their nodes' private parameters (pr2_sim, musashi_sim).
// A malformed entry throws std::runtime_error with why.
#pragma once

#include <ros/node_handle.h>

#include <string>

#include "tbnpb_sim/camera.h"
#include "tbnpb_sim/musashi_sim.h"
#include "tbnpb_sim/pr2_sim.h"

namespace tbnpb_sim {

struct Pr2SimConfig {
  SimParams sim;
  DusterParams duster;
  GraspState grasp;
  CameraParams camera;         // the Kinect's, before SimNode sizes and seeds it
  bool camera_thread = false;  // ~camera_thread (camera_thread.h)
};

// ~control_mode, ~dt, ~scene_objects, ~backlash, ~soft_limits, ~initial_positions (the torso at
// 0.3 m and the head tilted 0.5 rad unless given), ~joint_offsets, ~joint_noise (its stream seeded
// by `seed`); the real robot's profile beyond the offsets (tbnpb_sim/config/real_profile.yaml):
// ~pid_gains {joint: {p, i, i_clamp}}, ~counterbalance_residual {joint: N m},
// ~camera_mount_error {joint, xyz [m], rpy [rad]}; ~cloth_length, ~cloth_mass,
// ~stick_flexural_rigidity, ~stick_bend_damping, ~grasp_torque, ~grasp_force; the grasp
// (~tool_type, ~l_tool, ~phi_tool, ~psi_tool); ~depth_step_at_1m, ~camera_thread.
Pr2SimConfig readPr2SimConfig(const ros::NodeHandle& pnh, int seed);

struct MusashiSimConfig {
  MusashiParams sim;
  GraspState grasp;        // geometric
  std::string grasp_name;  // a free grasp instead, unless empty
};

// ~dt, ~scene_objects, ~free_grasp_seed, ~initial_positions (the working posture unless given),
// ~muscle_stiffness, ~muscle_margin, ~wrist_stiffness; the grasp (~l_tool, ~phi_tool, ~psi_tool,
// or ~grasp_name).
MusashiSimConfig readMusashiSimConfig(const ros::NodeHandle& pnh);

}  // namespace tbnpb_sim
