// rosrun tbnpb_learning train: trains (or fine-tunes) a TBNPB model from CSV / bag datasets.
// No ROS master is needed.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "tbnpb_core/model_io.h"
#include "tbnpb_core/trainer.h"
#include "tbnpb_learning/bag_io.h"
#include "tbnpb_learning/plot.h"

using namespace tbnpb;

namespace {

const char* kHelp =
    R"(usage: rosrun tbnpb_learning train --data D.csv|D.bag [--data MORE ...] --out MODEL.tbnpb [options]

Trains x_tool = h(u, p): the network and one parametric bias (PB) per grasp label of the data,
from scratch or (--fine-tune-from) keeping the weights of a trained model with a new PB table
at 0 (the method's second stage). Writes MODEL.tbnpb, MODEL.loss.png (error per epoch) and
MODEL.pb.png (the PB table, PCA to 2-D) next to it. Files are written atomically.

  --data PATH           dataset: CSV (header grasp,u0..,x,y,z) or bag of tbnpb_msgs/ToolTipSample;
                        repeat to train on several
  --out PATH            model file to write
  --epochs N            epochs (default 600)
  --batch N             batch size (default 300; the paper's real-robot stage used 30)
  --lr X                Adam learning rate (default 1e-3)
  --schedule NAME       cosine (default: decays to lr/100, measured best) or constant (the paper's)
  --seed N              initialisation and shuffling seed (default 1)
  --validation F        hold out this fraction of the samples (default 0)
  --pb-only-epochs N    the first N of the epochs train only the PB table, W fixed (default 0)
  --dim-p N             PB dimension (default 2)
  --hidden-units N      units per hidden layer (default 300)
  --hidden-layers N     hidden layers (default 5)
  --fine-tune-from M    keep the weights and normalisation of model M, new PB table at 0
  --joint-names LIST    joint names of u, comma separated (bags carry them; CSV files do not)
  --frame NAME          frame of the tips (default: the bag's frame, else base_link)
  --quiet               no progress bar
  --help                this text

The paper's settings: --epochs 300 --schedule constant --lr 1e-3 (simulation, batch 300);
fine-tuning on real data: --fine-tune-from sim.tbnpb --epochs 100 --batch 30.
)";

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr, "train: %s\n(train --help explains every flag)\n", why.c_str());
  std::exit(2);
}

double number(const char* flag, const char* v) {
  char* end = nullptr;
  const double d = std::strtod(v, &end);
  if (!v[0] || *end || !std::isfinite(d)) usage(std::string(flag) + " needs a number, got '" + v + "'");
  return d;
}

int integer(const char* flag, const char* v) {
  const double d = number(flag, v);
  if (d != std::floor(d) || d < 0 || d > 1e9) usage(std::string(flag) + " needs a whole number >= 0, got '" + v + "'");
  return static_cast<int>(d);
}

std::string stem(const std::string& out) {
  const size_t dot = out.rfind('.');
  const size_t slash = out.rfind('/');
  return (dot != std::string::npos && (slash == std::string::npos || dot > slash)) ? out.substr(0, dot) : out;
}

std::string clock(double s) {
  char b[32];
  const int t = static_cast<int>(s + 0.5);
  std::snprintf(b, sizeof(b), "%d:%02d", t / 60, t % 60);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> data_paths;
  std::string out, fine_tune_from, joint_names, frame;
  TrainerConfig cfg;
  bool quiet = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::fputs(kHelp, stdout);
      return 0;
    }
    if (a == "--quiet") {
      quiet = true;
      continue;
    }
    if (i + 1 >= argc) usage(a + " needs a value");
    const char* v = argv[++i];
    if (a == "--data")
      data_paths.push_back(v);
    else if (a == "--out")
      out = v;
    else if (a == "--epochs")
      cfg.epochs = integer("--epochs", v);
    else if (a == "--batch")
      cfg.batch_size = integer("--batch", v);
    else if (a == "--lr")
      cfg.learning_rate = number("--lr", v);
    else if (a == "--seed")
      cfg.seed = static_cast<uint64_t>(integer("--seed", v));
    else if (a == "--validation")
      cfg.validation_fraction = number("--validation", v);
    else if (a == "--pb-only-epochs")
      cfg.pb_only_epochs = integer("--pb-only-epochs", v);
    else if (a == "--dim-p")
      cfg.dim_p = integer("--dim-p", v);
    else if (a == "--hidden-units")
      cfg.hidden_units = integer("--hidden-units", v);
    else if (a == "--hidden-layers")
      cfg.hidden_layers = integer("--hidden-layers", v);
    else if (a == "--fine-tune-from")
      fine_tune_from = v;
    else if (a == "--joint-names")
      joint_names = v;
    else if (a == "--frame")
      frame = v;
    else if (a == "--schedule") {
      try {
        cfg.schedule = scheduleFromName(v);
      } catch (const std::invalid_argument& e) {
        usage(e.what());
      }
    } else {
      usage("unknown flag " + a);
    }
  }
  if (data_paths.empty()) usage("--data is required");
  if (out.empty()) usage("--out is required");
  const std::string why = cfg.validate();
  if (!why.empty()) usage(why);

