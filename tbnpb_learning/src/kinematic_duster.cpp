#include "tbnpb_learning/kinematic_duster.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "tbnpb_msgs/grasp_label.h"

namespace tbnpb {

const std::array<const char*, 7> Pr2ArmGeometry::kJointNames = {
    "r_shoulder_pan_joint", "r_shoulder_lift_joint", "r_upper_arm_roll_joint", "r_elbow_flex_joint",
    "r_forearm_roll_joint", "r_wrist_flex_joint",    "r_wrist_roll_joint"};
const std::array<double, 7> Pr2ArmGeometry::kLower = {-2.2854, -0.5236, -3.9, -2.3213, -M_PI, -2.18, -M_PI};
const std::array<double, 7> Pr2ArmGeometry::kUpper = {0.7146, 1.3963, 0.8, 0.0, M_PI, 0.0, M_PI};

Eigen::Isometry3d Pr2ArmGeometry::toolFrame(const Eigen::Ref<const VectorD>& q) const {
  using Eigen::AngleAxisd;
  using Eigen::Translation3d;
  using Eigen::Vector3d;
  const Vector3d X = Vector3d::UnitX(), Y = Vector3d::UnitY(), Z = Vector3d::UnitZ();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T = T * Translation3d(kTorsoX, 0, kTorsoZ + torso_lift);        // base_link -> torso_lift_link
  T = T * Translation3d(0, kShoulderY, 0) * AngleAxisd(q[0], Z);  // shoulder pan
  T = T * Translation3d(kUpperArm, 0, 0) * AngleAxisd(q[1], Y);   // shoulder lift
  T = T * AngleAxisd(q[2], X);                                    // upper arm roll
  T = T * Translation3d(kForearm, 0, 0) * AngleAxisd(q[3], Y);    // elbow flex
  T = T * AngleAxisd(q[4], X);                                    // forearm roll
  T = T * Translation3d(kWrist, 0, 0) * AngleAxisd(q[5], Y);      // wrist flex
  T = T * AngleAxisd(q[6], X);                                    // wrist roll
  T = T * Translation3d(kTool, 0, 0);                             // r_gripper_tool_frame
  return T;
}

Eigen::Vector3d Pr2ArmGeometry::dusterTip(const Eigen::Ref<const VectorD>& q, double l_tool, double phi_tool) const {
  const Eigen::Isometry3d T = toolFrame(q);
  const Eigen::Vector3d dir(std::cos(phi_tool), 0.0, -std::sin(phi_tool));
  Eigen::Vector3d tip = T * (l_tool * dir);
  tip.z() -= kClothHang;
  return tip;
}

std::string graspLabel(double l_tool, double phi_tool) { return tbnpb_msgs::graspLabel(l_tool, phi_tool); }

Dataset kinematicDusterDataset(const Pr2ArmGeometry& arm, const std::vector<double>& l_tools,
                               const std::vector<double>& phi_tools, int n_per_state, uint64_t seed, double fraction,
                               const std::vector<double>& centre, double spread) {
  if (!centre.empty() && centre.size() != 7) throw std::invalid_argument("a centre posture needs 7 values");
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-0.5, 0.5);
  Dataset d;
  for (const char* j : Pr2ArmGeometry::kJointNames) d.joint_names.push_back(j);
  d.frame_id = "base_link";
  VectorD q(7);
  for (double l : l_tools) {
    for (double phi : phi_tools) {
      const std::string label = graspLabel(l, phi);
      for (int n = 0; n < n_per_state; ++n) {
        for (int i = 0; i < 7; ++i) {
          const double mid = 0.5 * (Pr2ArmGeometry::kLower[i] + Pr2ArmGeometry::kUpper[i]);
          const double range = Pr2ArmGeometry::kUpper[i] - Pr2ArmGeometry::kLower[i];
          q[i] = centre.empty() ? mid + fraction * range * unit(rng)
                                : std::min(Pr2ArmGeometry::kUpper[i],
                                           std::max(Pr2ArmGeometry::kLower[i], centre[i] + 2 * spread * unit(rng)));
        }
        d.add(label, q, arm.dusterTip(q, l, phi));
      }
    }
  }
  return d;
}

}  // namespace tbnpb
