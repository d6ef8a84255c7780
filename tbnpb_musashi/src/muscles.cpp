#include "tbnpb_musashi/muscles.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace tbnpb_musashi {

// Routes in the link frames of musashi_larm.urdf (zero posture: the arm hangs down; x forward,
// y to the left, z up). The shoulder's centre is base_link (0, 0.22, 0.25); the elbow 0.28 m
// below it; the forearm rotation 6 cm below the elbow. Moment arms come to 2-6 cm at the working
// posture (up to 10 cm for the chest and back muscles at the shoulder's extremes).
std::vector<MuscleRoute> musashiMuscleRoutes() {
  const std::string B = "base_link", S = "l_shoulder_r_link", U = "l_upper_arm_link", E = "l_elbow_link",
                    F = "l_forearm_link";
  auto p = [](const std::string& link, double x, double y, double z) { return MuscleAttachment{link, {x, y, z}}; };
  return {
      // shoulder pitch: forward (-) and back (+)
      {"deltoid_anterior", {p(B, 0.07, 0.22, 0.30), p(U, 0.045, 0.0, -0.10)}},
      {"deltoid_posterior", {p(B, -0.07, 0.22, 0.30), p(U, -0.045, 0.0, -0.10)}},
      // shoulder roll: out to the left (+) and in (-)
      {"deltoid_middle", {p(B, 0.0, 0.29, 0.31), p(U, 0.0, 0.045, -0.10)}},
      {"latissimus", {p(B, -0.02, 0.10, 0.05), p(U, 0.0, -0.04, -0.12)}},
      {"pectoralis", {p(B, 0.08, 0.08, 0.15), p(U, 0.03, -0.03, -0.10)}},
      // shoulder yaw: lateral insertion pulled from behind (+) and from the front (-)
      {"infraspinatus", {p(B, -0.10, 0.26, 0.22), p(U, 0.0, 0.045, -0.06)}},
      {"subscapularis", {p(B, 0.10, 0.26, 0.22), p(U, 0.0, 0.045, -0.06)}},
      // and two that turn the upper arm only (from the shoulder's roll module, horizontal)
      {"teres_minor", {p(S, 0.0, 0.06, -0.08), p(U, 0.045, 0.0, -0.08)}},
      {"teres_major", {p(S, 0.0, -0.06, -0.08), p(U, 0.045, 0.0, -0.08)}},
      // elbow flexion (-) and extension (+); biceps and the long triceps span the shoulder too
      {"biceps", {p(B, 0.05, 0.20, 0.28), p(U, 0.045, 0.0, -0.04), p(U, 0.045, 0.0, -0.22), p(E, 0.035, 0.0, -0.04)}},
      {"brachialis", {p(U, 0.035, 0.0, -0.14), p(E, 0.035, 0.0, -0.04)}},
      {"triceps_long",
       {p(B, -0.05, 0.22, 0.22), p(U, -0.045, 0.0, -0.08), p(U, -0.045, 0.0, -0.25), p(E, -0.03, 0.0, 0.02)}},
      {"triceps_lateral", {p(U, -0.04, 0.0, -0.12), p(U, -0.045, 0.0, -0.25), p(E, -0.03, 0.0, 0.02)}},
      // forearm rotation: (+) and (-)
      {"supinator", {p(E, 0.0, 0.045, -0.05), p(F, 0.04, 0.0, -0.03)}},
      {"pronator", {p(E, 0.0, -0.045, -0.05), p(F, 0.04, 0.0, -0.03)}},
  };
}

double MuscleParams::tension(double stretch, double stretch_rate) const {
  const double s = std::max(0.0, stretch);
  const double f = stiffness * s * s + (s > 0 ? damping * stretch_rate : 0.0);
  return std::min(max_tension, std::max(0.0, f));
}

MuscleGeometry::MuscleGeometry(const tbnpb_kinematics::TreeKinematics& kinematics,
                               const std::vector<MuscleRoute>& routes)
    : kin_(kinematics), routes_(routes) {
  std::set<std::string> seen;
  for (const MuscleRoute& r : routes_) {
    if (r.points.size() < 2) throw std::invalid_argument("muscle " + r.name + " needs an origin and an insertion");
    if (!seen.insert(r.name).second) throw std::invalid_argument("two muscles named " + r.name);
    std::vector<int> idx;
    for (const MuscleAttachment& a : r.points) {
      const int i = kin_.linkIndex(a.link);
      if (i < 0) throw std::invalid_argument("muscle " + r.name + ": unknown link " + a.link);
      idx.push_back(i);
    }
    link_index_.push_back(idx);
    names_.push_back(r.name);
  }
}

