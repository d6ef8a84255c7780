#include "tbnpb_control/optimizer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <omp.h>
#include <Eigen/Cholesky>

namespace tbnpb_control {
namespace {

// The constraint term and its gradient for one command.
double constraintTerm(const VectorD& u, const VectorD& u_cur, const OptimizerConfig& c, VectorD* grad) {
  VectorD diff;
  switch (c.constraint) {
    case Constraint::kNone:
      if (grad) grad->setZero(u.size());
      return 0.0;
    case Constraint::kNearCurrent:
      diff = u - u_cur;
      break;
    case Constraint::kNearReference:
      diff = u - c.reference;
      break;
    case Constraint::kFixedJoints: {
      const VectorD w = c.joint_weights.size() ? c.joint_weights : VectorD::Ones(u.size());
      diff = w.cwiseProduct(u - u_cur);
      const double n = diff.norm();
      if (grad) *grad = n > 1e-12 ? VectorD(w.cwiseProduct(diff) / n) : VectorD::Zero(u.size());
      return n;
    }
  }
  const double n = diff.norm();
  if (grad) *grad = n > 1e-12 ? VectorD(diff / n) : VectorD::Zero(u.size());
  return n;
}

}  // namespace

std::string constraintName(Constraint c) {
  switch (c) {
    case Constraint::kNone:
      return "none";
    case Constraint::kNearCurrent:
      return "near_current";
    case Constraint::kNearReference:
      return "near_reference";
    case Constraint::kFixedJoints:
      return "fixed_joints";
  }
  return "none";
}

std::string stopReasonName(StopReason r) {
  switch (r) {
    case StopReason::kIterations:
      return "iterations";
    case StopReason::kTolerance:
      return "tolerance";
    case StopReason::kNoDescent:
      return "no descent";
    case StopReason::kPreempted:
      return "preempted";
  }
  return "iterations";
}

std::string directionName(Direction d) { return d == Direction::kGaussNewton ? "gauss_newton" : "gradient"; }

Direction directionFromName(const std::string& name) {
  if (name.empty() || name == "gradient") return Direction::kGradient;
  if (name == "gauss_newton") return Direction::kGaussNewton;
  throw std::invalid_argument("unknown direction '" + name + "' (known: gradient, gauss_newton)");
}

Constraint constraintFromName(const std::string& name) {
  if (name.empty() || name == "none") return Constraint::kNone;
  if (name == "near_current") return Constraint::kNearCurrent;
  if (name == "near_reference") return Constraint::kNearReference;
  if (name == "fixed_joints") return Constraint::kFixedJoints;
  throw std::invalid_argument("unknown constraint '" + name +
                              "' (known: none, near_current, near_reference, fixed_joints)");
}

std::string OptimizerConfig::validate(int dim_u) const {
  if (iterations < 1 || iterations > 10000) return "iterations must be within 1..10000";
  if (line_search < 2 || line_search > 10000) return "the line search needs 2..10000 candidates";
  if (!(gamma_max > 0) || !std::isfinite(gamma_max)) return "gamma_max must be > 0";
  if (!(alpha >= 0) || !std::isfinite(alpha)) return "alpha must be >= 0";
  if (!(tolerance >= 0)) return "tolerance must be >= 0";
  if (!(damping > 0) || !std::isfinite(damping)) return "damping must be > 0";
  if (!(gn_gamma_max > 0) || !std::isfinite(gn_gamma_max)) return "gn_gamma_max must be > 0";
  if (constraint == Constraint::kNearReference && (reference.size() != dim_u || !reference.allFinite())) {
    return "near_reference needs a reference command of " + std::to_string(dim_u) + " finite values";
  }
  if (constraint == Constraint::kFixedJoints && joint_weights.size() != 0 &&
      (joint_weights.size() != dim_u || !joint_weights.allFinite() || (joint_weights.array() < 0).any())) {
    return "joint_weights needs " + std::to_string(dim_u) + " values >= 0";
  }
  if (lower.size() != upper.size() || (lower.size() != 0 && lower.size() != dim_u)) {
    return "joint limits need " + std::to_string(dim_u) + " lower and upper values";
  }
  if (lower.size() && ((lower.array() > upper.array()).any() || lower.hasNaN() || upper.hasNaN())) {
    return "a lower joint limit is above its upper limit";
  }
  return "";
}

VectorD ToolTipOptimizer::losses(const MatrixD& U, const VectorD& p, const Eigen::Vector3d& x_ref, const VectorD& u_cur,
                                 const OptimizerConfig& c) const {
  // The candidates are independent: two threads take half the columns each.
  const Eigen::Index n = U.cols();
  const int chunks = (n >= 8 && omp_get_max_threads() >= 2) ? 2 : 1;
  MatrixD X(3, n);
#pragma omp parallel for num_threads(chunks) schedule(static, 1)
  for (int c = 0; c < chunks; ++c) {
    const Eigen::Index begin = n * c / chunks, end = n * (c + 1) / chunks;
    X.middleCols(begin, end - begin) =
        model_.estimateBatch(U.middleCols(begin, end - begin), p.replicate(1, end - begin));
  }
  VectorD L = (X.colwise() - x_ref).colwise().norm().transpose();
  if (c.constraint != Constraint::kNone && c.alpha > 0) {
    for (Eigen::Index k = 0; k < U.cols(); ++k) L[k] += c.alpha * constraintTerm(U.col(k), u_cur, c, nullptr);
  }
  return L;
}

double ToolTipOptimizer::lossAndGradient(const VectorD& u, const VectorD& p, const Eigen::Vector3d& x_ref,
                                         const VectorD& u_cur, const OptimizerConfig& c, VectorD* grad,
                                         VectorD* tip) const {
  // d||x - x_ref|| / dx = (x - x_ref) / ||x - x_ref||, pulled back to u in one backward pass
  VectorD x;
  const VectorD g_tip = model_.gradientU(
      u, p,
      [&](const VectorD& xx) {
        const VectorD r = xx - x_ref;
        const double e = r.norm();
        return e > 1e-12 ? VectorD(r / e) : VectorD::Zero(3);
      },
      &x);
  const double e = (x - x_ref).norm();
  VectorD gc;
  const double lc = constraintTerm(u, u_cur, c, &gc);
  if (grad) *grad = g_tip + c.alpha * gc;
  if (tip) *tip = x;
  return e + c.alpha * lc;
}

OptimizerResult ToolTipOptimizer::solve(const VectorD& u_cur, const VectorD& p, const Eigen::Vector3d& x_ref,
                                        const OptimizerConfig& c, const IterationCallback& callback) const {
  const int n = model_.dimU();
  if (u_cur.size() != n || !u_cur.allFinite()) {
    throw std::invalid_argument("the current command needs " + std::to_string(n) + " finite values");
  }
  if (p.size() != model_.dimP() || !p.allFinite()) {
    throw std::invalid_argument("p needs " + std::to_string(model_.dimP()) + " finite values");
  }
  if (!x_ref.allFinite()) throw std::invalid_argument("the target contains NaN or Inf");
  const std::string why = c.validate(n);
  if (!why.empty()) throw std::invalid_argument("optimiser configuration: " + why);

  auto project = [&](VectorD u) {
    if (c.lower.size()) u = u.cwiseMax(c.lower).cwiseMin(c.upper);
    return u;
  };
  OptimizerResult res;
  res.u = project(u_cur);
  const bool gauss_newton = c.direction == Direction::kGaussNewton;
  // L, the tip and the search direction at res.u: -dL/du (the paper's) or the Gauss-Newton step
  VectorD tip, dir;
  auto evaluate = [&]() {
    if (!gauss_newton) {
      VectorD g;
      const double l = lossAndGradient(res.u, p, x_ref, u_cur, c, &g, &tip);
      dir = -g;
      return l;
    }
    MatrixD J;
    tip = model_.estimate(res.u, p, &J);
    VectorD gc;
    const double l = (tip - x_ref).norm() + c.alpha * constraintTerm(res.u, u_cur, c, &gc);
    const Eigen::Matrix3d JJt = J * J.transpose() + c.damping * c.damping * Eigen::Matrix3d::Identity();
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(JJt);
    dir = -J.transpose() * ldlt.solve(tip - x_ref);
    if (c.constraint != Constraint::kNone && c.alpha > 0) {
      const VectorD gc_task = J.transpose() * ldlt.solve(J * gc);  // the part of gc the task sees
      dir -= c.alpha * (gc - gc_task);
    }
    return l;
  };
  double loss = evaluate();
  res.loss_history.push_back(loss);
  res.stop_reason = StopReason::kIterations;
  MatrixD candidates(n, c.line_search);
  double range = gauss_newton ? c.gn_gamma_max : c.gamma_max;
  const double range_max = range;
  for (int it = 0; it < c.iterations; ++it) {
    if (c.tolerance > 0 && (tip - x_ref).norm() < c.tolerance) {
      res.stop_reason = StopReason::kTolerance;
      break;
    }
    for (int k = 0; k < c.line_search; ++k) {
      const double gamma = range * k / (c.line_search - 1);
      candidates.col(k) = project(res.u + gamma * dir);
    }
    VectorD L;
    if (c.batched) {
      L = losses(candidates, p, x_ref, u_cur, c);
    } else {
      L.resize(c.line_search);
      for (int k = 0; k < c.line_search; ++k) L[k] = losses(candidates.col(k), p, x_ref, u_cur, c)[0];
    }
    Eigen::Index best;
    L.minCoeff(&best);
    ++res.iterations;
    if (best == 0 && c.refine && range > 1e-6 * range_max) {
      // no step in the range helps: look closer
      range *= 0.25;
      res.loss_history.push_back(loss);
      if (callback && !callback({res.iterations, loss, (tip - x_ref).norm(), tip})) {
        res.stop_reason = StopReason::kPreempted;
        break;
      }
      continue;
    }
    if (best == 0) {
      // gamma = 0 is best: no step along -g lowers L; stay.
      res.loss_history.push_back(loss);
      res.stop_reason = StopReason::kNoDescent;
      if (callback) callback({res.iterations, loss, (tip - x_ref).norm(), tip});
      break;
    }
    if (c.refine) {
      if (best == 1) range *= 0.25;
      if (best == c.line_search - 1) range = std::min(range_max, 2 * range);
    }
    res.u = candidates.col(best);
    loss = evaluate();
    res.loss_history.push_back(loss);
    if (callback && !callback({res.iterations, loss, (tip - x_ref).norm(), tip})) {
      res.stop_reason = StopReason::kPreempted;
      break;
    }
  }
  res.tip = tip;
  res.loss = loss;
  res.tip_error = (tip - x_ref).norm();
  return res;
}

}  // namespace tbnpb_control
