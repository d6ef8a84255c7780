// Training recovers a hidden 2-D state; the updater finds a changed state; fine-tuning keeps W
// and starts p at 0. A small analytic family keeps this test to seconds:
//   a planar 2-link arm (u0, u1) with a lift (u2) holds a stick of length a at angle b;
//   the hidden grasping state is (a, b), a in {0.3, 0.5, 0.7} m, b in {0, 30, 60} deg.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>

#include "tbnpb_core/trainer.h"
#include "tbnpb_core/updater.h"

using namespace tbnpb;

namespace {

struct State {
  double a, b;
};
const std::vector<State> kStates = [] {
  std::vector<State> s;
  for (double a : {0.3, 0.5, 0.7})
    for (double b : {0.0, 30.0, 60.0}) s.push_back({a, b * M_PI / 180});
  return s;
}();

std::string label(const State& s) {
  return "a" + std::to_string(std::lround(s.a * 1000)) + "_b" + std::to_string(std::lround(s.b * 180 / M_PI));
}

VectorD tip(const VectorD& u, const State& s, double z_offset = 0.0) {
  const double ang = u[0] + u[1] + s.b;
  VectorD x(3);
  x << 0.5 * std::cos(u[0]) + 0.4 * std::cos(u[0] + u[1]) + s.a * std::cos(ang),
      0.5 * std::sin(u[0]) + 0.4 * std::sin(u[0] + u[1]) + s.a * std::sin(ang),
      0.3 * u[2] - 0.1 + 0.5 * s.a * std::sin(s.b) * std::cos(u[2]) + z_offset;
  return x;
}

Dataset makeData(int per_state, uint64_t seed, double z_offset = 0.0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  Dataset data;
  for (const State& s : kStates) {
    for (int i = 0; i < per_state; ++i) {
      VectorD u(3);
      u << d(rng), d(rng), d(rng);
      data.add(label(s), u, tip(u, s, z_offset));
    }
  }
  return data;
}

// A "real robot" that differs by a 2 cm offset; its states are the same, under new labels.
Dataset realRobotData() {
  Dataset real;
  const Dataset raw = makeData(40, 7, 0.02);
  for (int i = 0; i < raw.size(); ++i) real.add("real_" + raw.labels[raw.state[i]], raw.U.col(i), raw.X.col(i));
  return real;
}

TrainerConfig smallConfig() {
  TrainerConfig c;
  c.hidden_units = 64;
  c.hidden_layers = 3;
  c.epochs = 300;
  c.batch_size = 60;
  c.learning_rate = 3e-3;
  c.schedule = LrSchedule::kCosine;
  c.seed = 5;
  return c;
}

// Spearman rank correlation with average ranks for ties.
double spearman(const std::vector<double>& x, const std::vector<double>& y) {
  auto ranks = [](const std::vector<double>& v) {
    std::vector<int> idx(v.size());
    std::iota(idx.begin(), idx.end(), 0);
    std::sort(idx.begin(), idx.end(), [&](int i, int j) { return v[i] < v[j]; });
    std::vector<double> r(v.size());
    for (size_t i = 0; i < idx.size();) {
      size_t j = i;
      while (j + 1 < idx.size() && v[idx[j + 1]] == v[idx[i]]) ++j;
      for (size_t k = i; k <= j; ++k) r[idx[k]] = 0.5 * (i + j);
      i = j + 1;
    }
    return r;
  };
  const auto rx = ranks(x), ry = ranks(y);
  const double mx = std::accumulate(rx.begin(), rx.end(), 0.0) / rx.size();
  const double my = std::accumulate(ry.begin(), ry.end(), 0.0) / ry.size();
  double sxy = 0, sxx = 0, syy = 0;
  for (size_t i = 0; i < rx.size(); ++i) {
    sxy += (rx[i] - mx) * (ry[i] - my);
    sxx += (rx[i] - mx) * (rx[i] - mx);
    syy += (ry[i] - my) * (ry[i] - my);
  }
  return sxy / std::sqrt(sxx * syy);
}

// The direction in PB space along which the PB ranks best with a state variable.
std::pair<double, double> bestDirection(const PbTable& pb, const std::vector<double>& var) {
  double best = -1, best_theta = 0;
  for (int deg = 0; deg < 180; ++deg) {
    const double th = deg * M_PI / 180;
    std::vector<double> proj;
    for (int k = 0; k < pb.size(); ++k) proj.push_back(std::cos(th) * pb.values(0, k) + std::sin(th) * pb.values(1, k));
    const double r = std::abs(spearman(proj, var));
    if (r > best) {
      best = r;
      best_theta = th;
    }
  }
  return {best, best_theta};
}

class Training : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    data_ = new Dataset(makeData(200, 1));
    result_ = new TrainResult(train(*data_, smallConfig()));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete data_;
  }
  static Dataset* data_;
  static TrainResult* result_;
};
Dataset* Training::data_ = nullptr;
TrainResult* Training::result_ = nullptr;

}  // namespace

