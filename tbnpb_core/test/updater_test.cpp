// The updater's collection rule and buffer: C_collect, N_thre, N_max, bad samples.
#include <gtest/gtest.h>

#include <random>

#include "tbnpb_core/panel_gemm.h"
#include "tbnpb_core/updater.h"

using namespace tbnpb;

namespace {

TbnpbModel tinyModel() {
  TbnpbModel m(3, 2, {5, 16, 3});
  m.network().initialize(2);
  return m;
}

VectorD cmd(double a) {
  VectorD u(3);
  u << a, -a, 0.5 * a;
  return u;
}

}  // namespace

TEST(Updater, CollectionRule) {
  UpdaterConfig cfg;  // the paper's: 10 deg, N_thre 10, N_max 20
  GraspingStateUpdater upd(tinyModel(), VectorD::Zero(2), cfg);
  const VectorD x = VectorD::Zero(3);
  EXPECT_TRUE(upd.offer(cmd(0.0), x).collected);  // the first sample is always taken
  // ||u - u_prev|| = |a| * sqrt(2.25) must exceed 10 deg = 0.1745 rad
  EXPECT_FALSE(upd.offer(cmd(0.1), x).collected);
  EXPECT_TRUE(upd.offer(cmd(0.12), x).collected);
  EXPECT_EQ(upd.buffered(), 2);
  // the distance is to the last collected command, not the last offered one
  EXPECT_FALSE(upd.offer(cmd(0.2), x).collected);
  EXPECT_TRUE(upd.offer(cmd(0.25), x).collected);
}

TEST(Updater, StartsAboveNThreAndKeepsNMax) {
  GraspingStateUpdater upd(tinyModel(), VectorD::Zero(2));
  const VectorD x = VectorD::Constant(3, 0.3);
  for (int i = 1; i <= 25; ++i) {
    const auto out = upd.offer(cmd(0.2 * i), x);
    ASSERT_TRUE(out.collected) << i;
    // updates start when more than N_thre = 10 are buffered
    EXPECT_EQ(out.updated, i > 10) << "sample " << i;
    EXPECT_EQ(upd.active(), i > 10);
    EXPECT_EQ(upd.buffered(), std::min(i, 20));
  }
  EXPECT_EQ(upd.updateCount(), 15);
  EXPECT_NE(upd.p(), VectorD::Zero(2)) << "updates never moved p";
  upd.reset();
  EXPECT_EQ(upd.buffered(), 0);
  EXPECT_EQ(upd.p(), VectorD::Zero(2));
  EXPECT_EQ(upd.updateCount(), 0);
}

TEST(Updater, ModeWChangesWeightsNotP) {
  UpdaterConfig cfg;
  cfg.mode = UpdateMode::kW;
  VectorD p0(2);
  p0 << 0.3, -0.2;
  GraspingStateUpdater upd(tinyModel(), p0, cfg);
  for (int i = 0; i < 5; ++i) upd.add(cmd(0.3 * i), VectorD::Constant(3, 0.5));
  const double before = upd.meanResidual();
  const auto out = upd.update();
  EXPECT_TRUE(out.updated);
  EXPECT_EQ(upd.p(), p0);
  EXPECT_NE(upd.model().network().weights()[0], tinyModel().network().weights()[0]);
  EXPECT_LT(out.loss_after, before);
  upd.reset();
  EXPECT_EQ(upd.model().network().weights()[0], tinyModel().network().weights()[0]);
}

TEST(Updater, BadSamplesChangeNothing) {
  GraspingStateUpdater upd(tinyModel(), VectorD::Zero(2));
  upd.add(cmd(0.0), VectorD::Zero(3));
  VectorD nan_u = cmd(1.0);
  nan_u[1] = NAN;
  EXPECT_THROW(upd.offer(nan_u, VectorD::Zero(3)), std::invalid_argument);
  EXPECT_THROW(upd.offer(VectorD::Zero(4), VectorD::Zero(3)), std::invalid_argument);
  EXPECT_THROW(upd.offer(cmd(1.0), VectorD::Constant(3, INFINITY)), std::invalid_argument);
  EXPECT_THROW(upd.setP(VectorD::Zero(3)), std::invalid_argument);
  EXPECT_EQ(upd.buffered(), 1);
  UpdaterConfig bad;
  bad.n_max = 0;
  EXPECT_THROW(upd.setConfig(bad), std::invalid_argument);
  EXPECT_THROW(GraspingStateUpdater(tinyModel(), VectorD::Zero(1)), std::invalid_argument);
  EXPECT_TRUE(std::isnan(GraspingStateUpdater(tinyModel(), VectorD::Zero(2)).meanResidual()));
}

TEST(Updater, SmallerNMaxDropsTheOldest) {
  GraspingStateUpdater upd(tinyModel(), VectorD::Zero(2));
  for (int i = 0; i < 8; ++i) upd.add(cmd(0.3 * i), VectorD::Constant(3, i));
  UpdaterConfig cfg = upd.config();
  cfg.n_max = 3;
  upd.setConfig(cfg);
  EXPECT_EQ(upd.buffered(), 3);
}

