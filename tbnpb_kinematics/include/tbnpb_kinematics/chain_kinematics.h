// One chain of a URDF, base -> tip, through KDL (kdl_parser's tree, KDL::Chain, its recursive
// forward-kinematics and Jacobian solvers): the pose of the tip frame and its Jacobian in the
// base frame as functions of u, the chain's joints named in a chosen order. Movable joints on the
// chain that are not in u (the PR2's torso lift, the MusashiLarm's wrist) are held at a position
// set here (default 0). Joint limits are the URDF's. No ROS.
//
// The Eigen boundary rule of tree_kinematics.h holds: the KDL solvers and their scratch live
// behind a pointer and are made and freed inside the library.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

namespace tbnpb_kinematics {

class ChainKinematics {
 public:
  // `joints` names the chain's movable joints in the order of u (all of them must be on the
  // chain). Throws std::runtime_error with the reason (bad XML, an unknown frame, base not above
  // tip, a joint not on the chain).
  ChainKinematics(const std::string& urdf_xml, const std::string& base_frame, const std::string& tip_frame,
                  const std::vector<std::string>& joints);
  ChainKinematics(const ChainKinematics& other);
  ChainKinematics& operator=(const ChainKinematics& other);
  ChainKinematics(ChainKinematics&& other) noexcept;
  ChainKinematics& operator=(ChainKinematics&& other) noexcept;
  ~ChainKinematics();

  int dimU() const { return static_cast<int>(joint_names_.size()); }
  const std::vector<std::string>& jointNames() const { return joint_names_; }
  const std::string& baseFrame() const { return base_; }
  const std::string& tipFrame() const { return tip_; }
  // The URDF's limits of the joints of u [rad] or [m]; +-inf for continuous joints.
  const std::vector<double>& lower() const { return lower_; }
  const std::vector<double>& upper() const { return upper_; }

  // Movable joints on the chain and not in u, base first; holding one not among them returns false.
  const std::vector<std::string>& heldJoints() const { return held_names_; }
  // Every movable joint of the chain base_frame -> tip_frame, base first (throws as the constructor).
  static std::vector<std::string> movableJoints(const std::string& urdf_xml, const std::string& base_frame,
                                                const std::string& tip_frame) {
    return ChainKinematics(urdf_xml, base_frame, tip_frame, {}).heldJoints();
  }
  bool setHeldJoint(const std::string& name, double position);

  // The tip frame in the base frame at u (size dimU(); std::invalid_argument otherwise).
  Eigen::Isometry3d pose(const Eigen::Ref<const Eigen::VectorXd>& u) const;
  // The same, and the 6 x dimU() Jacobian of the tip frame's origin (rows 0-2: linear velocity,
  // 3-5: angular velocity, both in the base frame) into `jacobian`, which must be 6 x dimU().
  Eigen::Isometry3d pose(const Eigen::Ref<const Eigen::VectorXd>& u,
                         Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> jacobian) const;

 private:
  struct Solvers;
  void check(const Eigen::Ref<const Eigen::VectorXd>& u) const;

  std::string base_, tip_;
  std::vector<std::string> joint_names_, held_names_;
  std::vector<double> lower_, upper_;
  std::vector<int> u_of_chain_joint_;  // per movable chain joint: its index in u, or -1 (held)
  std::vector<double> held_;           // per movable chain joint: the position when held
  std::unique_ptr<Solvers> solvers_;
};

}  // namespace tbnpb_kinematics
