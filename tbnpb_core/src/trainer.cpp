#include "tbnpb_core/trainer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>

#include <omp.h>

namespace tbnpb {

std::string scheduleName(LrSchedule s) { return s == LrSchedule::kCosine ? "cosine" : "constant"; }

LrSchedule scheduleFromName(const std::string& name) {
  if (name == "cosine") return LrSchedule::kCosine;
  if (name == "constant") return LrSchedule::kConstant;
  throw std::invalid_argument("unknown learning-rate schedule '" + name + "' (known: constant, cosine)");
}

std::string TrainerConfig::validate() const {
  if (dim_p < 0 || dim_p > 64) return "dim_p must be within 0..64";
  if (hidden_units < 1 || hidden_layers < 0) return "the network needs hidden_units >= 1 and hidden_layers >= 0";
  if (epochs < 1) return "epochs must be >= 1";
  if (batch_size < 1) return "batch_size must be >= 1";
  if (pb_only_epochs < 0 || pb_only_epochs > epochs) return "pb_only_epochs must be within 0..epochs";
  if (!(learning_rate > 0) || !std::isfinite(learning_rate)) return "learning_rate must be > 0";
  if (!(final_lr_fraction >= 0 && final_lr_fraction <= 1)) return "final_lr_fraction must be within 0..1";
  if (!(validation_fraction >= 0 && validation_fraction < 1)) return "validation_fraction must be within [0, 1)";
  if (!(adam_beta1 >= 0 && adam_beta1 < 1 && adam_beta2 >= 0 && adam_beta2 < 1 && adam_epsilon > 0)) {
    return "Adam needs 0 <= beta < 1 and epsilon > 0";
  }
  return "";
}

namespace {

// Adam over a list of parameter blocks.
class Adam {
 public:
  Adam(double b1, double b2, double eps) : b1_(b1), b2_(b2), eps_(eps) {}
  void add(Scalar* param, const Scalar* grad, Eigen::Index n) {
    blocks_.push_back({param, grad, n, Vector::Zero(n), Vector::Zero(n)});
  }
  void step(double lr) {
    ++t_;
    const double c1 = 1.0 - std::pow(b1_, t_), c2 = 1.0 - std::pow(b2_, t_);
    const Scalar step = static_cast<Scalar>(lr * std::sqrt(c2) / c1);
    const Scalar b1 = static_cast<Scalar>(b1_), b2 = static_cast<Scalar>(b2_);
    const Scalar eps = static_cast<Scalar>(eps_ * std::sqrt(c2));
    for (auto& b : blocks_) {
      Eigen::Map<Vector> p(b.param, b.n);
      Eigen::Map<const Vector> g(b.grad, b.n);
      b.m = b1 * b.m + (Scalar(1) - b1) * g;
      b.v = b2 * b.v.array() + (Scalar(1) - b2) * g.array().square();
      p.array() -= step * b.m.array() / (b.v.array().sqrt() + eps);
    }
  }

