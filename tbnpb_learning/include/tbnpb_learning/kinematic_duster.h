// An analytic PR2 right arm holding a rigid duster: the method's "geometric simulator".
// Used to generate data for tests and benchmarks without the physical simulator, and as an
// independent reference of what the network should learn.
//
// Stick direction in r_gripper_tool_frame: R_y(phi_tool) * x (phi rotates the stick about the
// finger-closing axis y, positive downwards); stick end = tool frame + l_tool * direction;
// tip = stick end - 0.1 m along the base z (the cloth hangs under gravity).
#pragma once

#include <array>
#include <random>
#include <string>

#include <Eigen/Geometry>

#include "tbnpb_learning/dataset.h"

namespace tbnpb {

struct Pr2ArmGeometry {
  // PR2 facts (pr2_description).
  static constexpr double kTorsoX = -0.05, kTorsoZ = 0.739675, kBaseZ = 0.051;
  static constexpr double kShoulderY = -0.188, kUpperArm = 0.1, kForearm = 0.4, kWrist = 0.321, kTool = 0.18;
  static constexpr double kClothHang = 0.1;  // [m] the method's rule
  static const std::array<const char*, 7> kJointNames;
  static const std::array<double, 7> kLower, kUpper;  // continuous joints: -pi .. pi

  double torso_lift = 0.3;  // [m] torso_lift_joint

  // r_gripper_tool_frame in base_link for the 7 arm joints.
  Eigen::Isometry3d toolFrame(const Eigen::Ref<const VectorD>& q) const;
  // Tip of a rigid duster held at (l_tool [m], phi_tool [rad]) in base_link [m].
  Eigen::Vector3d dusterTip(const Eigen::Ref<const VectorD>& q, double l_tool, double phi_tool) const;
};

// "l500_phi30" for (0.5 m, 30 deg).
std::string graspLabel(double l_tool, double phi_tool);

// Samples joint angles uniformly within `fraction` of each joint's range around its centre
// and records the duster tip for each grasp of the grid, n_per_state samples each.
// With a `centre` posture (7 values), the joints are sampled within +-spread [rad] of it instead
// (clamped to the limits).
Dataset kinematicDusterDataset(const Pr2ArmGeometry& arm, const std::vector<double>& l_tools,
                               const std::vector<double>& phi_tools, int n_per_state, uint64_t seed,
                               double fraction = 1.0, const std::vector<double>& centre = {}, double spread = 0.3);

}  // namespace tbnpb
