// The tool-tip controller's optimiser (the method's Tool-Tip Controller), without ROS:
// starting from the current command, repeat N iterations of
//   L(u) = ||h(u, p) - x_ref|| + alpha * L_const(u),  g = dL/du by backpropagation,
//   a line search over N candidates gamma in [0, gamma_max] (one batched forward pass),
//   u <- the best candidate proj(u - gamma g).
// Joint limits are enforced by projection: every candidate is clamped into the limits before
// it is evaluated, so no returned command is ever outside them.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "tbnpb_core/model.h"

namespace tbnpb_control {

using tbnpb::MatrixD;
using tbnpb::VectorD;

enum class Constraint { kNone, kNearCurrent, kNearReference, kFixedJoints };
// The search direction: the gradient of L (the paper's), or a Gauss-Newton step on the tip
// residual (damped least squares, the constraint's gradient in the task's null space).
enum class Direction { kGradient, kGaussNewton };
std::string directionName(Direction d);
Direction directionFromName(const std::string& name);  // "gradient" or "gauss_newton"; throws
std::string constraintName(Constraint c);
Constraint constraintFromName(const std::string& name);  // "" -> none; throws std::invalid_argument

// Why solve() stopped: every iteration done, within tolerance, no step along the direction lowered
// L, or the callback asked to stop (preemption).
enum class StopReason { kIterations, kTolerance, kNoDescent, kPreempted };
// "iterations", "tolerance", "no descent", "preempted": the text logs and messages carry.
std::string stopReasonName(StopReason r);

struct OptimizerConfig {
  int iterations = 10;     // N_control_epoch
  int line_search = 30;    // N_control_batch
  double gamma_max = 0.5;  // largest step
  double alpha = 0.0;      // weight of the constraint term [m/rad]
  Constraint constraint = Constraint::kNone;
  VectorD reference;       // u_ref for kNearReference
  VectorD joint_weights;   // per-joint weights for kFixedJoints (empty = all 1)
  VectorD lower, upper;    // joint limits (empty = unlimited); continuous joints: +-inf
  double tolerance = 0.0;  // stop early once ||h - x_ref|| is below this [m] (0 = never)
  // Beyond the paper: adapt the step range. The loss is a distance, whose gradient does not
  // shrink near the target, so 30 steps evenly in [0, 0.5] cannot resolve the last ~2 cm; with
  // refine, the range shrinks 4x whenever the smallest step wins and grows 2x (up to gamma_max)
  // whenever the largest does. Off by default (the paper's controller).
  bool refine = false;
  bool batched = true;  // evaluate the line search in one batch (false: one call each, for tests)
  // Beyond the paper: Direction::kGaussNewton steps along d = -J^T (J J^T + damping^2 I)^-1 r
  // (J = dx/du, r = h(u, p) - x_ref) minus the constraint's gradient (times alpha) projected into
  // J's null space; the line search runs over gamma in [0, gn_gamma_max] along d (1 = the full
  // step), on the same loss L as the paper's.
  Direction direction = Direction::kGradient;
  double damping = 0.01;  // [m] of damped least squares
  double gn_gamma_max = 1.0;

  std::string validate(int dim_u) const;  // empty when usable
};

struct IterationReport {
  int iteration = 0;  // 1-based
  double loss = 0;
  double tip_error = 0;  // ||h(u, p) - x_ref|| [m]
  VectorD tip;
};

struct OptimizerResult {
  VectorD u;    // the optimised command
  VectorD tip;  // h(u, p)
  double loss = 0;
  double tip_error = 0;              // [m]
  std::vector<double> loss_history;  // loss before the first iteration, then after each
  int iterations = 0;
  StopReason stop_reason = StopReason::kIterations;
};

// Return false to stop (preemption); called after every iteration.
using IterationCallback = std::function<bool(const IterationReport&)>;

class ToolTipOptimizer {
 public:
  explicit ToolTipOptimizer(const tbnpb::TbnpbModel& model) : model_(model) {}

  // Throws std::invalid_argument on wrong sizes, NaN or a bad configuration.
  OptimizerResult solve(const VectorD& u_cur, const VectorD& p, const Eigen::Vector3d& x_ref,
                        const OptimizerConfig& config, const IterationCallback& callback = nullptr) const;

  // L at a batch of commands (columns), and its gradient at one command.
  VectorD losses(const MatrixD& U, const VectorD& p, const Eigen::Vector3d& x_ref, const VectorD& u_cur,
                 const OptimizerConfig& config) const;
  double lossAndGradient(const VectorD& u, const VectorD& p, const Eigen::Vector3d& x_ref, const VectorD& u_cur,
                         const OptimizerConfig& config, VectorD* grad, VectorD* tip) const;

 private:
  const tbnpb::TbnpbModel& model_;
};

}  // namespace tbnpb_control
