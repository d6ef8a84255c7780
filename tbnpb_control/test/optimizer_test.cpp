// The tool-tip optimiser on a model whose function is known: a network trained on an analytic
// planar 2-link arm with a lift joint holding a 0.5 m stick.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "tbnpb_control/optimizer.h"
#include "tbnpb_core/trainer.h"

using namespace tbnpb_control;

namespace {

VectorD analyticTip(const VectorD& u) {
  VectorD x(3);
  const double a = u[0] + u[1] + 0.5;
  x << 0.5 * std::cos(u[0]) + 0.4 * std::cos(u[0] + u[1]) + 0.5 * std::cos(a),
      0.5 * std::sin(u[0]) + 0.4 * std::sin(u[0] + u[1]) + 0.5 * std::sin(a), 0.3 * u[2] + 0.1 * std::cos(u[2]);
  return x;
}

const tbnpb::TbnpbModel& model() {
  static const tbnpb::TbnpbModel m = [] {
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> d(-1.2, 1.2);
    tbnpb::Dataset data;
    for (int i = 0; i < 1500; ++i) {
      VectorD u(3);
      u << d(rng), d(rng), d(rng);
      data.add("only", u, analyticTip(u));
    }
    tbnpb::TrainerConfig c;
    c.hidden_units = 64;
    c.hidden_layers = 3;
    c.epochs = 300;
    c.batch_size = 50;
    c.learning_rate = 3e-3;
    return tbnpb::train(data, c).model;
  }();
  return m;
}

VectorD pOf() { return model().pbTable().values.col(0); }

VectorD randomU(std::mt19937_64& rng, double range = 1.0) {
  std::uniform_real_distribution<double> d(-range, range);
  VectorD u(3);
  u << d(rng), d(rng), d(rng);
  return u;
}

}  // namespace

TEST(Optimizer, ReachesReachableTargets) {
  // Targets the model itself predicts for commands within 0.6 rad of the start: reachable by
  // construction. Measured here (30 cases, seed 5): median error 4.1 cm with the paper's 10
  // iterations x 30 evenly spaced steps, 1.0 cm with refine and 30 iterations. The paper's loss
  // is a distance, whose gradient does not shrink near the target, so evenly spaced steps up to
  // 0.5 cannot resolve the last ~2 cm, and plain gradient steps crawl where the arm is badly
  // conditioned. Bounds: 5 cm and 1.5 cm.
  ToolTipOptimizer opt(model());
  std::mt19937_64 rng(5);
  std::vector<double> paper, refined;
  double sum_true = 0;
  const int n = 30;
  OptimizerConfig refine;
  refine.refine = true;
  refine.iterations = 30;
  for (int i = 0; i < n; ++i) {
    const VectorD u0 = randomU(rng, 0.8);
    const VectorD ut = u0 + randomU(rng, 0.6);
    const Eigen::Vector3d target = model().estimate(ut, pOf());
    const OptimizerResult r = opt.solve(u0, pOf(), target, OptimizerConfig());
    EXPECT_LE(r.loss_history.back(), r.loss_history.front() + 1e-12) << "the loss rose";
    paper.push_back(r.tip_error);
    const OptimizerResult f = opt.solve(u0, pOf(), target, refine);
    refined.push_back(f.tip_error);
    sum_true += (analyticTip(f.u) - target).norm();
  }
  std::sort(paper.begin(), paper.end());
  std::sort(refined.begin(), refined.end());
  std::printf("median tip error: paper's settings %.4f m, refine x30 %.4f m\n", paper[n / 2], refined[n / 2]);
  EXPECT_LT(paper[n / 2], 0.05);
  EXPECT_LT(refined[n / 2], 0.015);
  // the true arm lands near the target too (the model's own error is ~5 mm)
  EXPECT_LT(sum_true / n, 0.03);
}

