// The network, the model's input checks, PCA and the kinematic duster.
#include <gtest/gtest.h>

#include <cmath>

#include "tbnpb_core/kinematic_duster.h"
#include "tbnpb_core/mlp.h"
#include "tbnpb_core/model.h"
#include "tbnpb_core/pca.h"
#include "tbnpb_core_test/pr2_duster_arm.h"

using namespace tbnpb;

TEST(Mlp, ShapesAndPaperDefault) {
  const auto sizes = defaultLayerSizes(7, 2);
  EXPECT_EQ(sizes, (std::vector<int>{9, 300, 300, 300, 300, 300, 3}));
  Mlp net(sizes);
  EXPECT_EQ(net.numLayers(), 6);
  EXPECT_EQ(net.numParameters(), size_t(9 * 300 + 300 + 4 * (300 * 300 + 300) + 300 * 3 + 3));
  net.initialize(1);
  const Matrix y = net.forward(Matrix::Random(9, 5));
  EXPECT_EQ(y.rows(), 3);
  EXPECT_EQ(y.cols(), 5);
  EXPECT_THROW(net.forward(Matrix::Random(8, 5)), std::invalid_argument);
  EXPECT_THROW(Mlp({4}), std::invalid_argument);
  EXPECT_THROW(Mlp({4, 0, 3}), std::invalid_argument);
}

TEST(Mlp, DeterministicGivenSeed) {
  Mlp a({9, 30, 3}), b({9, 30, 3}), c({9, 30, 3});
  a.initialize(42);
  b.initialize(42);
  c.initialize(43);
  EXPECT_EQ(a.weights()[0], b.weights()[0]);
  EXPECT_EQ(a.biases()[1], b.biases()[1]);
  EXPECT_NE(a.weights()[0], c.weights()[0]);
  // uniform in +-1/sqrt(fan_in)
  EXPECT_LE(a.weights()[1].cwiseAbs().maxCoeff(), 1.0 / std::sqrt(30.0) + 1e-7);
}

TEST(Model, RefusesBadInput) {
  TbnpbModel m(7, 2, defaultLayerSizes(7, 2, 16, 2));
  VectorD u = VectorD::Zero(7), p = VectorD::Zero(2);
  EXPECT_NO_THROW(m.estimate(u, p));
  EXPECT_THROW(m.estimate(VectorD::Zero(6), p), std::invalid_argument);
  EXPECT_THROW(m.estimate(u, VectorD::Zero(3)), std::invalid_argument);
  u[3] = std::nan("");
  EXPECT_THROW(m.estimate(u, p), std::invalid_argument);
  u[3] = INFINITY;
  EXPECT_THROW(m.estimate(u, p), std::invalid_argument);
  EXPECT_THROW(TbnpbModel(7, 2, {8, 10, 3}), std::invalid_argument);
  EXPECT_THROW(TbnpbModel(7, 2, {9, 10, 2}), std::invalid_argument);
  EXPECT_TRUE(TbnpbModel().empty());
  EXPECT_THROW(TbnpbModel().estimate(u, p), std::invalid_argument);
}

TEST(Model, NormalizationFitsData) {
  TbnpbModel m(2, 1, {3, 8, 3});
  MatrixD U(2, 4), X(3, 4);
  U << 0, 1, 2, 3, 5, 5, 5, 5;  // second row constant: std falls back to 1
  X << 1, 1, 1, 1, 0, 2, 0, 2, -1, 1, -1, 1;
  m.fitNormalization(U, X);
  EXPECT_DOUBLE_EQ(m.normalization().input_mean[0], 1.5);
  EXPECT_DOUBLE_EQ(m.normalization().input_std[1], 1.0);
  EXPECT_DOUBLE_EQ(m.normalization().input_std[2], 1.0);  // p stays unscaled
  EXPECT_DOUBLE_EQ(m.normalization().output_std[1], 1.0);
  EXPECT_DOUBLE_EQ(m.normalization().output_mean[2], 0.0);
  const Matrix y = m.normalizeOutput(X);
  EXPECT_NEAR((m.denormalizeOutput(y) - X).cwiseAbs().maxCoeff(), 0.0, 1e-6);
}

TEST(PbTable, Nearest) {
  PbTable t;
  t.labels = {"a", "b", "c"};
  t.values.resize(2, 3);
  t.values << 0, 1, 0, 0, 0, 1;
  VectorD p(2);
  p << 0.9, 0.2;
  const auto n = t.nearest(p);
  EXPECT_EQ(n.first, 1);
  EXPECT_NEAR(n.second, std::hypot(0.1, 0.2), 1e-12);
  EXPECT_EQ(t.find("c"), 2);
  EXPECT_EQ(t.find("zz"), -1);
  EXPECT_EQ(PbTable().nearest(p).first, -1);
}