 private:
  struct Block {
    Scalar* param;
    const Scalar* grad;
    Eigen::Index n;
    Vector m, v;
  };
  double b1_, b2_, eps_;
  int t_ = 0;
  std::vector<Block> blocks_;
};

double learningRate(const TrainerConfig& c, int epoch /* 0-based */) {
  if (c.schedule == LrSchedule::kConstant || c.epochs <= 1) return c.learning_rate;
  const double lo = c.learning_rate * c.final_lr_fraction;
  const double t = static_cast<double>(epoch) / static_cast<double>(c.epochs - 1);
  return lo + 0.5 * (c.learning_rate - lo) * (1.0 + std::cos(M_PI * t));
}

TrainResult run(TbnpbModel model, const Dataset& data, const TrainerConfig& cfg, const EpochCallback& callback) {
  const int n = data.size();
  const int dim_u = model.dimU(), dim_p = model.dimP();
  // Split (seeded): the first n_val of a shuffled order are held out.
  std::mt19937_64 rng(cfg.seed ^ 0x9E3779B97F4A7C15ull);
  std::vector<int> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  const int n_val = static_cast<int>(std::floor(cfg.validation_fraction * n));
  std::vector<int> val(order.begin(), order.begin() + n_val), tr(order.begin() + n_val, order.end());
  if (tr.empty()) throw std::invalid_argument("no training samples left after the validation split");

  // Pre-normalised commands and targets; p rows are filled per batch from the PB table.
  const Matrix u_norm = model.networkInput(data.U, MatrixD::Zero(dim_p, n)).topRows(dim_u);
  const Matrix y_norm = model.normalizeOutput(data.X);
  const Eigen::Array<Scalar, 3, 1> out_std = model.normalization().output_std.cast<Scalar>().array();

  Mlp& net = model.network();
  MlpGradients grads = net.zeroGradients();
  Matrix pb = model.pbTable().values.cast<Scalar>();  // dim_p x K, trained in float like W
  Matrix pb_grad = Matrix::Zero(pb.rows(), pb.cols());
  Adam adam(cfg.adam_beta1, cfg.adam_beta2, cfg.adam_epsilon);
  for (int l = 0; l < net.numLayers(); ++l) {
    adam.add(net.weights()[l].data(), grads.weights[l].data(), net.weights()[l].size());
    adam.add(net.biases()[l].data(), grads.biases[l].data(), net.biases()[l].size());
  }
  if (pb.size() > 0) adam.add(pb.data(), pb_grad.data(), pb.size());

  struct Chunk {
    MlpWorkspace ws;
    MlpGradients grads;
    Matrix dy, dx;
  };
  std::vector<Chunk> chunk(2);
  for (auto& ch : chunk) ch.grads = net.zeroGradients();
  Matrix x_batch, y_batch;
  TrainResult result;
  const auto t0 = std::chrono::steady_clock::now();
  const int batch = std::min<int>(cfg.batch_size, static_cast<int>(tr.size()));
  for (int e = 0; e < cfg.epochs; ++e) {
    const double lr = learningRate(cfg, e);
    std::shuffle(tr.begin(), tr.end(), rng);
    double err_sum = 0;
    for (size_t start = 0; start < tr.size(); start += static_cast<size_t>(batch)) {
      const int b = static_cast<int>(std::min(tr.size() - start, static_cast<size_t>(batch)));
      x_batch.resize(dim_u + dim_p, b);
      y_batch.resize(3, b);
      for (int j = 0; j < b; ++j) {
        const int i = tr[start + static_cast<size_t>(j)];
        x_batch.col(j).head(dim_u) = u_norm.col(i);
        if (dim_p > 0) x_batch.col(j).tail(dim_p) = pb.col(data.state[static_cast<size_t>(i)]);
        y_batch.col(j) = y_norm.col(i);
      }
      // Data-parallel over two threads when the batch is large enough: each half runs forward
      // and backward single-threaded, the halves' gradients are summed (one fork per batch).
      const int chunks = (b >= 64 && omp_get_max_threads() >= 2) ? 2 : 1;
      double err[2] = {0, 0};
#pragma omp parallel for num_threads(chunks) schedule(static, 1)
      for (int c = 0; c < chunks; ++c) {
        const int begin = b * c / chunks, end = b * (c + 1) / chunks;
        Chunk& ch = chunk[static_cast<size_t>(c)];
        net.forward(x_batch.middleCols(begin, end - begin), ch.ws);
        ch.dy = ch.ws.activations.back() - y_batch.middleCols(begin, end - begin);
        err[c] = (ch.dy.array().colwise() * out_std).matrix().colwise().norm().sum();
        // MSE over every element of the batch, in normalised units
        ch.dy *= Scalar(2) / static_cast<Scalar>(3 * b);
        net.backward(ch.ws, ch.dy, &ch.grads, dim_p > 0 ? &ch.dx : nullptr);
      }
      err_sum += err[0] + err[1];
      const bool pb_only = e < cfg.pb_only_epochs;
      for (int l = 0; l < net.numLayers(); ++l) {
        if (pb_only) {  // W fixed: zero gradients leave Adam's moments, and so the weights, at rest
          grads.weights[l].setZero();
          grads.biases[l].setZero();
          continue;
        }
        grads.weights[l] = chunk[0].grads.weights[l];
        grads.biases[l] = chunk[0].grads.biases[l];
        if (chunks > 1) {
          grads.weights[l] += chunk[1].grads.weights[l];
          grads.biases[l] += chunk[1].grads.biases[l];
        }
      }
      if (dim_p > 0) {
        pb_grad.setZero();
        for (int c = 0; c < chunks; ++c) {
          const int begin = b * c / chunks, end = b * (c + 1) / chunks;
          for (int j = begin; j < end; ++j) {
            pb_grad.col(data.state[tr[start + static_cast<size_t>(j)]]) +=
                chunk[static_cast<size_t>(c)].dx.col(j - begin).tail(dim_p);
          }
        }
      }
      adam.step(lr);
    }
    EpochReport rep;
    rep.epoch = e + 1;
    rep.epochs = cfg.epochs;
    rep.learning_rate = lr;
    rep.train_error = err_sum / static_cast<double>(tr.size());
    model.pbTable().values = pb.cast<double>();
    rep.validation_error = val.empty() ? std::numeric_limits<double>::quiet_NaN() : meanTipError(model, data, val);
    rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    result.curve.push_back(rep);
    if (callback && !callback(rep)) {
      result.stopped = true;
      break;
    }
  }
  model.pbTable().values = pb.cast<double>();
  result.final_train_error = meanTipError(model, data, tr);
  result.final_validation_error =
      val.empty() ? std::numeric_limits<double>::quiet_NaN() : meanTipError(model, data, val);
  result.model = std::move(model);
  return result;
}

void checkData(const Dataset& data) {
  if (data.size() == 0) throw std::invalid_argument("the dataset is empty");
  if (data.labels.empty()) throw std::invalid_argument("the dataset has no grasp labels");
}

}  // namespace

double meanTipError(const TbnpbModel& model, const Dataset& data, const std::vector<int>& idx) {
  if (idx.empty()) return std::numeric_limits<double>::quiet_NaN();
  MatrixD U(model.dimU(), static_cast<Eigen::Index>(idx.size())), P(model.dimP(), U.cols()), X(3, U.cols());
  for (size_t j = 0; j < idx.size(); ++j) {
    const int i = idx[j];
    const int k = model.pbTable().find(data.labels[static_cast<size_t>(data.state[static_cast<size_t>(i)])]);
    if (k < 0) throw std::invalid_argument("the model has no PB for label " + data.labels[data.state[i]]);
    U.col(static_cast<Eigen::Index>(j)) = data.U.col(i);
    P.col(static_cast<Eigen::Index>(j)) = model.pbTable().values.col(k);
    X.col(static_cast<Eigen::Index>(j)) = data.X.col(i);
  }
  return (model.estimateBatch(U, P) - X).colwise().norm().mean();
}

TrainResult train(const Dataset& data, const TrainerConfig& config, const EpochCallback& callback) {
  const std::string why = config.validate();
  if (!why.empty()) throw std::invalid_argument("trainer configuration: " + why);
  checkData(data);
  TbnpbModel model(data.dimU(), config.dim_p,
                   defaultLayerSizes(data.dimU(), config.dim_p, config.hidden_units, config.hidden_layers));
  model.network().initialize(config.seed);
  model.fitNormalization(data.U, data.X);
  model.pbTable().labels = data.labels;
  model.pbTable().values = MatrixD::Zero(config.dim_p, static_cast<Eigen::Index>(data.labels.size()));
  model.joint_names = data.joint_names;
  if (!data.frame_id.empty()) model.frame_id = data.frame_id;
  return run(std::move(model), data, config, callback);
}

TrainResult fineTune(const TbnpbModel& base, const Dataset& data, const TrainerConfig& config,
                     const EpochCallback& callback) {
  const std::string why = config.validate();
  if (!why.empty()) throw std::invalid_argument("trainer configuration: " + why);
  checkData(data);
  if (base.empty()) throw std::invalid_argument("fine-tuning needs a trained model");
  if (data.dimU() != base.dimU()) {
    throw std::invalid_argument("the dataset has dim(u) = " + std::to_string(data.dimU()) +
                                ", the model to fine-tune " + std::to_string(base.dimU()));
  }
  TbnpbModel model = base;  // keeps W and the normalisation
  model.pbTable().labels = data.labels;
  model.pbTable().values = MatrixD::Zero(base.dimP(), static_cast<Eigen::Index>(data.labels.size()));
  return run(std::move(model), data, config, callback);
}

}  // namespace tbnpb
