#include "tbnpb_core/mlp.h"

#include <cmath>
#include <random>
#include <stdexcept>

namespace tbnpb {
namespace {
// The core chooses its own threads (the trainer and the updater split batches over two); Eigen's
// own parallel products would fork and join for every matrix product, which costs more than it
// gains at these sizes and stalls badly when other processes share the cores.
const bool kEigenSingleThreaded = [] {
  Eigen::setNbThreads(1);
  return true;
}();
}  // namespace

std::string activationName(Activation a) {
  switch (a) {
    case Activation::kTanh:
      return "tanh";
  }
  return "unknown";
}

Activation activationFromName(const std::string& name) {
  if (name == "tanh") return Activation::kTanh;
  throw std::invalid_argument("unknown activation '" + name + "' (known: tanh)");
}

void MlpGradients::setZero() {
  for (auto& w : weights) w.setZero();
  for (auto& b : biases) b.setZero();
}

Mlp::Mlp(const std::vector<int>& layer_sizes, Activation activation) : sizes_(layer_sizes), activation_(activation) {
  if (sizes_.size() < 2) throw std::invalid_argument("a network needs at least an input and an output layer");
  for (int s : sizes_) {
    if (s <= 0) throw std::invalid_argument("every layer needs at least one unit (got " + std::to_string(s) + ")");
  }
  for (size_t l = 0; l + 1 < sizes_.size(); ++l) {
    weights_.emplace_back(Matrix::Zero(sizes_[l + 1], sizes_[l]));
    biases_.emplace_back(Vector::Zero(sizes_[l + 1]));
  }
}

void Mlp::initialize(uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (size_t l = 0; l < weights_.size(); ++l) {
    const double bound = 1.0 / std::sqrt(static_cast<double>(sizes_[l]));
    std::uniform_real_distribution<double> dist(-bound, bound);
    for (Eigen::Index i = 0; i < weights_[l].size(); ++i) weights_[l].data()[i] = static_cast<Scalar>(dist(rng));
    for (Eigen::Index i = 0; i < biases_[l].size(); ++i) biases_[l][i] = static_cast<Scalar>(dist(rng));
  }
}

size_t Mlp::numParameters() const {
  size_t n = 0;
  for (size_t l = 0; l < weights_.size(); ++l) n += static_cast<size_t>(weights_[l].size() + biases_[l].size());
  return n;
}

MlpGradients Mlp::zeroGradients() const {
  MlpGradients g;
  for (size_t l = 0; l < weights_.size(); ++l) {
    g.weights.emplace_back(Matrix::Zero(weights_[l].rows(), weights_[l].cols()));
    g.biases.emplace_back(Vector::Zero(biases_[l].size()));
  }
  return g;
}

void Mlp::forward(const Eigen::Ref<const Matrix>& x, MlpWorkspace& ws) const {
  if (x.rows() != inputSize()) {
    throw std::invalid_argument("network input has " + std::to_string(x.rows()) + " rows, expected " +
                                std::to_string(inputSize()));
  }
  const int n_layers = numLayers();
  ws.activations.resize(static_cast<size_t>(n_layers) + 1);
  ws.activations[0] = x;
  for (int l = 0; l < n_layers; ++l) {
    Matrix& out = ws.activations[static_cast<size_t>(l) + 1];
    out.noalias() = weights_[static_cast<size_t>(l)] * ws.activations[static_cast<size_t>(l)];
    out.colwise() += biases_[static_cast<size_t>(l)];
    if (l + 1 < n_layers) out = out.array().tanh();
  }
}

Matrix Mlp::forward(const Eigen::Ref<const Matrix>& x) const {
  MlpWorkspace ws;
  forward(x, ws);
  return std::move(ws.activations.back());
}

void Mlp::backward(MlpWorkspace& ws, const Eigen::Ref<const Matrix>& dy, MlpGradients* grads, Matrix* dx) const {
  const int n_layers = numLayers();
  if (ws.activations.size() != static_cast<size_t>(n_layers) + 1) {
    throw std::logic_error("Mlp::backward called without a forward pass");
  }
  const Eigen::Index n = ws.activations[0].cols();
  if (dy.rows() != outputSize() || dy.cols() != n) {
    throw std::invalid_argument("output gradient is " + std::to_string(dy.rows()) + "x" + std::to_string(dy.cols()) +
                                ", expected " + std::to_string(outputSize()) + "x" + std::to_string(n));
  }
  if (!grads && !dx) return;
  ws.delta = dy;
  for (int l = n_layers - 1; l >= 0; --l) {
    const size_t li = static_cast<size_t>(l);
    if (grads) {
      grads->weights[li].noalias() = ws.delta * ws.activations[li].transpose();
      grads->biases[li] = ws.delta.rowwise().sum();
    }
    if (l == 0 && !dx) break;
    ws.delta_prev.noalias() = weights_[li].transpose() * ws.delta;
    if (l > 0) {
      // tanh'(z) = 1 - tanh(z)^2, from the stored activation
      ws.delta_prev.array() *= (Scalar(1) - ws.activations[li].array().square());
    }
    ws.delta.swap(ws.delta_prev);
  }
  if (dx) *dx = ws.delta;
}

Matrix Mlp::jacobian(const Eigen::Ref<const Vector>& x) const {
  // One forward pass of the single sample, then a backward pass seeded with the identity (one
  // column per output). The backward products have only outputSize() (3) columns: one
  // matrix-vector product per column beats a packed matrix-matrix product there.
  MlpWorkspace ws;
  forward(x, ws);
  const int n_layers = numLayers();
  Matrix delta = Matrix::Identity(outputSize(), outputSize()), prev;
  for (int l = n_layers - 1; l >= 0; --l) {
    const size_t li = static_cast<size_t>(l);
    prev.resize(weights_[li].cols(), delta.cols());
    for (Eigen::Index c = 0; c < delta.cols(); ++c) prev.col(c).noalias() = weights_[li].transpose() * delta.col(c);
    if (l > 0) prev.array().colwise() *= (Scalar(1) - ws.activations[li].col(0).array().square());
    delta.swap(prev);
  }
  return delta.transpose();
}

}  // namespace tbnpb
