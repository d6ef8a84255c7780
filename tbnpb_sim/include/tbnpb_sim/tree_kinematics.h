// Forward kinematics of a URDF's whole link tree through KDL (kdl_parser, orocos_kdl), with the
// joints' limits from urdfdom: every link's pose, and every joint's axis and origin, in the root
// frame. No ROS. The MusashiLarm's simulator, its muscle-length conversion and tests share it.
#pragma once

#include <Eigen/Geometry>
#include <kdl/tree.hpp>
#include <string>
#include <vector>

namespace tbnpb_sim {

class TreeKinematics {
 public:
  struct Joint {
    std::string name, child_link;
    double lower = 0, upper = 0;  // [rad]; +-inf for continuous joints
    bool contains(double q) const { return q >= lower && q <= upper; }
  };
  // The axis of a joint and a point on it, in the root frame.
  struct Axis {
    Eigen::Vector3d origin = Eigen::Vector3d::Zero(), direction = Eigen::Vector3d::UnitZ();
  };

  // Parses URDF XML; throws std::runtime_error with the reason (bad XML, a prismatic or
  // floating joint: only revolute, continuous and fixed are supported).
  explicit TreeKinematics(const std::string& urdf_xml);

  const std::string& rootLink() const { return links_.front().name; }
  // Movable joints, parents before children; q vectors are indexed like this.
  const std::vector<Joint>& joints() const { return joints_; }
  int jointIndex(const std::string& name) const;  // -1 if unknown or fixed
  const std::vector<std::string>& linkNames() const { return link_names_; }
  int linkIndex(const std::string& name) const;  // -1 if unknown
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

}  // namespace tbnpb_sim
