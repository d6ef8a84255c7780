// Test support, not installed: the PR2's right arm written out by hand (translations and
// elementary rotations, pr2_description's figures), holding a rigid duster. It is an oracle for
// the URDF-driven kinematics (tbnpb_kinematics_test checks that its constants are the URDF's and
// that KDL gives the same tips to 1e-9 m), and the arm of the tests and benchmarks that need an
// independent reference. Production code reads the URDF (tbnpb_kinematics::ChainKinematics).
// Header only, Eigen only: each test builds it with its own package's Eigen settings.
//
// Stick direction in r_gripper_tool_frame: R_y(phi_tool) * x (phi rotates the stick about the
// finger-closing axis y, positive downwards); stick end = tool frame + l_tool * direction;
// tip = stick end - 0.1 m along the base z (the cloth hangs under gravity).
#pragma once

#include <array>
#include <cmath>

#include <Eigen/Geometry>

namespace tbnpb_kinematics_test {

struct Pr2ArmGeometry {
  // PR2 facts (pr2_description).
  static constexpr double kTorsoX = -0.05, kTorsoZ = 0.739675, kBaseZ = 0.051;
  static constexpr double kShoulderY = -0.188, kUpperArm = 0.1, kForearm = 0.4, kWrist = 0.321, kTool = 0.18;
  static constexpr double kClothHang = 0.1;  // [m] the method's rule
  static constexpr std::array<const char*, 7> kJointNames = {
      "r_shoulder_pan_joint", "r_shoulder_lift_joint", "r_upper_arm_roll_joint", "r_elbow_flex_joint",
      "r_forearm_roll_joint", "r_wrist_flex_joint",    "r_wrist_roll_joint"};
  // continuous joints (forearm and wrist roll): -pi .. pi
  static constexpr std::array<double, 7> kLower = {-2.2854, -0.5236, -3.9, -2.3213, -M_PI, -2.18, -M_PI};
  static constexpr std::array<double, 7> kUpper = {0.7146, 1.3963, 0.8, 0.0, M_PI, 0.0, M_PI};

  double torso_lift = 0.3;  // [m] torso_lift_joint

  // r_gripper_tool_frame in base_link for the 7 arm joints.
  Eigen::Isometry3d toolFrame(const Eigen::Ref<const Eigen::VectorXd>& q) const {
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

  // Tip of a rigid duster held at (l_tool [m], phi_tool [rad], psi_tool [rad]) in base_link [m]:
  // the stick along R_z(psi) R_y(phi) x of the gripper frame.
  Eigen::Vector3d dusterTip(const Eigen::Ref<const Eigen::VectorXd>& q, double l_tool, double phi_tool,
                            double psi_tool = 0.0) const {
    const Eigen::Vector3d dir(std::cos(psi_tool) * std::cos(phi_tool), std::sin(psi_tool) * std::cos(phi_tool),
                              -std::sin(phi_tool));
    Eigen::Vector3d tip = toolFrame(q) * (l_tool * dir);
    tip.z() -= kClothHang;
    return tip;
  }
};

}  // namespace tbnpb_kinematics_test
