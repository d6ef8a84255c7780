// In-process timings of libtbnpb_core for the paper's PR2 configuration: dim(u) 7, dim(p) 2,
// K 9 grasping states, 9000 samples, batch 300, 9-300x5-3 tanh network. Prints one JSON object.
//
//   bench_core [--epochs N] [--updates N] [--estimates N] [--save MODEL]   (--save: the trained model, for the
//                                                                          service round-trip measurement)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "tbnpb_core/kinematic_duster.h"
#include "tbnpb_core/model_io.h"
#include "tbnpb_core/trainer.h"
#include "tbnpb_core/updater.h"
#include "tbnpb_core_test/pr2_duster_arm.h"

using namespace tbnpb;
using Clock = std::chrono::steady_clock;

namespace {

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size() - 1) + 0.5));
  return v[i];
}

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

int main(int argc, char** argv) {
  int epochs = 5, updates = 300, estimates = 2000;
  std::string save;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--epochs")) epochs = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--updates")) updates = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--estimates")) estimates = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--save")) save = argv[i + 1];
  }
  const Dataset data = kinematicDusterDataset(tbnpb_core_test::analyticPr2DusterArm(), {0.3, 0.5, 0.7},
                                              {0.0, M_PI / 6, M_PI / 3}, 1000, 1);

  // Training: seconds per epoch, median over the epochs after the first.
  TrainerConfig cfg;
  cfg.epochs = epochs + 1;
  std::vector<double> epoch_s;
  double last = 0;
  const TrainResult r = train(data, cfg, [&](const EpochReport& e) {
    if (e.epoch > 1) epoch_s.push_back(e.seconds - last);
    last = e.seconds;
    return true;
  });

  if (!save.empty()) saveModel(r.model, save);

  // Online update: 20 buffered samples, N_epoch 3 steps of momentum SGD on p.
  GraspingStateUpdater upd(r.model, VectorD::Zero(2));
  for (int i = 0; i < 20; ++i) upd.add(data.U.col(i * 450), data.X.col(i * 450));
  std::vector<double> update_s;
  for (int i = 0; i < updates; ++i) {
    const auto t = Clock::now();
    upd.update();
    update_s.push_back(since(t));
  }

  // The same with the plain forward/backward of Mlp (the reference the fast path is tested against).
  GraspingStateUpdater reference(r.model, VectorD::Zero(2));
  reference.useReferencePUpdate(true);
  for (int i = 0; i < 20; ++i) reference.add(data.U.col(i * 450), data.X.col(i * 450));
  std::vector<double> reference_s;
  for (int i = 0; i < updates; ++i) {
    const auto t = Clock::now();
    reference.update();
    reference_s.push_back(since(t));
  }

  // The same as samples arrive online: one new sample (the oldest dropped) before each update,
  // timed without the add; for the paper's mode and for gauss_newton (its default iterations).
  auto timeOnline = [&](const UpdaterConfig& config) {
    GraspingStateUpdater online(r.model, VectorD::Zero(2), config);
    for (int i = 0; i < 20; ++i) online.add(data.U.col(i * 450), data.X.col(i * 450));
    std::vector<double> s;
    for (int i = 0; i < updates; ++i) {
      const int j = (20 + i) * 450 % data.size() + i % 450;
      online.add(data.U.col(j), data.X.col(j));
      const auto t = Clock::now();
      online.update();
      s.push_back(since(t));
    }
    return s;
  };
  const std::vector<double> online_s = timeOnline(UpdaterConfig());
  UpdaterConfig gn_cfg;
  gn_cfg.mode = UpdateMode::kGaussNewton;
  const std::vector<double> gn_s = timeOnline(gn_cfg);

  // Estimate h(u, p) of one command, and with dx/du.
  std::vector<double> est_s, jac_s;
  VectorD p = r.model.pbTable().values.col(4);
  MatrixD jac;
  double sink = 0;
  for (int i = 0; i < estimates; ++i) {
    const VectorD u = data.U.col(i % data.size());
    auto t = Clock::now();
    sink += r.model.estimate(u, p)[0];
    est_s.push_back(since(t));
    t = Clock::now();
    sink += r.model.estimate(u, p, &jac)[1];
    jac_s.push_back(since(t));
  }
  std::printf(
      "{\"train_epoch_s\": %.4f, \"update_p50_ms\": %.4f, \"update_p99_ms\": %.4f, \"update_new_sample_p50_ms\": %.4f, "
      "\"update_reference_p50_ms\": %.4f, \"update_gauss_newton_p50_ms\": %.4f, \"update_gauss_newton_p99_ms\": %.4f, "
      "\"estimate_p50_us\": %.2f, \"estimate_jacobian_p50_us\": %.2f, \"samples\": %d, \"check\": %.3g}\n",
      percentile(epoch_s, 0.5), 1e3 * percentile(update_s, 0.5), 1e3 * percentile(update_s, 0.99),
      1e3 * percentile(online_s, 0.5), 1e3 * percentile(reference_s, 0.5), 1e3 * percentile(gn_s, 0.5),
      1e3 * percentile(gn_s, 0.99), 1e6 * percentile(est_s, 0.5), 1e6 * percentile(jac_s, 0.5), data.size(), sink * 0);
  return 0;
}
