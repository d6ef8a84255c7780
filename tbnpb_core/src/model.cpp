#include "tbnpb_core/model.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace tbnpb {

int PbTable::find(const std::string& label) const {
  for (size_t k = 0; k < labels.size(); ++k) {
    if (labels[k] == label) return static_cast<int>(k);
  }
  return -1;
}

std::pair<int, double> PbTable::nearest(const Eigen::Ref<const VectorD>& p) const {
  int best = -1;
  double best_d = std::numeric_limits<double>::quiet_NaN();
  if (values.rows() != p.size()) return {best, best_d};
  for (int k = 0; k < size(); ++k) {
    const double d = (values.col(k) - p).norm();
    if (best < 0 || d < best_d) {
      best = k;
      best_d = d;
    }
  }
  return {best, best_d};
}

std::vector<int> defaultLayerSizes(int dim_u, int dim_p, int hidden_units, int hidden_layers) {
  std::vector<int> sizes{dim_u + dim_p};
  for (int i = 0; i < hidden_layers; ++i) sizes.push_back(hidden_units);
  sizes.push_back(3);
  return sizes;
}

TbnpbModel::TbnpbModel(int dim_u, int dim_p, const std::vector<int>& layer_sizes)
    : dim_u_(dim_u), dim_p_(dim_p), net_(layer_sizes) {
  if (dim_u <= 0 || dim_p < 0) throw std::invalid_argument("dim(u) must be > 0 and dim(p) >= 0");
  if (layer_sizes.front() != dim_u + dim_p) {
    throw std::invalid_argument("the input layer has " + std::to_string(layer_sizes.front()) +
                                " units, expected dim(u) + dim(p) = " + std::to_string(dim_u + dim_p));
  }
  if (layer_sizes.back() != 3) {
    throw std::invalid_argument("the output layer has " + std::to_string(layer_sizes.back()) +
                                " units, expected 3 (the tip position)");
  }
  norm_.input_mean = VectorD::Zero(dim_u + dim_p);
  norm_.input_std = VectorD::Ones(dim_u + dim_p);
  norm_.output_mean = VectorD::Zero(3);
  norm_.output_std = VectorD::Ones(3);
  pb_.values = MatrixD::Zero(dim_p, 0);
}

void TbnpbModel::checkInputs(const Eigen::Ref<const VectorD>& u, const Eigen::Ref<const VectorD>& p) const {
  if (empty()) throw std::invalid_argument("no model is loaded");
  if (u.size() != dim_u_) {
    throw std::invalid_argument("u has " + std::to_string(u.size()) +
                                " values, the model takes dim(u) = " + std::to_string(dim_u_));
  }
  if (p.size() != dim_p_) {
    throw std::invalid_argument("p has " + std::to_string(p.size()) +
                                " values, the model takes dim(p) = " + std::to_string(dim_p_));
  }
  if (!u.allFinite()) throw std::invalid_argument("u contains NaN or Inf");
  if (!p.allFinite()) throw std::invalid_argument("p contains NaN or Inf");
}

Matrix TbnpbModel::networkInput(const Eigen::Ref<const MatrixD>& U, const Eigen::Ref<const MatrixD>& P) const {
  Matrix in(dim_u_ + dim_p_, U.cols());
  in.topRows(dim_u_) =
      ((U.colwise() - norm_.input_mean.head(dim_u_)).array().colwise() / norm_.input_std.head(dim_u_).array())
          .cast<Scalar>();
  if (dim_p_ > 0) {
    in.bottomRows(dim_p_) =
        ((P.colwise() - norm_.input_mean.tail(dim_p_)).array().colwise() / norm_.input_std.tail(dim_p_).array())
            .cast<Scalar>();
  }
  return in;
}

Matrix TbnpbModel::normalizeOutput(const Eigen::Ref<const MatrixD>& X) const {
  return ((X.colwise() - norm_.output_mean).array().colwise() / norm_.output_std.array()).cast<Scalar>();
}

MatrixD TbnpbModel::denormalizeOutput(const Eigen::Ref<const Matrix>& Y) const {
  return (Y.cast<double>().array().colwise() * norm_.output_std.array()).colwise() + norm_.output_mean.array();
}

VectorD TbnpbModel::estimate(const Eigen::Ref<const VectorD>& u, const Eigen::Ref<const VectorD>& p) const {
  checkInputs(u, p);
  return denormalizeOutput(net_.forward(networkInput(u, p)));
}

VectorD TbnpbModel::estimate(const Eigen::Ref<const VectorD>& u, const Eigen::Ref<const VectorD>& p,
                             MatrixD* jacobian_u) const {
  return estimate(u, p, jacobian_u, nullptr);
}

