#include "tbnpb_control/geometric_model.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tbnpb_control {

GeometricModel::GeometricModel(const std::string& urdf_xml, const std::string& base_frame, const std::string& tip_frame,
                               const std::vector<std::string>& joints)
    : chain_(urdf_xml, base_frame, tip_frame, joints) {
  lower_ = Eigen::Map<const VectorD>(chain_.lower().data(), dimU());
  upper_ = Eigen::Map<const VectorD>(chain_.upper().data(), dimU());
}

void GeometricModel::setLimits(const VectorD& lower, const VectorD& upper) {
  if (lower.size() != dimU() || upper.size() != dimU() || !(lower.array() <= upper.array()).all()) {
    throw std::invalid_argument("the IK's limits need dim(u) values each, lower <= upper");
  }
  lower_ = lower;
  upper_ = upper;
}

Eigen::Isometry3d GeometricModel::toolFrame(const VectorD& u) const {
  if (u.size() != dimU()) throw std::invalid_argument("u has the wrong size");
  return chain_.pose(u);
}

Eigen::Vector3d GeometricModel::tip(const VectorD& u, const RigidTool& tool) const {
  return tbnpb_kinematics::rigidToolTip(toolFrame(u), tool);
}

IkResult GeometricModel::solve(const VectorD& u0, const Eigen::Vector3d& target, const RigidTool& tool, int iterations,
                               double damping, double tolerance) const {
  if (u0.size() != dimU() || !u0.allFinite() || !target.allFinite()) {
    throw std::invalid_argument("IK needs a finite start command of the model's size and a finite target");
  }
  IkResult r;
  r.u = u0.cwiseMax(lower_).cwiseMin(upper_);
  r.tip = tip(r.u, tool);
  Eigen::Matrix<double, 3, Eigen::Dynamic> J(3, dimU());
  for (r.iterations = 0; r.iterations < iterations; ++r.iterations) {
    const Eigen::Vector3d e = target - r.tip;
    if (e.norm() < tolerance) break;
    tbnpb_kinematics::rigidToolTip(chain_, r.u, tool, &J);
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