namespace {

// Runs the same online updates (20 samples, the paper's 3 epochs of momentum SGD on p, then
// `extra` more updates as new samples arrive) with the reference forward/backward of Mlp and
// with PbSgd, and compares p, the velocity-driven trajectory and the reported losses.
void expectFastPathMatchesReference(const std::vector<int>& layers, PbSgd::Kernel kernel, int extra) {
  const int dim_u = layers.front() - 2;
  TbnpbModel model(dim_u, 2, layers);
  model.network().initialize(11);
  model.normalization().output_std << 0.4, 0.3, 0.2;
  model.normalization().output_mean << 0.1, -0.2, 0.5;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal;
  auto sample = [&](VectorD& u, VectorD& x) {
    u.resize(dim_u);
    x.resize(3);
    for (int i = 0; i < dim_u; ++i) u[i] = normal(rng);
    for (int i = 0; i < 3; ++i) x[i] = 0.3 * normal(rng);
  };
  VectorD p0(2);
  p0 << 0.3, -0.6;
  GraspingStateUpdater ref(model, p0), fast(model, p0);
  ref.useReferencePUpdate(true);
  fast.pSgd().setKernel(kernel);
  VectorD u, x;
  for (int i = 0; i < 20; ++i) {
    sample(u, x);
    ref.add(u, x);
    fast.add(u, x);
  }
  // Tolerance: both run in float32 and differ only in the order of the sums (products of up to
  // 300 terms, the u and p parts of the first layer added separately, the batch sum taken
  // before the first layer's transpose, the bias added first). The distance between the two p
  // measured ~5e-8 of the step p has made (steps of 5e-3 to 0.1 here), the losses ~1e-7
  // relative: 1e-5 of the step (plus 1e-7 absolute) leaves a margin of ~100, while a wrong
  // gradient (a dropped layer, a missing tanh', a lost column) moves p by percents of the step.
  for (int k = 0; k <= extra; ++k) {
    if (k > 0) {
      sample(u, x);
      ref.add(u, x);
      fast.add(u, x);
    }
    const auto r = ref.update(), f = fast.update();
    ASSERT_TRUE(r.updated && f.updated);
    // The first update computes every column; later ones only the new sample's (the others'
    // activations at this p are kept from the last update's final forward pass).
    EXPECT_EQ(fast.pSgd().freshColumns(), k == 0 ? 20 : 1) << "update " << k;
    const double step = (ref.p() - p0).norm();
    EXPECT_GT(step, 1e-3) << "the update should move p";
    EXPECT_LE((fast.p() - ref.p()).norm(), 1e-5 * step + 1e-7)
        << "update " << k << ": fast p " << fast.p().transpose() << ", reference p " << ref.p().transpose();
    EXPECT_NEAR(f.loss_before, r.loss_before, 1e-5 * r.loss_before) << "update " << k;
    EXPECT_NEAR(f.loss_after, r.loss_after, 1e-5 * r.loss_after) << "update " << k;
  }
  EXPECT_NEAR(fast.meanResidual(), ref.meanResidual(), 1e-5 * ref.meanResidual());
  // Once more on the same buffer (nothing new: every column kept), then after p was set from
  // outside (nothing kept).
  for (int k = 0; k < 2; ++k) {
    if (k == 1) {
      const VectorD q = 0.5 * ref.p();
      ref.setP(q);
      fast.setP(q);
    }
    const VectorD before = ref.p();
    const auto r = ref.update(), f = fast.update();
    EXPECT_EQ(fast.pSgd().freshColumns(), k == 0 ? 0 : 20);
    const double step = (ref.p() - before).norm();
    EXPECT_LE((fast.p() - ref.p()).norm(), 1e-5 * step + 1e-7) << "repeat " << k;
    EXPECT_NEAR(f.loss_before, r.loss_before, 1e-5 * r.loss_before) << "repeat " << k;
    EXPECT_NEAR(f.loss_after, r.loss_after, 1e-5 * r.loss_after) << "repeat " << k;
  }
}

}  // namespace

// The fast p update against the reference on Eigen's products (every machine) and on the
// AVX-512 panel kernel (skipped, and reported as skipped, where the CPU has no AVX-512F).
TEST(Updater, FastPUpdateMatchesReferenceEigenKernel) {
  expectFastPathMatchesReference(defaultLayerSizes(7, 2), PbSgd::Kernel::kEigen, 0);  // the paper's 9-300x5-3
  // layer sizes that are no multiple of the panel kernel's 16-row padding or 32-row panels
  expectFastPathMatchesReference({5, 37, 50, 17, 3}, PbSgd::Kernel::kEigen, 0);
  expectFastPathMatchesReference({4, 3}, PbSgd::Kernel::kEigen, 0);  // no hidden layer
}