TEST_F(Training, FitsHeldOutData) {
  const TbnpbModel& m = result_->model;
  const Dataset test = makeData(50, 99);
  std::vector<int> all(static_cast<size_t>(test.size()));
  std::iota(all.begin(), all.end(), 0);
  const double err = meanTipError(m, test, all);
  // The tips span about 3 m; 3 cm is 1 % of that, well below the 10 cm spacing of the states.
  std::printf("held-out mean tip error %.4f m\n", err);
  EXPECT_LT(err, 0.03) << "held-out mean tip error " << err << " m";
  EXPECT_LT(result_->curve.back().train_error, result_->curve.front().train_error / 5);
  EXPECT_EQ(result_->curve.size(), 300u);
}

TEST_F(Training, PbIsOrderedLikeTheHiddenState) {
  const PbTable& pb = result_->model.pbTable();
  ASSERT_EQ(pb.size(), 9);
  std::vector<double> a, b;
  for (const auto& l : pb.labels) {
    const auto it = std::find_if(kStates.begin(), kStates.end(), [&](const State& s) { return label(s) == l; });
    a.push_back(it->a);
    b.push_back(it->b);
  }
  const auto da = bestDirection(pb, a), db = bestDirection(pb, b);
  std::printf("rank correlation of PB with a %.3f, with b %.3f\n", da.first, db.first);
  // 0.9: the 9 states leave room for one swapped pair of neighbours per variable.
  EXPECT_GE(da.first, 0.9) << "PB not ordered by a";
  EXPECT_GE(db.first, 0.9) << "PB not ordered by b";
  // ...and along different directions (a 2-D code, not one axis for both)
  const double between = std::abs(std::remainder(da.second - db.second, M_PI));
  EXPECT_GT(between, 20 * M_PI / 180) << "a and b share one direction in PB space";
}

TEST_F(Training, UpdaterFindsAChangedState) {
  const TbnpbModel& m = result_->model;
  const State truth{0.5, 60 * M_PI / 180}, start{0.5, 0.0};
  const VectorD p_true = m.pbTable().values.col(m.pbTable().find(label(truth)));
  const VectorD p_start = m.pbTable().values.col(m.pbTable().find(label(start)));
  GraspingStateUpdater upd(m, p_start);  // the paper's values
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  auto error = [&](const VectorD& p) {
    std::mt19937_64 r2(23);
    double sum = 0;
    for (int i = 0; i < 200; ++i) {
      VectorD u(3);
      u << d(r2), d(r2), d(r2);
      sum += (m.estimate(u, p) - tip(u, truth)).norm();
    }
    return sum / 200;
  };
  const double before = error(p_start);
  int offered = 0;
  while (upd.buffered() < 20 && offered < 200) {
    VectorD u(3);
    u << d(rng), d(rng), d(rng);
    upd.offer(u, tip(u, truth));
    ++offered;
  }
  ASSERT_EQ(upd.buffered(), 20);
  EXPECT_EQ(upd.updateCount(), 10);  // samples 11..20
  const double after = error(upd.p());
  std::printf("estimation error %.4f -> %.4f m after 20 samples\n", before, after);
  EXPECT_LT(after, 0.5 * before) << "estimation error " << before << " -> " << after << " m";
  EXPECT_LT((upd.p() - p_true).norm(), (p_start - p_true).norm());
}