  try {
    Dataset data;
    for (const auto& p : data_paths) {
      const Dataset d = readDataset(p);
      if (data.size() > 0 && d.dimU() != data.dimU()) {
        throw DatasetError(p + " has dim(u) = " + std::to_string(d.dimU()) + ", the other datasets " +
                           std::to_string(data.dimU()));
      }
      data.append(d);
    }
    if (!joint_names.empty()) {
      data.joint_names.clear();
      std::stringstream names(joint_names);
      std::string n;
      while (std::getline(names, n, ',')) data.joint_names.push_back(n);
      if (static_cast<int>(data.joint_names.size()) != data.dimU()) {
        usage("--joint-names has " + std::to_string(data.joint_names.size()) +
              " names for dim(u) = " + std::to_string(data.dimU()));
      }
    }
    if (!frame.empty()) data.frame_id = frame;
    std::fprintf(stderr, "train: %d samples, dim(u) %d, %zu grasping states from %zu file(s)\n", data.size(),
                 data.dimU(), data.labels.size(), data_paths.size());
    const bool tty = isatty(STDERR_FILENO);
    int last_decile = -1;
    auto progress = [&](const EpochReport& e) {
      if (quiet) return true;
      const double eta = e.seconds / e.epoch * (e.epochs - e.epoch);
      char line[200];
      const int width = 30, filled = width * e.epoch / e.epochs;
      std::snprintf(line, sizeof(line), "[%.*s%.*s] epoch %d/%d  error %.1f mm%s  lr %.2g  left %s", filled,
                    "##############################", width - filled, "..............................", e.epoch,
                    e.epochs, e.train_error * 1e3,
                    std::isnan(e.validation_error)
                        ? ""
                        : ("  val " + std::to_string(e.validation_error * 1e3).substr(0, 5) + " mm").c_str(),
                    e.learning_rate, clock(eta).c_str());
      if (tty) {
        std::fprintf(stderr, "\r%s", line);
      } else if (10 * e.epoch / e.epochs != last_decile) {
        last_decile = 10 * e.epoch / e.epochs;
        std::fprintf(stderr, "%s\n", line);
      }
      return true;
    };
    TrainResult r;
    if (fine_tune_from.empty()) {
      r = train(data, cfg, progress);
    } else {
      const TbnpbModel base = loadModel(fine_tune_from);
      r = fineTune(base, data, cfg, progress);
      r.model.metadata["fine_tuned_from"] = fine_tune_from;
    }
    if (tty && !quiet) std::fputc('\n', stderr);
    auto& md = r.model.metadata;
    std::string datasets;
    for (const auto& p : data_paths) datasets += (datasets.empty() ? "" : ",") + p;
    md["datasets"] = datasets;
    md["samples"] = std::to_string(data.size());
    md["epochs"] = std::to_string(cfg.epochs);
    if (cfg.pb_only_epochs > 0) md["pb_only_epochs"] = std::to_string(cfg.pb_only_epochs);
    md["batch_size"] = std::to_string(cfg.batch_size);
    md["learning_rate"] = std::to_string(cfg.learning_rate);
    md["schedule"] = scheduleName(cfg.schedule);
    md["seed"] = std::to_string(cfg.seed);
    md["final_train_error_m"] = std::to_string(r.final_train_error);
    const std::time_t now = std::time(nullptr);
    char date[32];
    std::strftime(date, sizeof(date), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
    md["trained_at"] = date;
    saveModel(r.model, out);
    const std::string base = stem(out);
    plotLossCurve(r.curve, base + ".loss.png");
    plotPbTable(r.model.pbTable(), base + ".pb.png");
    std::printf("train: wrote %s (mean training error %.1f mm", out.c_str(), r.final_train_error * 1e3);
    if (!std::isnan(r.final_validation_error)) std::printf(", validation %.1f mm", r.final_validation_error * 1e3);
    std::printf("), %s.loss.png, %s.pb.png\n", base.c_str(), base.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "train: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
