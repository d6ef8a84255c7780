#include "tbnpb_control/safety.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace tbnpb_control {
namespace {

std::string point(const Eigen::Vector3d& x) {
  char s[96];
  std::snprintf(s, sizeof(s), "(%.3f, %.3f, %.3f) m", x[0], x[1], x[2]);
  return s;
}

}  // namespace

Timing trajectoryTiming(const VectorD& delta, double tip_travel, const TimingLimits& limits) {
  if (!delta.allFinite() || !std::isfinite(tip_travel) || tip_travel < 0 || !std::isfinite(limits.min_duration) ||
      !std::isfinite(limits.tip_speed)) {
    throw std::invalid_argument("trajectory timing: a displacement, the tip's travel or a limit is not finite");
  }
  if (limits.joint_speed.size() != 0 && limits.joint_speed.size() != delta.size()) {
    throw std::invalid_argument("trajectory timing: " + std::to_string(limits.joint_speed.size()) +
                                " joint speed limits for " + std::to_string(delta.size()) + " joints");
  }
  Timing t;
  t.tip_travel = tip_travel;
  for (Eigen::Index j = 0; j < limits.joint_speed.size(); ++j) {
    const double v = limits.joint_speed[j];
    if (v > 0 && std::isfinite(v)) t.joint_duration = std::max(t.joint_duration, std::abs(delta[j]) / v);
  }
  if (limits.tip_speed > 0) t.tip_duration = tip_travel / limits.tip_speed;
  t.duration = std::max(0.0, limits.min_duration);
  if (t.joint_duration > t.duration) {
    t.duration = t.joint_duration;
    t.limited_by = "joint speed";
  }
  if (t.tip_duration > t.duration) {
    t.duration = t.tip_duration;
    t.limited_by = "tip speed";
  }
  return t;
}

MatrixD tipPath(const tbnpb::TbnpbModel& model, const VectorD& p, const VectorD& from, const VectorD& delta,
                int segments) {
  if (segments < 1) throw std::invalid_argument("tip path: at least one segment");
  if (from.size() != model.dimU() || delta.size() != model.dimU() || p.size() != model.dimP()) {
    throw std::invalid_argument("tip path: sizes do not match the model's dim(u) and dim(p)");
  }
  MatrixD U(from.size(), segments + 1), P(p.size(), segments + 1);
  for (int i = 0; i <= segments; ++i) {
    U.col(i) = from + (static_cast<double>(i) / segments) * delta;
    P.col(i) = p;
  }
  return model.estimateBatch(U, P);
}

double pathLength(const MatrixD& path) {
  double length = 0;
  for (Eigen::Index i = 1; i < path.cols(); ++i) length += (path.col(i) - path.col(i - 1)).norm();
  return length;
}

std::string Workspace::validate() const {
  if (!min.allFinite() || !max.allFinite() || !(min.array() < max.array()).all()) {
    return "the workspace box needs finite min < max on every axis (min " + point(min) + ", max " + point(max) + ")";
  }
  for (const KeepOut& k : keep_out) {
    if (!k.centre.allFinite() || !std::isfinite(k.radius) || k.radius < 0) {
      return "keep-out '" + k.name + "': its centre must be finite and its radius >= 0";
    }
  }
  return "";
}

std::string Workspace::violation(const Eigen::Vector3d& x, const std::string& what) const {
  if (!x.allFinite()) return what + " is not finite";
  if (!((x.array() >= min.array()).all() && (x.array() <= max.array()).all())) {
    return what + " " + point(x) + " is outside the workspace box " + point(min) + " .. " + point(max);
  }
  for (const KeepOut& k : keep_out) {
    const double d = (x - k.centre).norm();
    if (d < k.radius) {
      char s[160];
      std::snprintf(s, sizeof(s), " is inside the keep-out '%s' (%.3f m from its centre %s, radius %.3f m)",
                    k.name.c_str(), d, point(k.centre).c_str(), k.radius);
      return what + " " + point(x) + s;
    }
  }
  return "";
}

TrustRegion TrustRegion::fromModel(const tbnpb::TbnpbModel& model, double k, double margin) {
  if (!(k > 0) || !std::isfinite(k) || !(margin >= 0) || !std::isfinite(margin)) {
    throw std::invalid_argument("the trust region needs k > 0 and a margin >= 0 [rad], both finite");
  }
  const auto& n = model.normalization();
  const Eigen::Index du = model.dimU();
  if (n.input_mean.size() < du || n.input_std.size() < du) {
    throw std::invalid_argument("the model has no input normalisation for its dim(u) joints");
  }
  TrustRegion t;
  const VectorD half = (k * n.input_std.head(du).cwiseAbs()).array() + margin;
  t.lower = n.input_mean.head(du) - half;
  t.upper = n.input_mean.head(du) + half;
  return t;
}

std::string TrustRegion::violation(const VectorD& u, const std::vector<std::string>& joint_names) const {
  if (lower.size() == 0) return "";
  if (u.size() != lower.size())
    return "the command has " + std::to_string(u.size()) + " joints, the trust region " + std::to_string(lower.size());
  for (Eigen::Index j = 0; j < u.size(); ++j) {
    if (u[j] >= lower[j] && u[j] <= upper[j]) continue;
    const std::string name = static_cast<size_t>(j) < joint_names.size() ? joint_names[static_cast<size_t>(j)]
                                                                         : "joint " + std::to_string(j);
    char s[200];
    std::snprintf(s, sizeof(s), "%s at %.3f rad is %.3f rad outside the trust region [%.3f, %.3f] rad", name.c_str(),
                  u[j], u[j] < lower[j] ? lower[j] - u[j] : u[j] - upper[j], lower[j], upper[j]);
    return s;
  }
  return "";
}

FailureGuard::FailureGuard(int max) : max_(max) {
  if (max < 1) throw std::invalid_argument("the failures in a row allowed must be >= 1");
}

std::string inputFault(const InputState& in, const InputLimits& limits, bool needs_p) {
  char s[160];
  if (in.motors_halted) return "the motors are halted (run-stop)";
  if (limits.joint_state_timeout > 0) {
    if (in.joint_state_age < 0) return "no joint states yet";
    if (in.joint_state_age > limits.joint_state_timeout) {
      std::snprintf(s, sizeof(s), "stale joint states: the last is %.2f s old (~joint_state_timeout %.2f s)",
                    in.joint_state_age, limits.joint_state_timeout);
      return s;
    }
  }
  if (needs_p && limits.grasping_state_timeout > 0 && in.grasping_state_age > limits.grasping_state_timeout) {
    std::snprintf(s, sizeof(s), "stale grasping state: the last is %.2f s old (~grasping_state_timeout %.2f s)",
                  in.grasping_state_age, limits.grasping_state_timeout);
    return s;
  }
  return "";
}

}  // namespace tbnpb_control
