#include "tbnpb_control/geometric_model.h"

#include <urdf_parser/urdf_parser.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tbnpb_control {

GeometricModel::GeometricModel(const std::string& urdf_xml, const std::string& base_frame, const std::string& tip_frame,
                               const std::vector<std::string>& joints) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf_xml);
  if (!model) throw std::runtime_error("the robot description is not a valid URDF");
  if (!model->getLink(base_frame)) throw std::runtime_error("the URDF has no link " + base_frame);
  if (!model->getLink(tip_frame)) throw std::runtime_error("the URDF has no link " + tip_frame);
  // Walk from the tip up to the base, then reverse.
  std::vector<urdf::JointConstSharedPtr> up;
  for (urdf::LinkConstSharedPtr l = model->getLink(tip_frame); l->name != base_frame; l = l->getParent()) {
    if (!l->parent_joint || !l->getParent()) throw std::runtime_error(base_frame + " is not above " + tip_frame);
    up.push_back(l->parent_joint);
  }
  std::reverse(up.begin(), up.end());
  lower_ = VectorD::Constant(static_cast<Eigen::Index>(joints.size()), -INFINITY);
  upper_ = VectorD::Constant(static_cast<Eigen::Index>(joints.size()), INFINITY);
  std::vector<bool> found(joints.size(), false);
  for (const auto& j : up) {
    Link link;
    const auto& o = j->parent_to_joint_origin_transform;
    link.origin = Eigen::Isometry3d::Identity();
    link.origin.translation() << o.position.x, o.position.y, o.position.z;
    link.origin.linear() =
        Eigen::Quaterniond(o.rotation.w, o.rotation.x, o.rotation.y, o.rotation.z).toRotationMatrix();
    link.axis << j->axis.x, j->axis.y, j->axis.z;
    link.type = j->type == urdf::Joint::FIXED ? 0 : (j->type == urdf::Joint::PRISMATIC ? 2 : 1);
    link.index = -1;
    const auto it = std::find(joints.begin(), joints.end(), j->name);
    if (it != joints.end()) {
      link.index = static_cast<int>(it - joints.begin());
      found[static_cast<size_t>(link.index)] = true;
      if (j->type != urdf::Joint::CONTINUOUS && j->limits) {
        lower_[link.index] = j->limits->lower;
        upper_[link.index] = j->limits->upper;
      }
    }
    link.name = j->name;
    chain_.push_back(link);
  }
  for (size_t i = 0; i < joints.size(); ++i) {
    if (!found[i])
      throw std::runtime_error("joint " + joints[i] + " is not on the chain " + base_frame + " -> " + tip_frame);
    joint_index_.push_back(static_cast<int>(i));
  }
}

bool GeometricModel::setHeldJoint(const std::string& name, double position) {
  for (Link& l : chain_) {
    if (l.name == name && l.index < 0 && l.type != 0) {
      l.held = position;
      return true;
    }
  }
  return false;
}

std::vector<std::string> GeometricModel::heldJoints() const {
  std::vector<std::string> out;
  for (const Link& l : chain_) {
    if (l.index < 0 && l.type != 0) out.push_back(l.name);
  }
  return out;
}

Eigen::Isometry3d GeometricModel::toolFrame(const VectorD& u) const {
  if (u.size() != dimU()) throw std::invalid_argument("u has the wrong size");
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (const Link& l : chain_) {
    t = t * l.origin;
    const double q = l.index >= 0 ? u[l.index] : l.held;
    if (l.type == 1) t.rotate(Eigen::AngleAxisd(q, l.axis));
    if (l.type == 2) t.translate(q * l.axis);
  }
  return t;
}

Eigen::Vector3d GeometricModel::tip(const VectorD& u, const RigidTool& tool) const {
  const Eigen::Vector3d d = Eigen::AngleAxisd(tool.psi_tool, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(tool.phi_tool, Eigen::Vector3d::UnitY()) * Eigen::Vector3d::UnitX();
  Eigen::Vector3d x = toolFrame(u) * (tool.l_tool * d);
  x.z() -= tool.hang;
  return x;
}

IkResult GeometricModel::solve(const VectorD& u0, const Eigen::Vector3d& target, const RigidTool& tool, int iterations,
                               double damping, double tolerance) const {
  if (u0.size() != dimU() || !u0.allFinite() || !target.allFinite()) {
    throw std::invalid_argument("IK needs a finite start command of the model's size and a finite target");
  }
  IkResult r;
  r.u = u0.cwiseMax(lower_).cwiseMin(upper_);
  r.tip = tip(r.u, tool);
  const double h = 1e-6;
  for (r.iterations = 0; r.iterations < iterations; ++r.iterations) {
    const Eigen::Vector3d e = target - r.tip;
    if (e.norm() < tolerance) break;
    Eigen::Matrix<double, 3, Eigen::Dynamic> J(3, dimU());
    for (int i = 0; i < dimU(); ++i) {
      VectorD up = r.u;
      up[i] += h;
      J.col(i) = (tip(up, tool) - r.tip) / h;
    }
    // damped least squares: du = J^T (J J^T + lambda^2 I)^-1 e, clamped to 0.2 rad per step
    const Eigen::Matrix3d A = J * J.transpose() + damping * damping * Eigen::Matrix3d::Identity();
    VectorD du = J.transpose() * A.ldlt().solve(e);
    const double m = du.cwiseAbs().maxCoeff();
    if (m > 0.2) du *= 0.2 / m;
    r.u = (r.u + du).cwiseMax(lower_).cwiseMin(upper_);
    r.tip = tip(r.u, tool);
  }
  r.tip_error = (target - r.tip).norm();
  return r;
}

}  // namespace tbnpb_control
