#include "tbnpb_control/tip_solver.h"

namespace tbnpb_control {

TipPlan TbnpbSolver::solve(const VectorD& u_cur, const VectorD& p, const Eigen::Vector3d& x_ref,
                           const OptimizerConfig& config, const IterationCallback& report) const {
  TipPlan plan;
  plan.r = ToolTipOptimizer(*model_).solve(u_cur, p, x_ref, config, report);
  plan.stopped = stopReasonName(plan.r.stop_reason);
  plan.path = tipPath(*model_, p, u_cur, plan.r.u - u_cur, segments_);
  return plan;
}

TipPlan GeometricSolver::solve(const VectorD& u_cur, const VectorD&, const Eigen::Vector3d& x_ref,
                               const OptimizerConfig&, const IterationCallback&) const {
  const IkResult ik = model_.solve(u_cur, x_ref, tool_);
  TipPlan plan;
  plan.r.u = ik.u;
  plan.r.tip = ik.tip;
  plan.r.tip_error = ik.tip_error;
  plan.r.loss = ik.tip_error;
  plan.r.iterations = ik.iterations;
  plan.stopped = "geometric IK";
  plan.path.resize(3, segments_ + 1);
  for (int i = 0; i <= segments_; ++i) {
    plan.path.col(i) = model_.tip(u_cur + (static_cast<double>(i) / segments_) * (plan.r.u - u_cur), tool_);
  }
  return plan;
}

std::string planOutside(const Workspace& workspace, const TipPlan& plan) {
  std::string why = workspace.violation(plan.r.tip, "the planned tip");
  for (Eigen::Index i = 1; why.empty() && i < plan.path.cols(); ++i) {
    why = workspace.violation(plan.path.col(i), "the planned tip's path");
  }
  return why;
}

}  // namespace tbnpb_control
