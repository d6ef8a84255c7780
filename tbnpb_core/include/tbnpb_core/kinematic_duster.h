// The method's geometric simulator as a dataset: an arm holding a rigid duster, sampled over
// postures and grasps. The arm is given as its joints, sampling ranges and tip function: from
// the URDF in production (tbnpb_learning/urdf_duster_arm.h: the stack's KDL kinematics and
// rigid tool, any robot; make_kinematic_dataset), the analytic PR2 in tests and benchmarks
// (tbnpb_core_test/pr2_duster_arm.h). Eigen and the STL only.
#pragma once

#include <functional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "tbnpb_core/dataset.h"

namespace tbnpb {

struct DusterArm {
  std::vector<std::string> joint_names;  // the joints of u
  std::vector<double> lower, upper;      // [rad] the range each joint is sampled in (finite)
  std::string frame_id = "base_link";    // the frame of the tips
  // The tip of a rigid duster held at (l_tool [m], phi_tool [rad], psi_tool [rad]) at posture q,
  // in frame_id [m].
  std::function<Eigen::Vector3d(const Eigen::Ref<const VectorD>& q, double l_tool, double phi_tool, double psi_tool)>
      tip;
};

// "l500_phi30" for (0.5 m, 30 deg).
std::string graspLabel(double l_tool, double phi_tool);

// Samples joint angles uniformly within `fraction` of each joint's range around its centre
// and records the duster tip for each grasp of the grid l_tools x phi_tools x psi_tools (in that
// nesting, labelled as tbnpb_msgs/grasp_label.h says), n_per_state samples each.
// With a `centre` posture (one value per joint), the joints are sampled within +-spread [rad]
// of it instead (clamped to the ranges). Throws std::invalid_argument for an inconsistent arm
// or centre.
Dataset kinematicDusterDataset(const DusterArm& arm, const std::vector<double>& l_tools,
                               const std::vector<double>& phi_tools, int n_per_state, uint64_t seed,
                               double fraction = 1.0, const std::vector<double>& centre = {}, double spread = 0.3,
                               const std::vector<double>& psi_tools = {0.0});

}  // namespace tbnpb
