// The updater's collection rule and buffer: C_collect, N_thre, N_max, bad samples.
#include <gtest/gtest.h>

#include "tbnpb_learning/updater.h"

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