TEST(Pca, RecoversTheMainAxis) {
  MatrixD pts(2, 5);
  // points along the direction (1, 1) with a small spread across it
  pts << -2, -1, 0, 1, 2, -2.1, -0.9, 0, 1.1, 1.9;
  const Pca r = pca(pts, 2);
  EXPECT_NEAR(std::abs(r.components(0, 0)), std::sqrt(0.5), 0.02);
  EXPECT_NEAR(std::abs(r.components(1, 0)), std::sqrt(0.5), 0.02);
  EXPECT_GT(r.explained_variance[0], 50 * r.explained_variance[1]);
  EXPECT_NEAR(r.projected.row(0).mean(), 0.0, 1e-12);
  // distances are kept (a rotation)
  EXPECT_NEAR((r.projected.col(0) - r.projected.col(4)).norm(), (pts.col(0) - pts.col(4)).norm(), 1e-12);
  // one-dimensional points: the second component is zero
  const Pca one = pca(MatrixD::Ones(1, 3), 2);
  EXPECT_EQ(one.components.col(1).norm(), 0.0);
}

TEST(KinematicDuster, GraspLabel) { EXPECT_EQ(graspLabel(0.5, M_PI / 6), "l500_phi30"); }

TEST(KinematicDuster, DatasetWithinLimits) {
  const DusterArm arm = tbnpb_core_test::analyticPr2DusterArm();
  const Dataset d = kinematicDusterDataset(arm, {0.3, 0.7}, {0.0, M_PI / 3}, 50, 7);
  EXPECT_EQ(d.size(), 200);
  EXPECT_EQ(d.labels, (std::vector<std::string>{"l300_phi0", "l300_phi60", "l700_phi0", "l700_phi60"}));
  for (int i = 0; i < 7; ++i) {
    EXPECT_GE(d.U.row(i).minCoeff(), arm.lower[i]);
    EXPECT_LE(d.U.row(i).maxCoeff(), arm.upper[i]);
  }
  EXPECT_EQ(d.joint_names, arm.joint_names);
  EXPECT_EQ(d.frame_id, "base_link");
  // every sample's tip is the arm's
  for (int k = 0; k < d.size(); k += 37) {
    const int state = d.state[k];  // the labels' order above: l outer, phi inner
    const double l = state < 2 ? 0.3 : 0.7, phi = state % 2 ? M_PI / 3 : 0.0;
    EXPECT_NEAR((d.X.col(k) - arm.tip(d.U.col(k), l, phi, 0.0)).norm(), 0.0, 1e-12) << "sample " << k;
  }
  // a psi grid: labels with _psi where it is not zero, nested innermost, each tip the arm's at its psi
  const Dataset p = kinematicDusterDataset(arm, {0.5}, {M_PI / 6}, 20, 7, 1.0, {}, 0.3, {-M_PI / 6, 0.0, M_PI / 6});
  EXPECT_EQ(p.labels, (std::vector<std::string>{"l500_phi30_psi-30", "l500_phi30", "l500_phi30_psi30"}));
  for (int k = 0; k < p.size(); k += 7) {
    const double psi = (p.state[k] - 1) * M_PI / 6;
    EXPECT_NEAR((p.X.col(k) - arm.tip(p.U.col(k), 0.5, M_PI / 6, psi)).norm(), 0.0, 1e-12) << "sample " << k;
  }
  EXPECT_GT((arm.tip(p.U.col(0), 0.5, M_PI / 6, M_PI / 6) - arm.tip(p.U.col(0), 0.5, M_PI / 6, 0.0)).norm(), 0.1);
  // an arm without ranges, or a centre of the wrong size
  DusterArm bad = arm;
  bad.upper.pop_back();
  EXPECT_THROW(kinematicDusterDataset(bad, {0.5}, {0.0}, 1, 1), std::invalid_argument);
  bad = arm;
  bad.upper[4] = INFINITY;
  EXPECT_THROW(kinematicDusterDataset(bad, {0.5}, {0.0}, 1, 1), std::invalid_argument);
  EXPECT_THROW(kinematicDusterDataset(arm, {0.5}, {0.0}, 1, 1, 1.0, {0.1, 0.2}), std::invalid_argument);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
