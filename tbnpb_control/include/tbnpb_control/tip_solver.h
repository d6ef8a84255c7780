// How a goal's command is found for a tip target: through the TBNPB network with the grasping
// state p (TbnpbSolver, the method), or with a rigid tool on the URDF's chain (GeometricSolver, the
// paper's baseline). The controller holds one behind TipSolver and does not ask which. No ROS.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "tbnpb_control/geometric_model.h"
#include "tbnpb_control/optimizer.h"
#include "tbnpb_control/safety.h"
#include "tbnpb_core/model.h"

namespace tbnpb_control {

struct TipPlan {
  OptimizerResult r;    // the command u, its estimated tip, tip error, loss, iterations, why it stopped
  std::string stopped;  // why the solver stopped, as the result's message says it
  MatrixD path;         // the estimated tip at evenly spaced postures along the straight joint path
};

class TipSolver {
 public:
  virtual ~TipSolver() = default;
  // Whether it needs p (the learning node's grasping state).
  virtual bool needsGraspingState() const = 0;
  // The plan from u_cur to x_ref [m, the model's frame]. `report` (may be empty) sees every
  // iteration and stops the solver by returning false (a preemption: r.stop_reason kPreempted).
  // Throws std::invalid_argument on sizes or settings it cannot use.
  virtual TipPlan solve(const VectorD& u_cur, const VectorD& p, const Eigen::Vector3d& x_ref,
                        const OptimizerConfig& config, const IterationCallback& report) const = 0;
  // Why the plan's command may not be trusted; empty when it may.
  virtual std::string untrusted(const VectorD& u, const std::vector<std::string>& joint_names) const = 0;
};

// ToolTipOptimizer over the model with p; its plans are trusted within the model's trust region
// (the network is only trusted near its training postures).
class TbnpbSolver : public TipSolver {
 public:
  TbnpbSolver(std::shared_ptr<const tbnpb::TbnpbModel> model, TrustRegion trust, int path_segments)
      : model_(std::move(model)), trust_(std::move(trust)), segments_(path_segments) {}
  bool needsGraspingState() const override { return true; }
  TipPlan solve(const VectorD& u_cur, const VectorD& p, const Eigen::Vector3d& x_ref, const OptimizerConfig& config,
                const IterationCallback& report) const override;
  std::string untrusted(const VectorD& u, const std::vector<std::string>& joint_names) const override {
    return trust_.violation(u, joint_names);
  }

 private:
  std::shared_ptr<const tbnpb::TbnpbModel> model_;
  TrustRegion trust_;
  int segments_;
};

// Numerical IK of a rigid tool on the URDF's chain (it ignores p and the optimiser's settings,
// never stops early, and has no trust region: it knows its kinematics everywhere).
class GeometricSolver : public TipSolver {
 public:
  GeometricSolver(GeometricModel model, RigidTool tool, int path_segments)
      : model_(std::move(model)), tool_(tool), segments_(path_segments) {}
  bool needsGraspingState() const override { return false; }
  TipPlan solve(const VectorD& u_cur, const VectorD& p, const Eigen::Vector3d& x_ref, const OptimizerConfig& config,
                const IterationCallback& report) const override;
  std::string untrusted(const VectorD&, const std::vector<std::string>&) const override { return std::string(); }

 private:
  GeometricModel model_;
  RigidTool tool_;
  int segments_;
};

// Empty when the plan's estimated tip and its path lie in the workspace; else why not.
std::string planOutside(const Workspace& workspace, const TipPlan& plan);

}  // namespace tbnpb_control