// Mode gauss_newton on the same change: its p is the buffer's best fit, checked against an
// independent search (the buffer's cost on a 201 x 201 grid over the box p is kept in), and
// its covariance narrows as samples come in.
TEST_F(Training, GaussNewtonFitsTheBufferAsWellAsAGridSearch) {
  const TbnpbModel& m = result_->model;
  const State truth{0.5, 60 * M_PI / 180}, start{0.5, 0.0};
  const VectorD p_start = m.pbTable().values.col(m.pbTable().find(label(start)));
  UpdaterConfig cfg;
  cfg.mode = UpdateMode::kGaussNewton;
  GraspingStateUpdater gn(m, p_start, cfg), sgd(m, p_start);
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  double trace_first = 0;
  while (gn.buffered() < 20) {
    VectorD u(3);
    u << d(rng), d(rng), d(rng);
    const auto out = gn.offer(u, tip(u, truth));
    sgd.offer(u, tip(u, truth));
    if (out.updated && trace_first == 0) trace_first = gn.pCovariance().trace();
  }
  ASSERT_EQ(gn.updateCount(), 18);  // from gn_min_samples = 3 on
  auto cost = [&](const VectorD& p) {
    double c = 0;
    for (int i = 0; i < gn.buffered(); ++i) {
      c += (m.estimate(gn.bufferU()[static_cast<size_t>(i)], p) - gn.bufferX()[static_cast<size_t>(i)]).squaredNorm();
    }
    return c;
  };
  double grid_best = 1e300;
  VectorD p_grid(2);
  for (int i = 0; i <= 200; ++i) {
    for (int j = 0; j <= 200; ++j) {
      VectorD p(2);
      p << gn.pLower()[0] + (gn.pUpper()[0] - gn.pLower()[0]) * i / 200.0,
          gn.pLower()[1] + (gn.pUpper()[1] - gn.pLower()[1]) * j / 200.0;
      const double c = cost(p);
      if (c < grid_best) {
        grid_best = c;
        p_grid = p;
      }
    }
  }
  const double c_gn = cost(gn.p()), c_sgd = cost(sgd.p());
  std::printf("buffer cost: gauss_newton %.3g, grid %.3g, SGD %.3g (mean residual %.4f vs %.4f m)\n", c_gn, grid_best,
              c_sgd, gn.meanResidual(), sgd.meanResidual());
  // the grid's step is 1/200 of the box: its best is at most a cell off the optimum; a fit that
  // found the optimum is within a few percent of it or below
  EXPECT_LE(c_gn, 1.05 * grid_best) << "p " << gn.p().transpose() << ", grid best at " << p_grid.transpose();
  EXPECT_LT(c_gn, c_sgd) << "the fit is no better than the paper's 3 SGD epochs";
  EXPECT_TRUE((gn.p().array() >= gn.pLower().array()).all() && (gn.p().array() <= gn.pUpper().array()).all());
  ASSERT_EQ(gn.pCovariance().rows(), 2);
  const double trace_last = gn.pCovariance().trace();
  std::printf("trace of cov(p): %.3g after 3 samples, %.3g after 20\n", trace_first, trace_last);
  EXPECT_TRUE(std::isfinite(trace_last));
  EXPECT_LT(trace_last, trace_first) << "the covariance of p did not narrow with more samples";
}

