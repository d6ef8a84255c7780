// What the PR2 simulator's gtests share: the robot model of the URDF (TBNPB_SIM_URDF), parsed
// once, and stepping a simulation for a time.
#pragma once

#include "tbnpb_sim/pr2_sim.h"

namespace tbnpb_sim_test {

inline const tbnpb_sim::RobotModel& pr2Model() {
  static const tbnpb_sim::RobotModel m = tbnpb_sim::RobotModel::fromFile(TBNPB_SIM_URDF);
  return m;
}

// Steps `sim` for `seconds` of simulated time (whole steps, rounded down).
inline void run(tbnpb_sim::Pr2Sim& sim, double seconds) {
  const int n = static_cast<int>(seconds / sim.params().dt);
  for (int i = 0; i < n; ++i) sim.step();
}

}  // namespace tbnpb_sim_test
