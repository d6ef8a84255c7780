// Measures which training schedule to make the default, on the kinematic PR2 + duster model
// with the paper's network and 9000 samples (9 grasping states):
//   - mean training tip error and held-out tip error,
//   - the online update: p starts at a trained neighbour state's PB, 20 samples of the true
//     state go through the paper's updater; mean estimation error on held-out commands of the
//     true state before and after.
// Prints one table row per configuration.  schedule_study [--seed S] [--configs a,b,...]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numeric>
#include <random>
#include <sstream>
#include <string>

#include "tbnpb_core/kinematic_duster.h"
#include "tbnpb_core/trainer.h"
#include "tbnpb_core/updater.h"
#include "tbnpb_core_test/pr2_duster_arm.h"

using namespace tbnpb;

int main(int argc, char** argv) {
  uint64_t seed = 1;
  std::string configs = "constant:300,cosine:300,cosine:600";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--seed")) seed = std::strtoull(argv[i + 1], nullptr, 10);
    if (!std::strcmp(argv[i], "--configs")) configs = argv[i + 1];
  }
  const DusterArm arm = tbnpb_core_test::analyticPr2DusterArm();
  const std::vector<double> ls{0.3, 0.5, 0.7}, phis{0.0, M_PI / 6, M_PI / 3};
  const Dataset data = kinematicDusterDataset(arm, ls, phis, 1000, seed);
  const Dataset test = kinematicDusterDataset(arm, ls, phis, 100, seed + 1000);
  std::vector<int> all(static_cast<size_t>(test.size()));
  std::iota(all.begin(), all.end(), 0);

  std::printf(
      "| schedule | epochs | train error [mm] | held-out error [mm] | update: before -> after 20 samples [mm] | time "
      "[s] |\n");
  std::printf("|---|---|---|---|---|---|\n");
  std::stringstream list(configs);
  std::string item;
  while (std::getline(list, item, ',')) {
    const size_t colon = item.find(':');
    TrainerConfig cfg;
    cfg.schedule = scheduleFromName(item.substr(0, colon));
    cfg.epochs = std::atoi(item.substr(colon + 1).c_str());
    cfg.seed = seed;
    const auto t0 = std::chrono::steady_clock::now();
    const TrainResult r = train(data, cfg);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const TbnpbModel& m = r.model;

    // Online update, the paper's two grasp changes: (500, 60) -> (500, 0), (700, 30) -> (300, 30).
    double before_sum = 0, after_sum = 0;
    const std::pair<std::string, std::pair<double, double>> cases[] = {{"l500_phi60", {0.5, 0.0}},
                                                                       {"l700_phi30", {0.3, M_PI / 6}}};
    std::mt19937_64 rng(seed + 7);
    for (const auto& c : cases) {
      const VectorD p0 = m.pbTable().values.col(m.pbTable().find(c.first));
      const double l = c.second.first, phi = c.second.second;
      GraspingStateUpdater upd(m, p0);
      const Dataset stream = kinematicDusterDataset(arm, {l}, {phi}, 200, rng());
      for (int i = 0; i < stream.size() && upd.buffered() < 20; ++i) upd.offer(stream.U.col(i), stream.X.col(i));
      const Dataset held = kinematicDusterDataset(arm, {l}, {phi}, 200, rng());
      double b = 0, a = 0;
      for (int i = 0; i < held.size(); ++i) {
        b += (m.estimate(held.U.col(i), p0) - held.X.col(i)).norm();
        a += (upd.model().estimate(held.U.col(i), upd.p()) - held.X.col(i)).norm();
      }
      before_sum += b / held.size();
      after_sum += a / held.size();
    }
    std::printf("| %s | %d | %.1f | %.1f | %.1f -> %.1f | %.0f |\n", scheduleName(cfg.schedule).c_str(), cfg.epochs,
                1e3 * r.final_train_error, 1e3 * meanTipError(m, test, all), 1e3 * before_sum / 2, 1e3 * after_sum / 2,
                secs);
    std::fflush(stdout);
  }
  return 0;
}