// The Gauss-Newton direction on the same targets, with the paper's 10 iterations: the step
// shrinks with the residual, so it resolves the last centimetres the gradient's evenly spaced
// steps cannot; within the joint limits and with a constraint too.
TEST(Optimizer, GaussNewtonDirectionResolvesTheLastCentimetres) {
  ToolTipOptimizer opt(model());
  std::mt19937_64 rng(5);
  std::vector<double> paper, gn;
  const int n = 30;
  OptimizerConfig g;
  g.direction = Direction::kGaussNewton;
  OptimizerConfig limited = g;
  limited.lower = VectorD::Constant(3, -1.0);
  limited.upper = VectorD::Constant(3, 1.0);
  limited.constraint = Constraint::kNearCurrent;
  limited.alpha = 0.01;
  int within_limits = 0;
  for (int i = 0; i < n; ++i) {
    const VectorD u0 = randomU(rng, 0.8);
    const VectorD ut = u0 + randomU(rng, 0.6);
    const Eigen::Vector3d target = model().estimate(ut, pOf());
    paper.push_back(opt.solve(u0, pOf(), target, OptimizerConfig()).tip_error);
    const OptimizerResult r = opt.solve(u0, pOf(), target, g);
    EXPECT_LE(r.loss_history.back(), r.loss_history.front() + 1e-12) << "the loss rose";
    gn.push_back(r.tip_error);
    const OptimizerResult l = opt.solve(u0, pOf(), target, limited);
    within_limits += (l.u.array() >= -1.0 - 1e-12).all() && (l.u.array() <= 1.0 + 1e-12).all();
  }
  std::sort(paper.begin(), paper.end());
  std::sort(gn.begin(), gn.end());
  std::printf("median tip error, 10 iterations: gradient %.4f m, Gauss-Newton %.4f m (90th percentile %.4f m)\n",
              paper[n / 2], gn[n / 2], gn[n * 9 / 10]);
  EXPECT_LT(gn[n / 2], 0.002);
  EXPECT_LT(gn[n / 2], 0.2 * paper[n / 2]);
  EXPECT_EQ(within_limits, n);
  EXPECT_EQ(directionFromName("gauss_newton"), Direction::kGaussNewton);
  EXPECT_EQ(directionName(Direction::kGradient), "gradient");
  EXPECT_THROW(directionFromName("newton"), std::invalid_argument);
}

TEST(Optimizer, ConstraintsPullAsSpecified) {
  ToolTipOptimizer opt(model());
  std::mt19937_64 rng(6);
  const VectorD u0 = randomU(rng, 0.5);
  const Eigen::Vector3d target = model().estimate(u0 + randomU(rng, 0.6), pOf());
  OptimizerConfig free;
  const OptimizerResult a = opt.solve(u0, pOf(), target, free);
  // near a reference posture: with alpha the result is nearer the reference
  OptimizerConfig ref = free;
  ref.constraint = Constraint::kNearReference;
  ref.reference = VectorD::Constant(3, 0.3);
  ref.alpha = 0.3;
  const OptimizerResult b = opt.solve(u0, pOf(), target, ref);
  EXPECT_LT((b.u - ref.reference).norm(), (a.u - ref.reference).norm());
  // near the current command
  OptimizerConfig cur = free;
  cur.constraint = Constraint::kNearCurrent;
  cur.alpha = 0.5;
  EXPECT_LT((opt.solve(u0, pOf(), target, cur).u - u0).norm(), (a.u - u0).norm());
  // keep joint 2 (the lift) still: a large weight on it
  OptimizerConfig fixed = free;
  fixed.constraint = Constraint::kFixedJoints;
  fixed.joint_weights = (VectorD(3) << 0.0, 0.0, 10.0).finished();
  fixed.alpha = 1.0;
  const OptimizerResult f = opt.solve(u0, pOf(), target, fixed);
  EXPECT_LT(std::abs(f.u[2] - u0[2]), std::abs(a.u[2] - u0[2]));
  EXPECT_LT(std::abs(f.u[2] - u0[2]), 0.05);
}

