// The cost of the shared kinematics on the PR2 (median of 7 runs of 20000 calls, random postures):
// the arm chain's tool frame through KDL, the same with its 6x7 Jacobian, the whole tree's link
// poses (what the simulator needs every 1 ms step), and the hand-written analytic arm (the test
// oracle) for scale. Prints one JSON line.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

#include "tbnpb_kinematics/chain_kinematics.h"
#include "tbnpb_kinematics/tree_kinematics.h"
#include "tbnpb_kinematics_test/pr2_arm_oracle.h"

using Clock = std::chrono::steady_clock;

namespace {

template <class F>
double medianNs(int n, F&& f) {
  std::vector<double> runs;
  for (int r = 0; r < 7; ++r) {
    const auto a = Clock::now();
    for (int i = 0; i < n; ++i) f(i);
    runs.push_back(1e9 * std::chrono::duration<double>(Clock::now() - a).count() / n);
  }
  std::sort(runs.begin(), runs.end());
  return runs[runs.size() / 2];
}

}  // namespace

int main() {
  using tbnpb_kinematics_test::Pr2ArmGeometry;
  const std::string xml = tbnpb_kinematics::readFile(TBNPB_URDF_DIR "/pr2_arm.urdf");
  const std::vector<std::string> arm(Pr2ArmGeometry::kJointNames.begin(), Pr2ArmGeometry::kJointNames.end());
  tbnpb_kinematics::ChainKinematics chain(xml, "base_link", "r_gripper_tool_frame", arm);
  chain.setHeldJoint("torso_lift_joint", 0.3);
  const tbnpb_kinematics::TreeKinematics tree(xml);
  const Pr2ArmGeometry oracle;

  const int n = 20000;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<Eigen::VectorXd> q(256, Eigen::VectorXd(7)), qt(256);
  for (size_t i = 0; i < q.size(); ++i) {
    for (int k = 0; k < 7; ++k) q[i][k] = unit(rng);
    qt[i] = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(tree.joints().size()));
    for (int k = 0; k < 7; ++k) qt[i][tree.jointIndex(arm[k])] = q[i][k];
  }
  double sink = 0;
  const double chain_ns = medianNs(n, [&](int i) { sink += chain.pose(q[i & 255]).translation().x(); });
  Eigen::Matrix<double, 6, Eigen::Dynamic> jac(6, 7);
  const double jac_ns = medianNs(n, [&](int i) { sink += chain.pose(q[i & 255], jac).translation().x() + jac(0, 0); });
  std::vector<Eigen::Isometry3d> poses;
  const double tree_ns = medianNs(n, [&](int i) {
    tree.forward(qt[i & 255], poses);
    sink += poses.back().translation().x();
  });
  const double oracle_ns = medianNs(n, [&](int i) { sink += oracle.toolFrame(q[i & 255]).translation().x(); });
  std::printf(
      "{\"bench\": \"tbnpb_kinematics\", \"links\": %zu, \"chain_pose_ns\": %.0f, \"chain_pose_jacobian_ns\": %.0f, "
      "\"tree_all_links_ns\": %.0f, \"analytic_arm_ns\": %.0f, \"checksum\": %.3f}\n",
      tree.linkNames().size(), chain_ns, jac_ns, tree_ns, oracle_ns, sink);
  return 0;
}
