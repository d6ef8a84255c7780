// A fully connected network with tanh hidden layers and a linear output layer, evaluated on a
// batch (one sample per column), with backpropagation to its weights and to its input.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tbnpb_core/types.h"

namespace tbnpb {

enum class Activation { kTanh };
std::string activationName(Activation a);
Activation activationFromName(const std::string& name);  // throws std::invalid_argument

// Gradients of a loss with respect to every weight and bias, shaped like the network's.
struct MlpGradients {
  std::vector<Matrix> weights;
  std::vector<Vector> biases;
  void setZero();
};

// Activations of one forward pass, kept for the backward pass.
struct MlpWorkspace {
  std::vector<Matrix> activations;  // activations[0] = input, activations.back() = output
  Matrix delta, delta_prev;         // scratch of the backward pass
};

class Mlp {
 public:
  Mlp() = default;
  // layer_sizes: units from input to output, at least {in, out}. Throws std::invalid_argument.
  explicit Mlp(const std::vector<int>& layer_sizes, Activation activation = Activation::kTanh);

  // Weights and biases uniform in +-1/sqrt(fan_in) (the usual default for tanh layers),
  // deterministic for a seed.
  void initialize(uint64_t seed);

  int inputSize() const { return sizes_.front(); }
  int outputSize() const { return sizes_.back(); }
  int numLayers() const { return static_cast<int>(weights_.size()); }
  const std::vector<int>& layerSizes() const { return sizes_; }
  Activation activation() const { return activation_; }
  size_t numParameters() const;

  // Forward pass of a batch x (inputSize x N); the output is ws.activations.back().
  void forward(const Eigen::Ref<const Matrix>& x, MlpWorkspace& ws) const;
  Matrix forward(const Eigen::Ref<const Matrix>& x) const;

  // Backward pass from dL/dy (outputSize x N) of the last forward(ws). Writes the weight
  // gradients when grads != nullptr (summed over the batch) and dL/dx (inputSize x N) when
  // dx != nullptr. Either may be null; with both null it does nothing.
  void backward(MlpWorkspace& ws, const Eigen::Ref<const Matrix>& dy, MlpGradients* grads, Matrix* dx) const;

  // dy/dx of one sample (outputSize x inputSize).
  Matrix jacobian(const Eigen::Ref<const Vector>& x) const;

  std::vector<Matrix>& weights() { return weights_; }
  const std::vector<Matrix>& weights() const { return weights_; }
  std::vector<Vector>& biases() { return biases_; }
  const std::vector<Vector>& biases() const { return biases_; }
  MlpGradients zeroGradients() const;

 private:
  std::vector<int> sizes_;
  Activation activation_ = Activation::kTanh;
  std::vector<Matrix> weights_;  // weights_[l]: sizes_[l+1] x sizes_[l]
  std::vector<Vector> biases_;
};

}  // namespace tbnpb
