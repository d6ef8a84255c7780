// Offline training of W and the PB table together (Adam), and the method's second stage:
// fine-tuning (keep W, a new PB table at 0 for the new dataset's states, train again).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "tbnpb_core/dataset.h"
#include "tbnpb_core/model.h"

namespace tbnpb {

enum class LrSchedule { kConstant, kCosine };
std::string scheduleName(LrSchedule s);
LrSchedule scheduleFromName(const std::string& name);  // throws std::invalid_argument

struct TrainerConfig {
  // Network shape (used when training from scratch).
  int dim_p = 2;
  int hidden_units = 300;
  int hidden_layers = 5;
  // Optimisation. The defaults are the measured best on the PR2 + duster data (see the
  // README of tbnpb_learning); the paper's own settings are epochs 300, constant 1e-3.
  int epochs = 600;
  int batch_size = 300;
  double learning_rate = 1e-3;
  LrSchedule schedule = LrSchedule::kCosine;
  double final_lr_fraction = 0.01;  // cosine: the rate decays from lr to lr * this
  double adam_beta1 = 0.9;
  double adam_beta2 = 0.999;
  double adam_epsilon = 1e-8;
  double validation_fraction = 0.0;  // held out at random (seeded), 0 = none
  // The first this many of the epochs train the PB table only, with W fixed (then both). For
  // fine-tuning: the new PB table first finds its place in the trained model's PB space
  // before the weights move. 0 = the paper's joint training from the start.
  int pb_only_epochs = 0;
  uint64_t seed = 1;

  // Returns an empty string when usable, else what is wrong.
  std::string validate() const;
};

struct EpochReport {
  int epoch = 0;  // 1-based
  int epochs = 0;
  double learning_rate = 0;
  double train_error = 0;       // mean tip error of the epoch's batches, before each step [m]
  double validation_error = 0;  // mean tip error on the held-out samples [m]; NaN without
  double seconds = 0;           // since training started
};

struct TrainResult {
  TbnpbModel model;
  std::vector<EpochReport> curve;
  double final_train_error = 0;  // mean tip error over all training samples after training [m]
  double final_validation_error = 0;
  bool stopped = false;  // the callback asked to stop
};

// Called after each epoch; return false to stop (the result then has stopped = true).
using EpochCallback = std::function<bool(const EpochReport&)>;

// Trains a new model on `data`: normalisation from the data, weights initialised from the
// seed, one PB vector per label initialised to 0. Throws std::invalid_argument on bad config
// or data.
TrainResult train(const Dataset& data, const TrainerConfig& config, const EpochCallback& callback = nullptr);

// Fine-tuning: starts from `base` (its W and normalisation), a new PB table at 0 with the
// labels of `data`, and trains W and p again. data must have base's dim(u).
TrainResult fineTune(const TbnpbModel& base, const Dataset& data, const TrainerConfig& config,
                     const EpochCallback& callback = nullptr);

// Mean Euclidean tip error [m] of `model` on samples `idx` of `data`, each with the PB of its
// label (labels unknown to the model are an error).
double meanTipError(const TbnpbModel& model, const Dataset& data, const std::vector<int>& idx);

}  // namespace tbnpb