TEST(Optimizer, NeverLeavesTheJointLimits) {
  ToolTipOptimizer opt(model());
  std::mt19937_64 rng(7);
  OptimizerConfig c;
  c.lower = VectorD::Constant(3, -0.3);
  c.upper = VectorD::Constant(3, 0.3);
  for (int i = 0; i < 20; ++i) {
    // targets that need commands far outside the limits
    const Eigen::Vector3d target = model().estimate(randomU(rng, 1.2), pOf());
    int calls = 0;
    const OptimizerResult r = opt.solve(randomU(rng, 0.3), pOf(), target, c, [&](const IterationReport& rep) {
      ++calls;
      return rep.iteration > 0;
    });
    EXPECT_TRUE((r.u.array() >= -0.3).all() && (r.u.array() <= 0.3).all()) << r.u.transpose();
    EXPECT_EQ(calls, r.iterations);
  }
}

TEST(Optimizer, BatchedLineSearchEqualsOneByOne) {
  ToolTipOptimizer opt(model());
  std::mt19937_64 rng(8);
  for (int i = 0; i < 5; ++i) {
    const VectorD u0 = randomU(rng, 0.8);
    const Eigen::Vector3d target = model().estimate(randomU(rng, 1.0), pOf());
    OptimizerConfig one;
    one.batched = false;
    const OptimizerResult a = opt.solve(u0, pOf(), target, OptimizerConfig()), b = opt.solve(u0, pOf(), target, one);
    // float32 products differ in rounding between a batch and single columns; the choices agree
    EXPECT_NEAR((a.u - b.u).norm(), 0.0, 1e-5);
    EXPECT_EQ(a.iterations, b.iterations);
  }
}

TEST(Optimizer, StopsAndPreempts) {
  ToolTipOptimizer opt(model());
  std::mt19937_64 rng(9);
  const VectorD u0 = randomU(rng, 0.5);
  const Eigen::Vector3d target = model().estimate(u0 + randomU(rng, 0.4), pOf());
  int calls = 0;
  const OptimizerResult r =
      opt.solve(u0, pOf(), target, OptimizerConfig(), [&](const IterationReport&) { return ++calls < 3; });
  EXPECT_EQ(r.stop_reason, StopReason::kPreempted);
  EXPECT_EQ(r.iterations, 3);
  OptimizerConfig tol;
  tol.tolerance = 0.05;
  tol.iterations = 100;
  const OptimizerResult t = opt.solve(u0, pOf(), target, tol);
  EXPECT_EQ(t.stop_reason, StopReason::kTolerance);
  EXPECT_LT(t.tip_error, 0.05);
  // already at the target: no descent, the command is kept
  const OptimizerResult z = opt.solve(u0, pOf(), model().estimate(u0, pOf()), OptimizerConfig());
  EXPECT_NEAR((z.u - u0).norm(), 0.0, 1e-3);
  // the text logs and the action's messages carry
  EXPECT_EQ(stopReasonName(StopReason::kIterations), "iterations");
  EXPECT_EQ(stopReasonName(StopReason::kTolerance), "tolerance");
  EXPECT_EQ(stopReasonName(StopReason::kNoDescent), "no descent");
  EXPECT_EQ(stopReasonName(StopReason::kPreempted), "preempted");
}

TEST(Optimizer, RefusesBadInput) {
  ToolTipOptimizer opt(model());
  const VectorD u0 = VectorD::Zero(3);
  const Eigen::Vector3d x(0.5, 0.5, 0);
  EXPECT_THROW(opt.solve(VectorD::Zero(2), pOf(), x, OptimizerConfig()), std::invalid_argument);
  EXPECT_THROW(opt.solve(u0, pOf(), Eigen::Vector3d(NAN, 0, 0), OptimizerConfig()), std::invalid_argument);
  OptimizerConfig c;
  c.constraint = Constraint::kNearReference;  // without a reference
  EXPECT_THROW(opt.solve(u0, pOf(), x, c), std::invalid_argument);
  c = OptimizerConfig();
  c.line_search = 1;
  EXPECT_THROW(opt.solve(u0, pOf(), x, c), std::invalid_argument);
  EXPECT_THROW(constraintFromName("sideways"), std::invalid_argument);
  EXPECT_EQ(constraintFromName(""), Constraint::kNone);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
