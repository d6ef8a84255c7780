#include "tbnpb_sim/robot_model.h"

#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>

namespace tbnpb_sim {
namespace {

Eigen::Isometry3d toIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() << p.position.x, p.position.y, p.position.z;
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).toRotationMatrix();
  return t;
}

}  // namespace

double JointInfo::clamp(double q) const { return limited() ? std::min(upper, std::max(lower, q)) : q; }

double JointInfo::clampSoft(double q) const { return limited() ? std::min(soft_upper, std::max(soft_lower, q)) : q; }

RobotModel::RobotModel(const std::string& urdf_xml)
    : kin_(std::make_shared<const tbnpb_kinematics::TreeKinematics>(urdf_xml)) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf_xml);
  if (!model) throw std::runtime_error("the robot description is not a valid URDF (urdfdom refused it)");
  if (!model->getRoot()) throw std::runtime_error("the URDF has no root link");
  root_ = model->getRoot()->name;
  // Breadth-first from the root, so parents come before children.
  std::vector<urdf::LinkConstSharedPtr> queue{model->getRoot()};
  for (size_t i = 0; i < queue.size(); ++i) {
    const urdf::LinkConstSharedPtr link = queue[i];
    auto& shapes = visuals_[link->name];
    for (const auto& v : link->visual_array) {
      if (!v || !v->geometry) continue;
      Shape s;
      s.origin = toIsometry(v->origin);
      if (v->material) s.color = Eigen::Vector3f(v->material->color.r, v->material->color.g, v->material->color.b);
      switch (v->geometry->type) {
        case urdf::Geometry::BOX: {
          const auto* b = static_cast<const urdf::Box*>(v->geometry.get());
          s.type = Shape::kBox;
          s.size << b->dim.x, b->dim.y, b->dim.z;
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto* c = static_cast<const urdf::Cylinder*>(v->geometry.get());
          s.type = Shape::kCylinder;
          s.size << c->radius, c->length, 0;
          break;
        }
        case urdf::Geometry::SPHERE: {
          const auto* c = static_cast<const urdf::Sphere*>(v->geometry.get());
          s.type = Shape::kSphere;
          s.size << c->radius, 0, 0;
          break;
        }
        default:
          continue;  // meshes are not rendered
      }
      shapes.push_back(s);
    }
    masses_[link->name] = link->inertial ? link->inertial->mass : 0.0;
    for (const auto& child : link->child_links) {
      const urdf::JointConstSharedPtr j = child->parent_joint;
      JointInfo info;
      info.name = j->name;
      info.parent_link = link->name;
      info.child_link = child->name;
      info.origin = toIsometry(j->parent_to_joint_origin_transform);
      info.axis << j->axis.x, j->axis.y, j->axis.z;
      if (info.axis.norm() > 0) info.axis.normalize();
      switch (j->type) {
        case urdf::Joint::REVOLUTE:
          info.type = JointInfo::kRevolute;
          break;
        case urdf::Joint::CONTINUOUS:
          info.type = JointInfo::kContinuous;
          break;
        case urdf::Joint::PRISMATIC:
          info.type = JointInfo::kPrismatic;
          break;
        case urdf::Joint::FIXED:
          info.type = JointInfo::kFixed;
          break;
        default:
          throw std::runtime_error("joint " + j->name + " has a type this simulator does not support");
      }
      if (j->limits) {
        info.lower = j->limits->lower;
        info.upper = j->limits->upper;
        info.velocity = j->limits->velocity;
        info.effort = j->limits->effort;
      }
      if (j->dynamics) info.damping = j->dynamics->damping;
      if (info.limited() && !(info.lower < info.upper)) {
        throw std::runtime_error("joint " + j->name + " has no usable limits (lower >= upper)");
      }
      info.soft_lower = info.lower;
      info.soft_upper = info.upper;
      if (j->safety && info.limited()) {
        info.soft_lower = std::max(info.lower, j->safety->soft_lower_limit);
        info.soft_upper = std::min(info.upper, j->safety->soft_upper_limit);
        if (!(info.soft_lower < info.soft_upper)) {
          throw std::runtime_error("joint " + j->name +
                                   " has soft limits that leave no range (soft_lower >= soft_upper)");
        }
      }
      joints_.push_back(info);
      queue.push_back(child);
    }
  }
}

RobotModel RobotModel::fromFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open URDF " + path);
  std::stringstream s;
  s << in.rdbuf();
  return RobotModel(s.str());
}

const JointInfo* RobotModel::joint(const std::string& name) const {
  for (const auto& j : joints_) {
    if (j.name == name) return &j;
  }
  return nullptr;
}

double RobotModel::mass(const std::string& link) const {
  const auto it = masses_.find(link);
  return it == masses_.end() ? 0.0 : it->second;
}

std::map<std::string, Eigen::Isometry3d> RobotModel::forwardKinematics(const std::map<std::string, double>& q) const {
  const auto& joints = kin_->joints();
  Eigen::VectorXd v = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(joints.size()));
  for (size_t i = 0; i < joints.size(); ++i) {
    const auto it = q.find(joints[i].name);
    if (it != q.end()) v[static_cast<Eigen::Index>(i)] = it->second;
  }
  thread_local std::vector<Eigen::Isometry3d> poses;
  kin_->forward(v, poses);
  std::map<std::string, Eigen::Isometry3d> out;
  const auto& names = kin_->linkNames();
  for (size_t i = 0; i < names.size(); ++i) out.emplace(names[i], poses[i]);
  return out;
}

Eigen::Isometry3d RobotModel::linkPose(const std::string& link, const std::map<std::string, double>& q) const {
  const auto poses = forwardKinematics(q);
  const auto it = poses.find(link);
  if (it == poses.end()) throw std::invalid_argument("unknown link " + link);
  return it->second;
}

}  // namespace tbnpb_sim
