// The online updater's settings from their dynamic_reconfigure form (cfg/Updater.cfg): the one
// conversion the learning node (its parameters and its reconfigure callback) and the replay tool
// share. Header-only; needs the generated tbnpb_learning/UpdaterConfig.h, no roscpp.
#pragma once

#include <tbnpb_learning/UpdaterConfig.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "tbnpb_core/updater.h"

namespace tbnpb {

// Throws std::invalid_argument with the updater's sentence when the values are inconsistent.
inline UpdaterConfig updaterFromReconfigure(const tbnpb_learning::UpdaterConfig& c) {
  UpdaterConfig u;
  u.enabled = c.enabled;
  u.c_collect = c.c_collect_deg * M_PI / 180.0;
  u.n_thre = c.n_thre;
  u.n_max = c.n_max;
  u.n_epoch = c.n_epoch;
  u.lr_p = c.lr_p;
  u.lr_w = c.lr_w;
  u.momentum = c.momentum;
  u.mode = updateModeFromName(c.mode);
  u.gn_iterations = c.gn_iterations;
  u.gn_damping = c.gn_damping;
  u.gn_max_step = c.gn_max_step;
  u.gn_margin = c.gn_margin;
  u.gn_min_samples = c.gn_min_samples;
  u.change_detection = c.change_detection;
  u.change_floor = c.change_floor;
  u.change_drift = c.change_drift;
  u.change_threshold = c.change_threshold;
  u.change_window = c.change_window;
  const std::string why = u.validate();
  if (!why.empty()) throw std::invalid_argument(why);
  return u;
}

}  // namespace tbnpb