TEST(Updater, FastPUpdateMatchesReferencePanelKernel) {
  if (!panel_gemm::available()) GTEST_SKIP() << "no AVX-512F on this CPU: the panel kernel cannot run";
  // kAuto takes the panel kernel where it is available (FastPUpdateReportsItsKernel checks that)
  expectFastPathMatchesReference(defaultLayerSizes(7, 2), PbSgd::Kernel::kAuto, 4);
  expectFastPathMatchesReference({5, 37, 50, 17, 3}, PbSgd::Kernel::kAuto, 2);
  expectFastPathMatchesReference({4, 3}, PbSgd::Kernel::kAuto, 0);
}

TEST(Updater, FastPUpdateReportsItsKernel) {
  GraspingStateUpdater upd(tinyModel(), VectorD::Zero(2));
  for (int i = 0; i < 12; ++i) upd.add(cmd(0.3 * i), VectorD::Constant(3, 0.1));
  upd.update();
  EXPECT_EQ(upd.pSgd().usedPanelKernel(), panel_gemm::available());
  upd.pSgd().setKernel(PbSgd::Kernel::kEigen);
  upd.update();
  EXPECT_FALSE(upd.pSgd().usedPanelKernel());
}

TEST(PanelGemm, MatchesEigenProduct) {
  if (!panel_gemm::available()) GTEST_SKIP() << "no AVX-512 on this CPU";
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<float> uni(-1, 1);
  for (int m : {1, 16, 31, 33, 300}) {
    for (int n : {1, 7, 13, 25}) {
      const int k = 45;
      Eigen::MatrixXf a(m, k), x(k, n), y(panel_gemm::paddedRows(m), n);
      Eigen::VectorXf b = Eigen::VectorXf::Zero(panel_gemm::paddedRows(m));
      for (int i = 0; i < a.size(); ++i) a.data()[i] = uni(rng);
      for (int i = 0; i < x.size(); ++i) x.data()[i] = uni(rng);
      for (int i = 0; i < m; ++i) b[i] = uni(rng);
      std::vector<float> packed(panel_gemm::packedSize(m, k));
      panel_gemm::pack(a.data(), m, k, m, packed.data());
      panel_gemm::multiply(packed.data(), m, k, x.data(), k, n, b.data(), y.data(), y.rows());
      const Eigen::MatrixXf expected = (a * x).colwise() + b.head(m);
      // 45 products of values in [-1, 1]: float rounding differences stay below 1e-5.
      EXPECT_LE((y.topRows(m) - expected).cwiseAbs().maxCoeff(), 1e-5f) << m << "x" << n;
      if (y.rows() > m) {
        EXPECT_EQ(y.bottomRows(y.rows() - m).cwiseAbs().maxCoeff(), 0.f) << "padding rows of " << m << "x" << n;
      }
    }
  }
}

TEST(Updater, FastPUpdateFollowsWeightChangesOfModeW) {
  // p, then W (the weights change), then p again: the fast path must not keep the old weights'
  // packed copy or activations. Same tolerance as above (float rounding only).
  TbnpbModel model(7, 2, {9, 40, 40, 3});
  model.network().initialize(4);
  GraspingStateUpdater ref(model, VectorD::Zero(2)), fast(model, VectorD::Zero(2));
  ref.useReferencePUpdate(true);
  for (int i = 0; i < 16; ++i) {
    VectorD u = VectorD::LinSpaced(7, 0.1 * i, -0.05 * i);
    VectorD x = VectorD::Constant(3, 0.02 * i);
    ref.add(u, x);
    fast.add(u, x);
  }
  for (UpdateMode mode : {UpdateMode::kP, UpdateMode::kW, UpdateMode::kP}) {
    UpdaterConfig cfg = ref.config();
    cfg.mode = mode;
    ref.setConfig(cfg);
    fast.setConfig(cfg);
    const VectorD before = ref.p();
    const auto r = ref.update(), f = fast.update();
    EXPECT_LE((fast.p() - ref.p()).norm(), 1e-5 * (ref.p() - before).norm() + 1e-7) << updateModeName(mode);
    EXPECT_NEAR(f.loss_after, r.loss_after, 1e-5 * r.loss_after) << updateModeName(mode);
  }
  EXPECT_EQ(fast.pSgd().freshColumns(), 16) << "the weights changed: nothing to keep";
}

TEST(Updater, FastPUpdateInsideAParallelRegion) {
  // Called from a thread of a parallel region, the update's own region gets one thread (nested
  // regions are off): that thread must run both groups of columns. Same tolerance as above.
  TbnpbModel model(7, 2, {9, 40, 40, 3});
  model.network().initialize(6);
  GraspingStateUpdater ref(model, VectorD::Zero(2)), fast(model, VectorD::Zero(2));
  ref.useReferencePUpdate(true);
  for (int i = 0; i < 20; ++i) {
    ref.add(VectorD::Constant(7, 0.1 * i), VectorD::Constant(3, 0.01 * i));
    fast.add(VectorD::Constant(7, 0.1 * i), VectorD::Constant(3, 0.01 * i));
  }
  ref.update();
#pragma omp parallel num_threads(2)
  {
#pragma omp single
    fast.update();
  }
  EXPECT_LE((fast.p() - ref.p()).norm(), 1e-5 * ref.p().norm() + 1e-7);
}
