#include "tbnpb_kinematics/tree_kinematics.h"

#include "urdf_model.h"

#include <urdf_parser/urdf_parser.h>
#include <algorithm>
#include <fstream>
#include <kdl_parser/kdl_parser.hpp>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace tbnpb_kinematics {

Eigen::Isometry3d toEigen(const KDL::Frame& f) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) t.linear()(r, c) = f.M(r, c);
    t.translation()(r) = f.p(r);
  }
  return t;
}

urdf::ModelInterfaceSharedPtr parseUrdf(const std::string& urdf_xml, KDL::Tree& tree) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf_xml);
  if (!model) throw std::runtime_error("the robot description is not a valid URDF (urdfdom refused it)");
  for (const auto& [name, joint] : model->joints_) {
    if (joint->type != urdf::Joint::REVOLUTE && joint->type != urdf::Joint::CONTINUOUS &&
        joint->type != urdf::Joint::PRISMATIC && joint->type != urdf::Joint::FIXED) {
      throw std::runtime_error("joint " + name +
                               ": only revolute, continuous, prismatic and fixed joints are supported");
    }
  }
  if (!kdl_parser::treeFromUrdfModel(*model, tree)) throw std::runtime_error("kdl_parser cannot build a tree");
  return model;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TreeKinematics::TreeKinematics(const std::string& urdf_xml) {
  KDL::Tree tree;
  const urdf::ModelInterfaceSharedPtr model = parseUrdf(urdf_xml, tree);

  // Walk the tree from the root, parents before children.
  const KDL::SegmentMap::const_iterator root = tree.getRootSegment();
  std::vector<std::pair<KDL::SegmentMap::const_iterator, int>> stack = {{root, -1}};
  while (!stack.empty()) {
    const auto [it, parent] = stack.back();
    stack.pop_back();
    Link l;
    l.name = it->first;
    l.parent = parent;
    l.segment = GetTreeElementSegment(it->second);
    const KDL::Joint& kj = l.segment.getJoint();
    if (parent >= 0 && kj.getType() != KDL::Joint::None) {
      const urdf::JointConstSharedPtr uj = model->getJoint(kj.getName());
      if (!uj) throw std::runtime_error("no joint " + kj.getName() + " in the URDF");
      Joint j;
      j.name = uj->name;
      j.child_link = l.name;
      j.type = uj->type == urdf::Joint::CONTINUOUS  ? Joint::kContinuous
               : uj->type == urdf::Joint::PRISMATIC ? Joint::kPrismatic
                                                    : Joint::kRevolute;
      if (uj->type != urdf::Joint::CONTINUOUS && uj->limits) {
        j.lower = uj->limits->lower;
        j.upper = uj->limits->upper;
      } else {
        j.lower = -std::numeric_limits<double>::infinity();
        j.upper = std::numeric_limits<double>::infinity();
      }
      j.soft_lower = j.lower;
      j.soft_upper = j.upper;
      if (uj->type != urdf::Joint::CONTINUOUS && uj->safety) {
        // urdfdom reads an absent soft_*_limit as 0: only a range within the hard one counts
        const double lo = std::max(j.lower, uj->safety->soft_lower_limit);
        const double hi = std::min(j.upper, uj->safety->soft_upper_limit);
        if (lo < hi) {
          j.soft_lower = lo;
          j.soft_upper = hi;
          j.has_soft_limits = true;
        }
      }
      if (uj->limits && uj->limits->velocity > 0) j.velocity = uj->limits->velocity;
      l.joint = static_cast<int>(joints_.size());
      joints_.push_back(j);
    }
    const int index = static_cast<int>(links_.size());
    links_.push_back(l);
    const auto& children = GetTreeElementChildren(it->second);
    for (auto c = children.rbegin(); c != children.rend(); ++c) stack.push_back({*c, index});
  }
  for (Link& l : links_) {
    l.ancestors.assign(joints_.size(), false);
    if (l.parent >= 0) l.ancestors = links_[l.parent].ancestors;
    if (l.joint >= 0) l.ancestors[l.joint] = true;
    link_names_.push_back(l.name);
  }
}

int TreeKinematics::jointIndex(const std::string& name) const {
  for (size_t i = 0; i < joints_.size(); ++i)
    if (joints_[i].name == name) return static_cast<int>(i);
  return -1;
}

int TreeKinematics::linkIndex(const std::string& name) const {
  for (size_t i = 0; i < links_.size(); ++i)
    if (links_[i].name == name) return static_cast<int>(i);
  return -1;
}

void TreeKinematics::forward(const Eigen::VectorXd& q, std::vector<Eigen::Isometry3d>& poses) const {
  if (q.size() != static_cast<Eigen::Index>(joints_.size())) {
    throw std::invalid_argument("forward kinematics: " + std::to_string(q.size()) + " joint positions for " +
                                std::to_string(joints_.size()) + " joints");
  }
  thread_local std::vector<KDL::Frame> frames;  // scratch, per thread: forward() stays const and reentrant
  frames.resize(links_.size());
  poses.resize(links_.size());
  for (size_t i = 0; i < links_.size(); ++i) {
    const Link& l = links_[i];
    const double qi = l.joint >= 0 ? q[l.joint] : 0.0;
    frames[i] = l.parent >= 0 ? frames[l.parent] * l.segment.pose(qi) : l.segment.pose(0.0);
    poses[i] = toEigen(frames[i]);
  }
}

void TreeKinematics::forward(const Eigen::VectorXd& q, std::vector<Eigen::Isometry3d>& poses,
                             std::vector<Axis>& axes) const {
  forward(q, poses);
  axes.resize(joints_.size());
  for (const Link& l : links_) {
    if (l.joint < 0) continue;
    // KDL: a segment's joint is expressed in the parent's frame; its origin and axis do not
    // depend on the joint's own position.
    const KDL::Joint& kj = l.segment.getJoint();
    const Eigen::Isometry3d& parent = poses[l.parent];
    const KDL::Vector o = kj.JointOrigin(), a = kj.JointAxis();
    axes[l.joint].origin = parent * Eigen::Vector3d(o.x(), o.y(), o.z());
    axes[l.joint].direction = (parent.linear() * Eigen::Vector3d(a.x(), a.y(), a.z())).normalized();
  }
}

Eigen::Isometry3d TreeKinematics::linkPose(const std::string& link, const Eigen::VectorXd& q) const {
  const int i = linkIndex(link);
  if (i < 0) throw std::invalid_argument("unknown link " + link);
  std::vector<Eigen::Isometry3d> poses;
  forward(q, poses);
  return poses[i];
}

}  // namespace tbnpb_kinematics