VectorD TbnpbModel::estimate(const Eigen::Ref<const VectorD>& u, const Eigen::Ref<const VectorD>& p,
                             MatrixD* jacobian_u, MatrixD* jacobian_p) const {
  checkInputs(u, p);
  const Matrix in = networkInput(u, p);
  if (jacobian_u || jacobian_p) {
    // dx/din = diag(out_std) * dnet/din * diag(1 / in_std), split into its u and p columns
    const MatrixD j = norm_.output_std.asDiagonal() * net_.jacobian(in.col(0)).cast<double>() *
                      norm_.input_std.cwiseInverse().asDiagonal();
    if (jacobian_u) *jacobian_u = j.leftCols(dim_u_);
    if (jacobian_p) *jacobian_p = j.rightCols(dim_p_);
  }
  return denormalizeOutput(net_.forward(in));
}

VectorD TbnpbModel::gradientU(const Eigen::Ref<const VectorD>& u, const Eigen::Ref<const VectorD>& p,
                              const std::function<VectorD(const VectorD&)>& dloss, VectorD* tip) const {
  checkInputs(u, p);
  MlpWorkspace ws;
  net_.forward(networkInput(u, p), ws);
  const VectorD x = denormalizeOutput(ws.activations.back());
  if (tip) *tip = x;
  const VectorD g = dloss(x);
  if (g.size() != 3 || !g.allFinite()) throw std::invalid_argument("dL/dtip needs 3 finite values");
  // x = y * out_std + out_mean  ->  dL/dy = dL/dx * out_std;  input = (u - mean) / in_std
  const Vector dy = (g.array() * norm_.output_std.array()).matrix().cast<Scalar>();
  Matrix dx;
  net_.backward(ws, dy, nullptr, &dx);
  return (dx.col(0).head(dim_u_).cast<double>().array() / norm_.input_std.head(dim_u_).array()).matrix();
}

MatrixD TbnpbModel::estimateBatch(const Eigen::Ref<const MatrixD>& U, const Eigen::Ref<const MatrixD>& P) const {
  if (U.rows() != dim_u_ || P.rows() != dim_p_ || U.cols() != P.cols()) {
    throw std::invalid_argument("batch sizes do not match the model");
  }
  return denormalizeOutput(net_.forward(networkInput(U, P)));
}

void TbnpbModel::fitNormalization(const Eigen::Ref<const MatrixD>& U, const Eigen::Ref<const MatrixD>& X) {
  if (U.rows() != dim_u_ || X.rows() != 3 || U.cols() != X.cols() || U.cols() == 0) {
    throw std::invalid_argument("normalisation needs dim(u) x N commands and 3 x N tips, N > 0");
  }
  auto fit = [](const Eigen::Ref<const MatrixD>& M, VectorD& mean, VectorD& std) {
    mean = M.rowwise().mean();
    std = ((M.colwise() - mean).array().square().rowwise().mean()).sqrt().matrix();
    for (Eigen::Index i = 0; i < std.size(); ++i) {
      if (!(std[i] > 1e-12)) std[i] = 1.0;
    }
  };
  VectorD um, us;
  fit(U, um, us);
  norm_.input_mean.head(dim_u_) = um;
  norm_.input_std.head(dim_u_) = us;
  norm_.input_mean.tail(dim_p_).setZero();
  norm_.input_std.tail(dim_p_).setOnes();
  fit(X, norm_.output_mean, norm_.output_std);
}

std::string TbnpbModel::validate() const {
  std::ostringstream why;
  const auto& sizes = net_.layerSizes();
  if (dim_u_ <= 0) return "dim(u) is 0";
  if (sizes.empty() || sizes.front() != dim_u_ + dim_p_) return "the input layer does not match dim(u) + dim(p)";
  if (sizes.back() != 3) return "the output layer does not have 3 units";
  if (norm_.input_mean.size() != dim_u_ + dim_p_ || norm_.input_std.size() != dim_u_ + dim_p_) {
    return "the input normalisation does not have dim(u) + dim(p) values";
  }
  if (norm_.output_mean.size() != 3 || norm_.output_std.size() != 3) return "the output normalisation needs 3 values";
  if (!norm_.input_mean.allFinite() || !norm_.output_mean.allFinite() || !norm_.input_std.allFinite() ||
      !norm_.output_std.allFinite()) {
    return "the normalisation contains NaN or Inf";
  }
  if ((norm_.input_std.array() <= 0).any() || (norm_.output_std.array() <= 0).any()) {
    return "a normalisation standard deviation is not positive";
  }
  for (int l = 0; l < net_.numLayers(); ++l) {
    if (!net_.weights()[l].allFinite() || !net_.biases()[l].allFinite()) {
      why << "the weights of layer " << l << " contain NaN or Inf";
      return why.str();
    }
  }
  if (pb_.values.rows() != dim_p_ || pb_.values.cols() != pb_.size()) {
    why << "the PB table is " << pb_.values.rows() << "x" << pb_.values.cols() << " for " << pb_.size()
        << " labels and dim(p) = " << dim_p_;
    return why.str();
  }
  if (!pb_.values.allFinite()) return "the PB table contains NaN or Inf";
  if (!joint_names.empty() && static_cast<int>(joint_names.size()) != dim_u_) {
    why << joint_names.size() << " joint names for dim(u) = " << dim_u_;
    return why.str();
  }
  return "";
}

}  // namespace tbnpb
