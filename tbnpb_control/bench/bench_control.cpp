// One control solve with the paper's settings (u 7-D, p 2-D, a 9-300x5-3 network, 10
// iterations x 30 line-search candidates), in process: p50 / p99 over many solves.
//   bench_control [--solves N] [--save MODEL]
// Prints one JSON object.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "tbnpb_control/optimizer.h"
#include "tbnpb_core/kinematic_duster.h"
#include "tbnpb_core/model_io.h"
#include "tbnpb_core/trainer.h"
#include "tbnpb_core_test/pr2_duster_arm.h"

using namespace tbnpb_control;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  int solves = 300;
  std::string save;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--solves")) solves = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--save")) save = argv[i + 1];  // the model, for the action round trip
  }
  const tbnpb::Dataset data = tbnpb::kinematicDusterDataset(tbnpb_core_test::analyticPr2DusterArm(), {0.3, 0.5, 0.7},
                                                            {0.0, M_PI / 6, M_PI / 3}, 100, 1);
  tbnpb::TrainerConfig cfg;
  cfg.epochs = 5;  // the timing does not depend on how well it is trained
  const tbnpb::TbnpbModel model = tbnpb::train(data, cfg).model;
  if (!save.empty()) tbnpb::saveModel(model, save);
  ToolTipOptimizer opt(model);
  OptimizerConfig oc;  // the paper's: 10 x 30, gamma_max 0.5
  oc.constraint = Constraint::kNearReference;
  oc.alpha = 0.3;
  oc.reference = data.U.col(0);
  double sink = 0;
  // Milliseconds per solve over the same commands and targets.
  auto timeSolves = [&](const OptimizerConfig& config) {
    std::vector<double> ms;
    for (int i = 0; i < solves; ++i) {
      const tbnpb::VectorD u = data.U.col(i % data.size());
      const Eigen::Vector3d target = data.X.col((i * 7 + 3) % data.size());
      const auto t = Clock::now();
      const OptimizerResult r = opt.solve(u, model.pbTable().values.col(4), target, config);
      ms.push_back(1e3 * std::chrono::duration<double>(Clock::now() - t).count());
      sink += r.loss;
    }
    return ms;
  };
  const std::vector<double> ms = timeSolves(oc);
  // The same solves along the Gauss-Newton direction.
  OptimizerConfig gn = oc;
  gn.direction = Direction::kGaussNewton;
  const std::vector<double> gn_ms = timeSolves(gn);
  auto pct = [](std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size() - 1) + 0.5))];
  };
  std::printf(
      "{\"solve_p50_ms\": %.3f, \"solve_p99_ms\": %.3f, \"solve_gauss_newton_p50_ms\": %.3f, "
      "\"solve_gauss_newton_p99_ms\": %.3f, \"solves\": %d, \"check\": %.3g}\n",
      pct(ms, 0.5), pct(ms, 0.99), pct(gn_ms, 0.5), pct(gn_ms, 0.99), solves, sink * 0);
  return 0;
}
