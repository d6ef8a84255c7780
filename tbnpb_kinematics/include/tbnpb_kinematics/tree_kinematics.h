// Forward kinematics of a URDF's whole link tree through KDL (kdl_parser, orocos_kdl), with the
// joints' limits from urdfdom (the hard <limit>, the <safety_controller>'s soft limits, the
// velocity limit): every link's pose, and every joint's axis and origin, in the root frame. No ROS. The PR2's
// RobotModel, the MusashiLarm's simulator, its muscle-length conversion and tests share it.
//
// Eigen across the library boundary: this library is built with Eigen's default allocator, while
// tbnpb_learning's users build with EIGEN_MALLOC_ALREADY_ALIGNED=0 (tbnpb_learning-extras.cmake).
// Nothing here hands a dynamic Eigen object to the caller to free, or frees one of the caller's:
// joint vectors come in as const references, poses go out as fixed-size types.
#pragma once

#include <Eigen/Geometry>
#include <kdl/segment.hpp>
#include <string>
#include <vector>

namespace tbnpb_kinematics {

class TreeKinematics {
 public:
  struct Joint {
    std::string name, child_link;
    enum Type { kRevolute, kContinuous, kPrismatic } type = kRevolute;
    double lower = 0, upper = 0;  // [rad] or [m]; +-inf for continuous joints
    // The <safety_controller>'s soft_lower_limit / soft_upper_limit, where a real robot's safety
    // controller stops the joint, within the hard limits; the hard limits where the URDF gives no
    // soft ones (no <safety_controller>, a continuous joint, or soft limits that do not form a
    // non-empty range, such as urdfdom's 0 / 0 for absent attributes).
    double soft_lower = 0, soft_upper = 0;
    bool has_soft_limits = false;
    double velocity = 0;  // <limit velocity> [rad/s] or [m/s]; 0 when the URDF gives none
    bool contains(double q) const { return q >= lower && q <= upper; }
    bool continuous() const { return type == kContinuous; }
  };
  // The axis of a joint and a point on it, in the root frame.
  struct Axis {
    Eigen::Vector3d origin = Eigen::Vector3d::Zero(), direction = Eigen::Vector3d::UnitZ();
  };

  // Parses URDF XML; throws std::runtime_error with the reason (bad XML, a floating or planar
  // joint: only revolute, continuous, prismatic and fixed are supported).
  explicit TreeKinematics(const std::string& urdf_xml);

  const std::string& rootLink() const { return links_.front().name; }
  // Movable joints, parents before children; q vectors are indexed like this.
  const std::vector<Joint>& joints() const { return joints_; }
  int jointIndex(const std::string& name) const;  // -1 if unknown or fixed
  const std::vector<std::string>& linkNames() const { return link_names_; }
  int linkIndex(const std::string& name) const;                    // -1 if unknown
  int parentIndex(int link) const { return links_[link].parent; }  // -1 for the root
  // Whether joint j lies between the root and link l (so that it moves the link).
  bool moves(int joint, int link) const { return links_[link].ancestors[joint]; }

  // Pose of every link (indexed like linkNames()) in the root frame at q (size joints()).
  // Throws std::invalid_argument for a wrong size.
  void forward(const Eigen::VectorXd& q, std::vector<Eigen::Isometry3d>& poses) const;
  // The same, with every movable joint's axis in the root frame.
  void forward(const Eigen::VectorXd& q, std::vector<Eigen::Isometry3d>& poses, std::vector<Axis>& axes) const;
  Eigen::Isometry3d linkPose(const std::string& link, const Eigen::VectorXd& q) const;

 private:
  struct Link {
    std::string name;
    int parent = -1;              // index in links_, -1 for the root
    int joint = -1;               // index in joints_ of the joint to its parent, -1 if fixed
    KDL::Segment segment;         // from the parent's frame to this link's frame
    std::vector<bool> ancestors;  // per movable joint
  };
  std::vector<Link> links_;  // parents before children
  std::vector<std::string> link_names_;
  std::vector<Joint> joints_;
};

// KDL's frame as an Eigen isometry.
Eigen::Isometry3d toEigen(const KDL::Frame& f);

// The contents of a file (a URDF); throws std::runtime_error if it cannot be read.
std::string readFile(const std::string& path);

}  // namespace tbnpb_kinematics
