// Gradients of the core (weights, network input, PB, u) against central finite differences.
// Built against the float64 core, so the differences resolve to ~1e-8.
#include <gtest/gtest.h>

#include <random>

#include "tbnpb_core/mlp.h"
#include "tbnpb_core/model.h"
#include "tbnpb_core/updater.h"

using namespace tbnpb;

static_assert(sizeof(Scalar) == 8, "the gradient test needs the float64 core");

namespace {

constexpr double kStep = 1e-6;  // central differences: error O(h^2) ~ 1e-12, rounding ~1e-10
constexpr double kTol = 1e-6;   // relative to max(1, |gradient|)

Matrix randomMatrix(int r, int c, std::mt19937_64& rng) {
  std::normal_distribution<double> d;
  Matrix m(r, c);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = d(rng);
  return m;
}

// L = sum(weights .* net(x)), a linear read-out so dL/dy = weights.
double readout(const Mlp& net, const Matrix& x, const Matrix& w) { return (net.forward(x).array() * w.array()).sum(); }

void expectClose(double analytic, double numeric, const std::string& what) {
  EXPECT_NEAR(analytic, numeric, kTol * std::max(1.0, std::abs(numeric))) << what;
}

}  // namespace

TEST(Gradients, WeightsAndBiases) {
  std::mt19937_64 rng(3);
  Mlp net({4, 6, 5, 3});
  net.initialize(11);
  const Matrix x = randomMatrix(4, 7, rng), w = randomMatrix(3, 7, rng);
  MlpWorkspace ws;
  net.forward(x, ws);
  MlpGradients g = net.zeroGradients();
  net.backward(ws, w, &g, nullptr);
  for (int l = 0; l < net.numLayers(); ++l) {
    for (Eigen::Index i = 0; i < net.weights()[l].size(); ++i) {
      Mlp plus = net, minus = net;
      plus.weights()[l].data()[i] += kStep;
      minus.weights()[l].data()[i] -= kStep;
      const double fd = (readout(plus, x, w) - readout(minus, x, w)) / (2 * kStep);
      expectClose(g.weights[l].data()[i], fd, "W layer " + std::to_string(l) + " entry " + std::to_string(i));
    }
    for (Eigen::Index i = 0; i < net.biases()[l].size(); ++i) {
      Mlp plus = net, minus = net;
      plus.biases()[l][i] += kStep;
      minus.biases()[l][i] -= kStep;
      const double fd = (readout(plus, x, w) - readout(minus, x, w)) / (2 * kStep);
      expectClose(g.biases[l][i], fd, "b layer " + std::to_string(l));
    }
  }
}

TEST(Gradients, NetworkInputAndJacobian) {
  std::mt19937_64 rng(4);
  Mlp net({5, 8, 8, 3});
  net.initialize(12);
  const Matrix x = randomMatrix(5, 3, rng), w = randomMatrix(3, 3, rng);
  MlpWorkspace ws;
  net.forward(x, ws);
  Matrix dx;
  net.backward(ws, w, nullptr, &dx);
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    Matrix xp = x, xm = x;
    xp.data()[i] += kStep;
    xm.data()[i] -= kStep;
    expectClose(dx.data()[i], (readout(net, xp, w) - readout(net, xm, w)) / (2 * kStep), "dL/dx");
  }
  const Vector x0 = x.col(0);
  const Matrix j = net.jacobian(x0);
  ASSERT_EQ(j.rows(), 3);
  ASSERT_EQ(j.cols(), 5);
  for (int c = 0; c < 5; ++c) {
    Vector xp = x0, xm = x0;
    xp[c] += kStep;
    xm[c] -= kStep;
    const Vector fd = (net.forward(xp) - net.forward(xm)) / (2 * kStep);
    for (int r = 0; r < 3; ++r) expectClose(j(r, c), fd[r], "jacobian");
  }
}

TEST(Gradients, ModelJacobianInU) {
  // Non-trivial normalisation so the chain rule through it is exercised.
  TbnpbModel model(4, 2, {6, 10, 10, 3});
  model.network().initialize(5);
  model.normalization().input_mean << 0.1, -0.2, 0.3, 0.0, 0.0, 0.0;
  model.normalization().input_std << 0.5, 2.0, 1.5, 0.7, 1.0, 1.0;
  model.normalization().output_mean << 0.8, -0.1, 1.2;
  model.normalization().output_std << 0.3, 0.2, 0.4;
  VectorD u(4), p(2);
  u << 0.3, -0.7, 1.1, 0.2;
  p << 0.5, -0.25;
  MatrixD j;
  model.estimate(u, p, &j);
  for (int c = 0; c < 4; ++c) {
    VectorD up = u, um = u;
    up[c] += kStep;
    um[c] -= kStep;
    const VectorD fd = (model.estimate(up, p) - model.estimate(um, p)) / (2 * kStep);
    for (int r = 0; r < 3; ++r) expectClose(j(r, c), fd[r], "dx/du");
  }
}

TEST(Gradients, GradientInUOfATipLoss) {
  TbnpbModel model(4, 2, {6, 10, 10, 3});
  model.network().initialize(6);
  model.normalization().input_std << 0.5, 2.0, 1.5, 0.7, 1.0, 1.0;
  model.normalization().output_std << 0.3, 0.2, 0.4;
  VectorD u(4), p(2), target(3);
  u << 0.3, -0.7, 1.1, 0.2;
  p << 0.5, -0.25;
  target << 0.2, -0.1, 0.3;
  // L = ||h(u, p) - target||
  auto loss = [&](const VectorD& uu) { return (model.estimate(uu, p) - target).norm(); };
  VectorD tip;
  const VectorD g = model.gradientU(
      u, p, [&](const VectorD& x) { return VectorD((x - target) / (x - target).norm()); }, &tip);
  EXPECT_NEAR((tip - model.estimate(u, p)).norm(), 0.0, 1e-12);
  for (int c = 0; c < 4; ++c) {
    VectorD up = u, um = u;
    up[c] += kStep;
    um[c] -= kStep;
    expectClose(g[c], (loss(up) - loss(um)) / (2 * kStep), "dL/du");
  }
}

TEST(Gradients, UpdaterStepOnPFollowsTheLossGradient) {
  // One update with momentum 0 moves p by exactly -lr * dMSE/dp (MSE in normalised output).
  TbnpbModel model(3, 2, {5, 12, 12, 3});
  model.network().initialize(9);
  model.normalization().output_std << 0.5, 0.25, 2.0;
  std::mt19937_64 rng(8);
  const Matrix U = randomMatrix(3, 6, rng), X = randomMatrix(3, 6, rng);
  VectorD p0(2);
  p0 << 0.2, -0.4;
  auto mse = [&](const VectorD& p) {
    const Matrix y = model.network().forward(model.networkInput(U, p.replicate(1, 6)));
    return (y - model.normalizeOutput(X)).squaredNorm() / (3.0 * 6.0);
  };
  UpdaterConfig cfg;
  cfg.momentum = 0.0;
  cfg.n_epoch = 1;
  cfg.lr_p = 1e-3;
  GraspingStateUpdater upd(model, p0, cfg);
  for (int i = 0; i < 6; ++i) upd.add(U.col(i), X.col(i));
  ASSERT_TRUE(upd.update().updated);
  for (int c = 0; c < 2; ++c) {
    VectorD pp = p0, pm = p0;
    pp[c] += kStep;
    pm[c] -= kStep;
    const double g = (mse(pp) - mse(pm)) / (2 * kStep);
    EXPECT_NEAR(upd.p()[c], p0[c] - cfg.lr_p * g, 1e-9) << "p[" << c << "]";
  }
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