// Grasp-change detection: 1000 samples of a still grasp under 5 mm of noise per coordinate (the
// duster task collects a sample every 0.5-1 s: 10 minutes or more) raise no alarm; a push that
// turns the stick by 10 deg (the tip moves ~90 mm) does within 3 samples, the buffer then holds
// the new grasp only, and 10 samples later the fit has found it.
TEST_F(Training, AGraspChangeIsDetectedAndAStillGraspUnderNoiseIsNot) {
  const TbnpbModel& m = result_->model;
  const State still{0.5, 30 * M_PI / 180}, pushed{0.5, 40 * M_PI / 180};
  UpdaterConfig cfg;
  cfg.mode = UpdateMode::kGaussNewton;
  cfg.change_detection = true;
  GraspingStateUpdater upd(m, m.pbTable().values.col(m.pbTable().find(label(still))), cfg);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.005);
  auto sample = [&](const State& s) {
    VectorD u(3);
    u << d(rng), d(rng), d(rng);
    VectorD x = tip(u, s);
    for (int k = 0; k < 3; ++k) x[k] += noise(rng);
    return upd.offer(u, x);
  };
  int collected = 0;
  double max_statistic = 0;
  while (collected < 1000) {
    const auto out = sample(still);
    collected += out.collected;
    max_statistic = std::max(max_statistic, upd.changeStatistic());
    ASSERT_FALSE(out.change_detected) << "false alarm at sample " << collected << " (prediction error "
                                      << out.prediction_error << " m)";
  }
  std::printf("still grasp: largest CUSUM statistic %.2f over 1000 samples (alarm above %.1f)\n", max_statistic,
              cfg.change_threshold);
  EXPECT_EQ(upd.changesDetected(), 0);
  const double trace_still = upd.pCovariance().trace();
  int after = 0, dropped = 0;
  bool detected = false;
  while (!detected && after < 10) {
    const auto out = sample(pushed);
    after += out.collected;
    detected = out.change_detected;
    dropped = out.dropped;
  }
  ASSERT_TRUE(detected) << "the push was not detected within 10 samples";
  std::printf("push detected at the %d. sample after it, %d old samples dropped\n", after, dropped);
  EXPECT_LE(after, 3);
  EXPECT_LE(upd.buffered(), after) << "samples of the old grasp stayed in the buffer";
  while (upd.buffered() < cfg.gn_min_samples) sample(pushed);
  // the few new samples determine p less well than the 20 of the still grasp did
  std::printf("trace of cov(p): %.3g before the push, %.3g from %d samples after it\n", trace_still,
              upd.pCovariance().trace(), upd.buffered());
  EXPECT_GT(upd.pCovariance().trace(), trace_still);
  for (int i = 0; i < 10;) i += sample(pushed).collected;
  std::mt19937_64 r2(23);
  double err = 0;
  for (int i = 0; i < 200; ++i) {
    VectorD u(3);
    u << d(r2), d(r2), d(r2);
    err += (m.estimate(u, upd.p()) - tip(u, pushed)).norm() / 200;
  }
  std::printf("estimation error 10 samples after the detected push: %.1f mm\n", 1e3 * err);
  // the model's own error on this family is a few mm, the noise 5 mm per coordinate
  EXPECT_LT(err, 0.02);
}

TEST_F(Training, FineTuningKeepsWAndStartsPAtZero) {
  const Dataset real = realRobotData();
  TrainerConfig cfg = smallConfig();
  cfg.epochs = 1;
  bool first = true;
  TbnpbModel start;
  // Stop before the first epoch's result is used: the model handed back after 1 epoch has moved
  // only by 1 epoch; the PB table has the new labels and started at 0.
  const TrainResult one = fineTune(result_->model, real, cfg, [&](const EpochReport&) {
    first = false;
    return true;
  });
  EXPECT_FALSE(first);
  EXPECT_EQ(one.model.pbTable().labels, real.labels);
  EXPECT_LT(one.model.pbTable().values.cwiseAbs().maxCoeff(), 0.1) << "p did not start at 0";
  EXPECT_EQ(one.model.normalization().output_mean, result_->model.normalization().output_mean);
  const double moved = (one.model.network().weights()[1] - result_->model.network().weights()[1]).norm();
  EXPECT_LT(moved, 0.05 * result_->model.network().weights()[1].norm()) << "W was not kept";

  cfg.epochs = 100;
  cfg.batch_size = 30;
  cfg.learning_rate = 1e-3;
  const TrainResult tuned = fineTune(result_->model, real, cfg);
  std::vector<int> all(static_cast<size_t>(real.size()));
  std::iota(all.begin(), all.end(), 0);
  // The base model, given the right PB for each state, still misses the offset.
  TbnpbModel base_relabelled = result_->model;
  for (auto& l : base_relabelled.pbTable().labels) l = "real_" + l;
  const double base_err = meanTipError(base_relabelled, real, all);
  std::printf("fine-tuning: base %.4f m, tuned %.4f m\n", base_err, tuned.final_train_error);
  EXPECT_GT(base_err, 0.015);
  EXPECT_LT(tuned.final_train_error, 0.6 * base_err) << "fine-tuning did not adapt";
}

