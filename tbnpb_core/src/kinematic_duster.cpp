#include "tbnpb_core/kinematic_duster.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "tbnpb_msgs/grasp_label.h"

namespace tbnpb {

std::string graspLabel(double l_tool, double phi_tool) { return tbnpb_msgs::graspLabel(l_tool, phi_tool); }

Dataset kinematicDusterDataset(const DusterArm& arm, const std::vector<double>& l_tools,
                               const std::vector<double>& phi_tools, int n_per_state, uint64_t seed, double fraction,
                               const std::vector<double>& centre, double spread, const std::vector<double>& psi_tools) {
  const size_t n = arm.joint_names.size();
  if (arm.lower.size() != n || arm.upper.size() != n || !arm.tip) {
    throw std::invalid_argument("the duster arm needs a range per joint and a tip function");
  }
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(arm.lower[i]) || !std::isfinite(arm.upper[i]) || !(arm.lower[i] <= arm.upper[i])) {
      throw std::invalid_argument("joint " + arm.joint_names[i] + " needs a finite sampling range");
    }
  }
  if (!centre.empty() && centre.size() != n) {
    throw std::invalid_argument("a centre posture needs " + std::to_string(n) + " values");
  }
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-0.5, 0.5);
  Dataset d;
  d.joint_names = arm.joint_names;
  d.frame_id = arm.frame_id;
  VectorD q(static_cast<Eigen::Index>(n));
  for (double l : l_tools) {
    for (double phi : phi_tools) {
      for (double psi : psi_tools) {
        const std::string label = tbnpb_msgs::graspLabel(l, phi, psi);
        for (int s = 0; s < n_per_state; ++s) {
          for (size_t i = 0; i < n; ++i) {
            const double mid = 0.5 * (arm.lower[i] + arm.upper[i]);
            const double range = arm.upper[i] - arm.lower[i];
            q[static_cast<Eigen::Index>(i)] =
                centre.empty() ? mid + fraction * range * unit(rng)
                               : std::min(arm.upper[i], std::max(arm.lower[i], centre[i] + 2 * spread * unit(rng)));
          }
          d.add(label, q, arm.tip(q, l, phi, psi));
        }
      }
    }
  }
  return d;
}

}  // namespace tbnpb
