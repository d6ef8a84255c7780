// The TBNPB model x_tool = h(u, p): a network on normalised [u; p] with a denormalised tip
// output, the PB table of the trained grasping states, and what describes them.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "tbnpb_core/mlp.h"
#include "tbnpb_core/types.h"

namespace tbnpb {

// The trained grasping states: one PB vector p_k (a column) per label.
struct PbTable {
  std::vector<std::string> labels;
  MatrixD values;  // dim_p x K

  int size() const { return static_cast<int>(labels.size()); }
  // Index of a label, or -1.
  int find(const std::string& label) const;
  // Index of the p_k nearest to p (Euclidean) and its distance; -1 and NaN when empty.
  std::pair<int, double> nearest(const Eigen::Ref<const VectorD>& p) const;
};

// Affine normalisation: network input = (in - mean) / std, tip = out * std + mean.
struct Normalization {
  VectorD input_mean, input_std;    // dim_u + dim_p (p entries are 0 / 1: p is already unitless)
  VectorD output_mean, output_std;  // 3
};

// The paper's default: input dim(u) + dim(p), five hidden layers of 300, output 3.
std::vector<int> defaultLayerSizes(int dim_u, int dim_p, int hidden_units = 300, int hidden_layers = 5);

class TbnpbModel {
 public:
  TbnpbModel() = default;
  // A model with the given layers; layer_sizes.front() must be dim_u + dim_p and
  // layer_sizes.back() 3. Normalisation starts at identity, the PB table empty.
  TbnpbModel(int dim_u, int dim_p, const std::vector<int>& layer_sizes);

  int dimU() const { return dim_u_; }
  int dimP() const { return dim_p_; }
  bool empty() const { return dim_u_ == 0; }

  // Estimated tip [m] for one command and PB. Throws std::invalid_argument on wrong sizes or
  // non-finite values.
  VectorD estimate(const Eigen::Ref<const VectorD>& u, const Eigen::Ref<const VectorD>& p) const;
  // Tip and dx/du (3 x dim_u) [m/rad].
  VectorD estimate(const Eigen::Ref<const VectorD>& u, const Eigen::Ref<const VectorD>& p, MatrixD* jacobian_u) const;
  // Tip, dx/du (3 x dim_u) [m/rad] and dx/dp (3 x dim_p) [m per unit of p]; either may be null.
  VectorD estimate(const Eigen::Ref<const VectorD>& u, const Eigen::Ref<const VectorD>& p, MatrixD* jacobian_u,
                   MatrixD* jacobian_p) const;
  // Tip at (u, p) and the gradient dL/du of a loss of the tip, by one backward pass: `dloss`
  // maps the tip [m] to dL/dtip. Cheaper than the Jacobian when only dL/du is needed.
  VectorD gradientU(const Eigen::Ref<const VectorD>& u, const Eigen::Ref<const VectorD>& p,
                    const std::function<VectorD(const VectorD&)>& dloss, VectorD* tip) const;
  // Tips of a batch: U (dim_u x N), P (dim_p x N) -> 3 x N [m].
  MatrixD estimateBatch(const Eigen::Ref<const MatrixD>& U, const Eigen::Ref<const MatrixD>& P) const;

  // Network input of a batch: normalised u rows, then p rows.
  Matrix networkInput(const Eigen::Ref<const MatrixD>& U, const Eigen::Ref<const MatrixD>& P) const;
  // Normalised network target for tips X (3 x N) and back.
  Matrix normalizeOutput(const Eigen::Ref<const MatrixD>& X) const;
  MatrixD denormalizeOutput(const Eigen::Ref<const Matrix>& Y) const;

  // Sets the normalisation from training commands U (dim_u x N) and tips X (3 x N): mean and
  // standard deviation per row (a constant row gets std 1).
  void fitNormalization(const Eigen::Ref<const MatrixD>& U, const Eigen::Ref<const MatrixD>& X);

  Mlp& network() { return net_; }
  const Mlp& network() const { return net_; }
  Normalization& normalization() { return norm_; }
  const Normalization& normalization() const { return norm_; }
  PbTable& pbTable() { return pb_; }
  const PbTable& pbTable() const { return pb_; }

  // Joint names of u and the frame of the tips (set by whoever trains the model).
  std::vector<std::string> joint_names;
  std::string frame_id = "base_link";
  // Free-form training metadata (dataset, epochs, seed, final loss, date...).
  std::map<std::string, std::string> metadata;

  // Checks every size and value for consistency; returns an empty string when the model is
  // usable, else a sentence saying what is wrong.
  std::string validate() const;

 private:
  void checkInputs(const Eigen::Ref<const VectorD>& u, const Eigen::Ref<const VectorD>& p) const;

  int dim_u_ = 0;
  int dim_p_ = 0;
  Mlp net_;
  Normalization norm_;
  PbTable pb_;
};

}  // namespace tbnpb
