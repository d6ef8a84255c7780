// The robot from a URDF: movable joints with their limits, velocity, effort and damping, link
// masses and visual shapes (for the simulated camera), read with urdfdom; forward kinematics of
// every link through the stack's shared KDL kinematics (tbnpb_kinematics::TreeKinematics).
#pragma once

#include <Eigen/Geometry>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "tbnpb_kinematics/tree_kinematics.h"

namespace tbnpb_sim {

struct JointInfo {
  std::string name, parent_link, child_link;
  enum Type { kFixed, kRevolute, kContinuous, kPrismatic } type = kFixed;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // child joint frame in the parent link
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
  double lower = 0, upper = 0, velocity = 0, effort = 0, damping = 0;
  // The URDF's <safety_controller> soft limits (a real arm's safety controller stops the joint
  // there); the hard limits where the joint has none.
  double soft_lower = 0, soft_upper = 0;
  bool movable() const { return type != kFixed; }
  bool limited() const { return type == kRevolute || type == kPrismatic; }
  double clamp(double q) const;
  double clampSoft(double q) const;  // within the soft limits
};

struct Shape {
  enum Type { kBox, kCylinder, kSphere } type = kBox;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();            // box: x y z; cylinder: radius, length, -; sphere: radius
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // in the link frame
  Eigen::Vector3f color{0.5f, 0.5f, 0.5f};                   // rgb 0..1
};

class RobotModel {
 public:
  // Parses URDF XML; throws std::runtime_error with the reason.
  explicit RobotModel(const std::string& urdf_xml);
  static RobotModel fromFile(const std::string& path);

  const std::string& rootLink() const { return root_; }
  const std::vector<JointInfo>& joints() const { return joints_; }  // parents before children
  const JointInfo* joint(const std::string& name) const;
  bool hasLink(const std::string& name) const { return masses_.count(name) > 0; }
  const std::map<std::string, std::vector<Shape>>& visuals() const { return visuals_; }
  double mass(const std::string& link) const;

  // Pose of every link in the root frame for the given joint positions (missing joints at 0).
  std::map<std::string, Eigen::Isometry3d> forwardKinematics(const std::map<std::string, double>& q) const;
  // Pose of one link in the root frame.
  Eigen::Isometry3d linkPose(const std::string& link, const std::map<std::string, double>& q) const;
  const tbnpb_kinematics::TreeKinematics& kinematics() const { return *kin_; }

 private:
  std::shared_ptr<const tbnpb_kinematics::TreeKinematics> kin_;  // immutable: shared by copies
  std::string root_;
  std::vector<JointInfo> joints_;
  std::map<std::string, std::vector<Shape>> visuals_;
  std::map<std::string, double> masses_;
};

}  // namespace tbnpb_sim