TEST_F(Training, PbOnlyEpochsLeaveWAsItWas) {
  const Dataset real = realRobotData();
  TrainerConfig cfg = smallConfig();
  cfg.epochs = 20;
  cfg.batch_size = 30;
  cfg.pb_only_epochs = 20;  // every epoch: only p moves
  const TrainResult r = fineTune(result_->model, real, cfg);
  for (size_t l = 0; l < r.model.network().weights().size(); ++l) {
    EXPECT_EQ(r.model.network().weights()[l], result_->model.network().weights()[l]) << "layer " << l;
    EXPECT_EQ(r.model.network().biases()[l], result_->model.network().biases()[l]) << "layer " << l;
  }
  EXPECT_GT(r.model.pbTable().values.cwiseAbs().maxCoeff(), 0.01) << "p did not move";
  // and p did the fitting: the error is well below that of the start (every p at 0)
  TbnpbModel at_zero = r.model;
  at_zero.pbTable().values.setZero();
  std::vector<int> all(static_cast<size_t>(real.size()));
  std::iota(all.begin(), all.end(), 0);
  const double start_err = meanTipError(at_zero, real, all), end_err = meanTipError(r.model, real, all);
  std::printf("p only: %.4f m at p = 0 -> %.4f m\n", start_err, end_err);
  EXPECT_LT(end_err, 0.5 * start_err);
  cfg.pb_only_epochs = 21;
  EXPECT_THROW(fineTune(result_->model, real, cfg), std::invalid_argument);
}

TEST(Trainer, RefusesBadConfigAndData) {
  TrainerConfig c;
  c.epochs = 0;
  EXPECT_THROW(train(makeData(2, 1), c), std::invalid_argument);
  c = TrainerConfig();
  c.learning_rate = NAN;
  EXPECT_THROW(train(makeData(2, 1), c), std::invalid_argument);
  EXPECT_THROW(train(Dataset(), TrainerConfig()), std::invalid_argument);
  EXPECT_THROW(fineTune(TbnpbModel(), makeData(2, 1), TrainerConfig()), std::invalid_argument);
}

TEST(Trainer, DeterministicGivenSeed) {
  TrainerConfig c = smallConfig();
  c.epochs = 3;
  c.hidden_units = 16;
  const Dataset d = makeData(20, 3);
  const TrainResult a = train(d, c), b = train(d, c);
  EXPECT_EQ(a.model.network().weights()[0], b.model.network().weights()[0]);
  EXPECT_EQ(a.model.pbTable().values, b.model.pbTable().values);
  c.seed = 6;
  EXPECT_NE(train(d, c).model.pbTable().values, a.model.pbTable().values);
}

TEST(Trainer, ValidationSplitAndCallbackStop) {
  TrainerConfig c = smallConfig();
  c.epochs = 50;
  c.hidden_units = 16;
  c.validation_fraction = 0.2;
  int calls = 0;
  const TrainResult r = train(makeData(30, 4), c, [&](const EpochReport& e) {
    EXPECT_FALSE(std::isnan(e.validation_error));
    return ++calls < 5;
  });
  EXPECT_TRUE(r.stopped);
  EXPECT_EQ(r.curve.size(), 5u);
  EXPECT_FALSE(std::isnan(r.final_validation_error));
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