void MuscleGeometry::points(const std::vector<Eigen::Isometry3d>& poses,
                            std::vector<std::vector<Eigen::Vector3d>>& out) const {
  out.resize(routes_.size());
  for (size_t m = 0; m < routes_.size(); ++m) {
    out[m].resize(routes_[m].points.size());
    for (size_t k = 0; k < routes_[m].points.size(); ++k)
      out[m][k] = poses[link_index_[m][k]] * routes_[m].points[k].point;
  }
}

double MuscleGeometry::pathLength(const std::vector<Eigen::Vector3d>& pts) {
  double l = 0;
  for (size_t k = 1; k < pts.size(); ++k) l += (pts[k] - pts[k - 1]).norm();
  return l;
}

void MuscleGeometry::lengths(const Eigen::VectorXd& q, Eigen::VectorXd& out) const {
  kin_.forward(q, poses_);
  out.resize(static_cast<Eigen::Index>(routes_.size()));
  for (size_t m = 0; m < routes_.size(); ++m) {
    double l = 0;
    Eigen::Vector3d prev = poses_[link_index_[m][0]] * routes_[m].points[0].point;
    for (size_t k = 1; k < routes_[m].points.size(); ++k) {
      const Eigen::Vector3d x = poses_[link_index_[m][k]] * routes_[m].points[k].point;
      l += (x - prev).norm();
      prev = x;
    }
    out[static_cast<Eigen::Index>(m)] = l;
  }
}

Eigen::MatrixXd MuscleGeometry::momentArms(const Eigen::VectorXd& q) const {
  std::vector<tbnpb_kinematics::TreeKinematics::Axis> axes;
  kin_.forward(q, poses_, axes);
  const size_t nj = kin_.joints().size();
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(routes_.size()), static_cast<Eigen::Index>(nj));
  for (size_t m = 0; m < routes_.size(); ++m) {
    for (size_t k = 1; k < routes_[m].points.size(); ++k) {
      const int la = link_index_[m][k - 1], lb = link_index_[m][k];
      const Eigen::Vector3d a = poses_[la] * routes_[m].points[k - 1].point;
      const Eigen::Vector3d b = poses_[lb] * routes_[m].points[k].point;
      const Eigen::Vector3d u = (b - a).normalized();
      // dL/dq_j = u . (db/dq_j - da/dq_j), a point on a link that joint j moves turning as
      // axis x (point - origin).
      for (size_t j = 0; j < nj; ++j) {
        const auto& ax = axes[j];
        Eigen::Vector3d d = Eigen::Vector3d::Zero();
        if (kin_.moves(static_cast<int>(j), lb)) d += ax.direction.cross(b - ax.origin);
        if (kin_.moves(static_cast<int>(j), la)) d -= ax.direction.cross(a - ax.origin);
        r(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(j)) -= u.dot(d);
      }
    }
  }
  return r;
}

JointMuscleMapping::JointMuscleMapping(const MuscleGeometry& geometry, double margin)
    : geometry_(geometry), margin_(margin) {
  if (!(margin >= 0 && std::isfinite(margin))) throw std::invalid_argument("the pre-tension margin must be >= 0");
  q_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(geometry_.kinematics().joints().size()));
}

bool JointMuscleMapping::convert(const std::vector<std::string>& joints, const std::vector<double>& angles,
                                 Eigen::VectorXd& lengths, std::string& why) const {
  if (joints.empty()) {
    why = "no joints given";
    return false;
  }
  if (joints.size() != angles.size()) {
    why = std::to_string(joints.size()) + " joint names but " + std::to_string(angles.size()) + " angles";
    return false;
  }
  const tbnpb_kinematics::TreeKinematics& kin = geometry_.kinematics();
  q_.setZero();
  std::vector<bool> given(kin.joints().size(), false);
  for (size_t i = 0; i < joints.size(); ++i) {
    const int j = kin.jointIndex(joints[i]);
    if (j < 0) {
      why = "unknown joint '" + joints[i] + "'";
      return false;
    }
    if (given[j]) {
      why = "joint '" + joints[i] + "' is named twice";
      return false;
    }
    given[j] = true;
    if (!std::isfinite(angles[i])) {
      why = "the angle of " + joints[i] + " is NaN or Inf";
      return false;
    }
    const tbnpb_kinematics::TreeKinematics::Joint& jl = kin.joints()[j];
    if (!jl.contains(angles[i])) {
      char b[200];
      std::snprintf(b, sizeof(b), "%s: %.4f rad is outside its limits [%.4f, %.4f] rad", joints[i].c_str(), angles[i],
                    jl.lower, jl.upper);
      why = b;
      return false;
    }
    q_[j] = angles[i];
  }
  convert(q_, lengths);
  return true;
}

void JointMuscleMapping::convert(const Eigen::VectorXd& q, Eigen::VectorXd& lengths) const {
  geometry_.lengths(q, lengths);
  lengths.array() -= margin_;
}

}  // namespace tbnpb_musashi
