#include "tbnpb_core/updater.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <omp.h>
#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <stdexcept>

namespace tbnpb {

std::string updateModeName(UpdateMode m) {
  switch (m) {
    case UpdateMode::kP:
      return "p";
    case UpdateMode::kW:
      return "W";
    case UpdateMode::kGaussNewton:
      return "gauss_newton";
  }
  return "?";
}

UpdateMode updateModeFromName(const std::string& name) {
  if (name == "p") return UpdateMode::kP;
  if (name == "W" || name == "w") return UpdateMode::kW;
  if (name == "gauss_newton") return UpdateMode::kGaussNewton;
  throw std::invalid_argument("unknown update mode '" + name + "' (known: p, W, gauss_newton)");
}

std::string UpdaterConfig::validate() const {
  if (!(c_collect >= 0) || !std::isfinite(c_collect)) return "C_collect must be >= 0";
  if (n_thre < 0) return "N_thre must be >= 0";
  if (n_max < 1) return "N_max must be >= 1";
  if (n_epoch < 1) return "N_epoch must be >= 1";
  if (!(lr_p >= 0) || !(lr_w >= 0) || !std::isfinite(lr_p) || !std::isfinite(lr_w)) {
    return "learning rates must be >= 0";
  }
  if (!(momentum >= 0 && momentum < 1)) return "momentum must be within [0, 1)";
  if (gn_iterations < 1) return "gn_iterations must be >= 1";
  if (!(gn_damping > 0) || !std::isfinite(gn_damping)) return "gn_damping must be > 0";
  if (!(gn_max_step > 0) || !std::isfinite(gn_max_step)) return "gn_max_step must be > 0";
  if (!(gn_margin >= 0) || !std::isfinite(gn_margin)) return "gn_margin must be >= 0";
  if (gn_min_samples < 1) return "gn_min_samples must be >= 1";
  if (!(change_floor > 0) || !std::isfinite(change_floor)) return "change_floor must be > 0";
  if (!(change_drift >= 0) || !std::isfinite(change_drift)) return "change_drift must be >= 0";
  if (!(change_threshold > 0) || !std::isfinite(change_threshold)) return "change_threshold must be > 0";
  if (change_window < 1) return "change_window must be >= 1";
  return "";
}

GraspingStateUpdater::GraspingStateUpdater(const TbnpbModel& model, const VectorD& p0, const UpdaterConfig& config)
    : original_(model), model_(model), config_(config), p0_(p0), p_(p0) {
  if (model.empty()) throw std::invalid_argument("the updater needs a model");
  if (p0.size() != model.dimP() || !p0.allFinite()) {
    throw std::invalid_argument("the initial p needs " + std::to_string(model.dimP()) + " finite values");
  }
  const std::string why = config.validate();
  if (!why.empty()) throw std::invalid_argument("updater configuration: " + why);
  velocity_p_ = VectorD::Zero(p0.size());
  grads_ = model_.network().zeroGradients();
  const MlpGradients zero = model_.network().zeroGradients();
  velocity_w_ = zero.weights;
  velocity_b_ = zero.biases;
  damping_ = config.gn_damping;
  setPBox();
}

void GraspingStateUpdater::setPBox() {
  const int dim_p = model_.dimP();
  const MatrixD& table = model_.pbTable().values;
  if (table.cols() == 0 || table.rows() != dim_p) {
    // no table: the unit box around p0
    p_lo_ = p0_.array() - 1.0;
    p_hi_ = p0_.array() + 1.0;
    return;
  }
  const VectorD lo = table.rowwise().minCoeff(), hi = table.rowwise().maxCoeff();
  // a table flat along a direction still gets a box of the table's overall size there
  const double size = std::max((hi - lo).maxCoeff(), 1e-3);
  const VectorD extent = (hi - lo).cwiseMax(size);
  const VectorD centre = 0.5 * (hi + lo);
  p_lo_ = centre - (0.5 + config_.gn_margin) * extent;
  p_hi_ = centre + (0.5 + config_.gn_margin) * extent;
}

void GraspingStateUpdater::checkSample(const VectorD& u, const VectorD& x) const {
  if (u.size() != model_.dimU()) {
    throw std::invalid_argument("u has " + std::to_string(u.size()) + " values, the model takes " +
                                std::to_string(model_.dimU()));
  }
  if (x.size() != 3) throw std::invalid_argument("a tip has 3 coordinates, got " + std::to_string(x.size()));
  if (!u.allFinite()) throw std::invalid_argument("u contains NaN or Inf");
  if (!x.allFinite()) throw std::invalid_argument("the tip contains NaN or Inf");
}

void GraspingStateUpdater::push(const VectorD& u, const VectorD& x) {
  buffer_u_.push_back(u);
  buffer_x_.push_back(x);
  while (static_cast<int>(buffer_u_.size()) > config_.n_max) {
    buffer_u_.pop_front();
    buffer_x_.pop_front();
  }
  u_prev_ = u;
  has_prev_ = true;
}

void GraspingStateUpdater::add(const VectorD& u, const VectorD& x) {
  checkSample(u, x);
  push(u, x);
}

GraspingStateUpdater::Outcome GraspingStateUpdater::offer(const VectorD& u, const VectorD& x) {
  checkSample(u, x);
  Outcome out;
  if (!config_.enabled) {
    out.reason = "the updater is disabled";
    return out;
  }
  if (has_prev_) {
    const double moved = (u - u_prev_).norm();
    if (!(moved > config_.c_collect)) {
      out.reason = "the command moved " + std::to_string(moved) + " rad since the last sample (C_collect " +
                   std::to_string(config_.c_collect) + ")";
      return out;
    }
  }
  // the prediction error before the sample enters the fit, for the grasp-change test
  if (config_.change_detection && buffered() > 0) out.prediction_error = (model_.estimate(u, p_) - x).norm();
  push(u, x);
  out.collected = true;
  if (config_.change_detection && std::isfinite(out.prediction_error)) {
    out.change_detected = detectChange(out.prediction_error, &out.dropped);
  }
  if (!active()) {
    out.reason =
        std::to_string(buffered()) + " samples buffered, updates start " +
        (config_.mode == UpdateMode::kGaussNewton ? "at gn_min_samples = " + std::to_string(config_.gn_min_samples)
                                                  : "above N_thre = " + std::to_string(config_.n_thre));
    out.loss_before = out.loss_after = meanResidual();
    return out;
  }
  const Outcome upd = update();
  out.updated = upd.updated;
  out.loss_before = upd.loss_before;
  out.loss_after = upd.loss_after;
  return out;
}

GraspingStateUpdater::Outcome GraspingStateUpdater::update() {
  Outcome out;
  const int n = buffered();
  if (n == 0) {
    out.reason = "the buffer is empty";
    out.loss_before = out.loss_after = std::numeric_limits<double>::quiet_NaN();
    return out;
  }
  const int dim_u = model_.dimU(), dim_p = model_.dimP();
  MatrixD U(dim_u, n), X(3, n);
  for (int i = 0; i < n; ++i) {
    U.col(i) = buffer_u_[static_cast<size_t>(i)];
    X.col(i) = buffer_x_[static_cast<size_t>(i)];
  }
  if (config_.mode == UpdateMode::kGaussNewton) return gaussNewton(U, X);
  Matrix in = model_.networkInput(U, p_.replicate(1, n));
  const Matrix y = model_.normalizeOutput(X);
  const Eigen::Array<Scalar, 3, 1> out_std = model_.normalization().output_std.cast<Scalar>().array();
  Mlp& net = model_.network();
  if (config_.mode == UpdateMode::kP && !reference_p_update_) {
    const PbSgd::Losses losses = pb_sgd_.run(net, model_.normalization(), dim_p, in, y, X, config_.n_epoch,
                                             config_.lr_p, config_.momentum, p_, velocity_p_);
    out.updated = true;
    out.loss_before = losses.before;
    out.loss_after = losses.after;
    ++update_count_;
    return out;
  }
  Matrix dy;
  const Scalar scale = Scalar(2) / static_cast<Scalar>(3 * n);  // d(MSE)/d(out)

  for (int e = 0; e < config_.n_epoch; ++e) {
    if (config_.mode == UpdateMode::kP) {
      // p enters every column the same: its gradient is the sum over the batch.
      const VectorD g = pGradient(in, y, out_std, e == 0 ? &out.loss_before : nullptr);
      velocity_p_ = config_.momentum * velocity_p_ - config_.lr_p * g;
      p_ += velocity_p_;
      in.bottomRows(dim_p) = p_.cast<Scalar>().replicate(1, n);
    } else {
      net.forward(in, ws_);
      dy = ws_.activations.back() - y;
      if (e == 0) out.loss_before = (dy.array().colwise() * out_std).matrix().colwise().norm().mean();
      dy *= scale;
      net.backward(ws_, dy, &grads_, nullptr);
      const Scalar mom = static_cast<Scalar>(config_.momentum), lr = static_cast<Scalar>(config_.lr_w);
      for (int l = 0; l < net.numLayers(); ++l) {
        velocity_w_[l] = mom * velocity_w_[l] - lr * grads_.weights[l];
        velocity_b_[l] = mom * velocity_b_[l] - lr * grads_.biases[l];
        net.weights()[l] += velocity_w_[l];
        net.biases()[l] += velocity_b_[l];
      }
      pb_sgd_.invalidate();  // its packed weights are stale
    }
  }
  out.updated = true;
  out.loss_after = meanResidual();
  ++update_count_;
  return out;
}

VectorD GraspingStateUpdater::pGradient(const Matrix& in, const Matrix& y, const Eigen::Array<Scalar, 3, 1>& out_std,
                                        double* loss) {
  // d(MSE)/dp over the batch. The columns are split between two threads when there are enough:
  // each runs its half single-threaded and the halves' sums are added.
  const Eigen::Index n = in.cols();
  const int dim_p = model_.dimP();
  const int chunks = (n >= 8 && omp_get_max_threads() >= 2) ? 2 : 1;
  Eigen::Matrix<double, Eigen::Dynamic, 2> g = Eigen::Matrix<double, Eigen::Dynamic, 2>::Zero(dim_p, 2);
  double err[2] = {0, 0};
  const Scalar scale = Scalar(2) / static_cast<Scalar>(3 * n);
  if (ws_chunks_.size() < 2) ws_chunks_.resize(2);
#pragma omp parallel for num_threads(chunks) schedule(static, 1)
  for (int c = 0; c < chunks; ++c) {
    const Eigen::Index begin = n * c / chunks, end = n * (c + 1) / chunks;
    MlpWorkspace& ws = ws_chunks_[static_cast<size_t>(c)];
    const Mlp& net = model_.network();
    net.forward(in.middleCols(begin, end - begin), ws);
    Matrix dy = ws.activations.back() - y.middleCols(begin, end - begin);
    if (loss) err[c] = (dy.array().colwise() * out_std).matrix().colwise().norm().sum();
    dy *= scale;
    Matrix dx;
    net.backward(ws, dy, nullptr, &dx);
    g.col(c) = dx.bottomRows(dim_p).rowwise().sum().cast<double>();
  }
  if (loss) *loss = (err[0] + err[1]) / static_cast<double>(n);
  return g.rowwise().sum();
}

void GraspingStateUpdater::residuals(const MatrixD& U, const MatrixD& X, const VectorD& p, VectorD* r) {
  const Eigen::Index n = U.cols();
  model_.network().forward(model_.networkInput(U, p.replicate(1, n)), ws_);
  const MatrixD tips = model_.denormalizeOutput(ws_.activations.back());
  r->resize(3 * n);
  for (Eigen::Index i = 0; i < n; ++i) r->segment<3>(3 * i) = tips.col(i) - X.col(i);
}

void GraspingStateUpdater::jacobianP(MatrixD* J) {
  // d tip_k / d p for every sample: a backward pass seeded with output k (the tip is
  // output * output_std + mean, the network's p input (p - mean) / std)
  const Mlp& net = model_.network();
  const Eigen::Index n = ws_.activations.back().cols();
  const int dim_p = model_.dimP();
  J->resize(3 * n, dim_p);
  Matrix dy(3, n), dx;
  const VectorD& out_std = model_.normalization().output_std;
  const Eigen::ArrayXd in_std_p = model_.normalization().input_std.tail(dim_p).array();
  for (int k = 0; k < 3; ++k) {
    dy.setZero();
    dy.row(k).setOnes();
    net.backward(ws_, dy, nullptr, &dx);
    for (Eigen::Index i = 0; i < n; ++i) {
      J->row(3 * i + k) = out_std[k] * (dx.col(i).tail(dim_p).cast<double>().array() / in_std_p).matrix().transpose();
    }
  }
}

// Levenberg-Marquardt on the buffer: minimise sum ||h(u_i, p) - x_i||^2 over p, W fixed. The
// step solves (J^T J + lambda diag(J^T J)) dp = -J^T r, is cut to gn_max_step of the PB box's
// diagonal and p kept in the box; a step that does not lower the cost is retried with 10x the
// damping, an accepted one lowers it 10x. lambda carries over to the next update.
GraspingStateUpdater::Outcome GraspingStateUpdater::gaussNewton(const MatrixD& U, const MatrixD& X) {
  Outcome out;
  const Eigen::Index n = U.cols();
  const int dim_p = model_.dimP();
  VectorD r, r_new;
  MatrixD J;
  residuals(U, X, p_, &r);
  jacobianP(&J);
  auto meanNorm = [n](const VectorD& res) {
    double s = 0;
    for (Eigen::Index i = 0; i < n; ++i) s += res.segment<3>(3 * i).norm();
    return s / static_cast<double>(n);
  };
  out.loss_before = meanNorm(r);
  double cost = r.squaredNorm();
  const double max_step = config_.gn_max_step * (p_hi_ - p_lo_).norm() / (1.0 + 2.0 * config_.gn_margin);
  for (int it = 0; it < config_.gn_iterations; ++it) {
    const MatrixD A = J.transpose() * J;
    const VectorD g = J.transpose() * r;
    bool accepted = false;
    for (int attempt = 0; attempt < 8 && !accepted; ++attempt) {
      MatrixD damped = A;
      damped.diagonal() += damping_ * (A.diagonal().array() + 1e-12).matrix();
      VectorD step = damped.ldlt().solve(-g);
      if (!step.allFinite()) {
        damping_ *= 10;
        continue;
      }
      if (step.norm() > max_step) step *= max_step / step.norm();
      const VectorD p_new = (p_ + step).cwiseMax(p_lo_).cwiseMin(p_hi_);
      residuals(U, X, p_new, &r_new);
      const double cost_new = r_new.squaredNorm();
      if (cost_new < cost) {
        accepted = true;
        p_ = p_new;
        cost = cost_new;
        r.swap(r_new);
        damping_ = std::max(damping_ / 10, 1e-9);
        jacobianP(&J);  // from the forward pass at p_new just run
      } else {
        damping_ = std::min(damping_ * 10, 1e9);
      }
    }
    if (!accepted) break;  // p is where the damped steps cannot lower the cost
  }
  // covariance of p from the fit at the final p
  const Eigen::Index dof = 3 * n - dim_p;
  const MatrixD A = J.transpose() * J;
  Eigen::FullPivLU<MatrixD> lu(A);
  if (dof > 0 && lu.isInvertible()) {
    covariance_ = (cost / static_cast<double>(dof)) * lu.inverse();
  } else {
    covariance_ = MatrixD::Constant(dim_p, dim_p, std::numeric_limits<double>::infinity());
  }
  velocity_p_.setZero();
  out.updated = true;
  out.loss_after = meanNorm(r);
  ++update_count_;
  return out;
}

// One-sided CUSUM on the normalised prediction error. The scale is the median of the recent
// errors under the current grasp (the model's error there and the perception noise, whatever
// they are), at least change_floor; the sample that starts a rise is remembered, and on the
// alarm every sample before it is dropped. The test starts once change_window samples were
// buffered (at the start and after an alarm), so that it tests against a fit.
bool GraspingStateUpdater::detectChange(double error, int* dropped) {
  *dropped = 0;
  auto remember = [&] {
    recent_errors_.push_back(error);
    while (static_cast<int>(recent_errors_.size()) > config_.change_window) recent_errors_.pop_front();
  };
  if (buffered() - 1 < config_.change_window) {
    // too few samples for a fit to test against (the start, or just after an alarm): the error
    // only feeds the scale
    remember();
    return false;
  }
  double scale = config_.change_floor;
  if (!recent_errors_.empty()) {
    std::vector<double> v(recent_errors_.begin(), recent_errors_.end());
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    scale = std::max(scale, v[v.size() / 2]);
  }
  const double before = cusum_;
  cusum_ = std::max(0.0, cusum_ + error / scale - config_.change_drift);
  if (cusum_ > 0.0) cusum_start_ = before == 0.0 ? 1 : cusum_start_ + 1;  // samples since the rise began
  if (cusum_ <= config_.change_threshold) {
    if (cusum_ == 0.0) remember();  // only errors of the current grasp set the scale
    return false;
  }
  const int keep = std::min(cusum_start_, buffered());
  *dropped = buffered() - keep;
  while (buffered() > keep) {
    buffer_u_.pop_front();
    buffer_x_.pop_front();
  }
  cusum_ = 0;
  cusum_start_ = 0;
  recent_errors_.clear();
  velocity_p_.setZero();
  damping_ = config_.gn_damping;
  ++changes_;
  return true;
}

double GraspingStateUpdater::meanResidual() const {
  const int n = buffered();
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  MatrixD U(model_.dimU(), n), X(3, n);
  for (int i = 0; i < n; ++i) {
    U.col(i) = buffer_u_[static_cast<size_t>(i)];
    X.col(i) = buffer_x_[static_cast<size_t>(i)];
  }
  return (model_.estimateBatch(U, p_.replicate(1, n)) - X).colwise().norm().mean();
}

void GraspingStateUpdater::clearBuffer() {
  buffer_u_.clear();
  buffer_x_.clear();
  has_prev_ = false;
  recent_errors_.clear();
  cusum_ = 0;
  cusum_start_ = 0;
}

void GraspingStateUpdater::reset() {
  clearBuffer();
  p_ = p0_;
  velocity_p_.setZero();
  damping_ = config_.gn_damping;
  covariance_.resize(0, 0);
  model_ = original_;
  pb_sgd_.invalidate();
  for (auto& v : velocity_w_) v.setZero();
  for (auto& v : velocity_b_) v.setZero();
  update_count_ = 0;
  changes_ = 0;
}

void GraspingStateUpdater::setP(const VectorD& p) {
  if (p.size() != model_.dimP() || !p.allFinite()) {
    throw std::invalid_argument("p needs " + std::to_string(model_.dimP()) + " finite values");
  }
  p_ = p;
  velocity_p_.setZero();
}

void GraspingStateUpdater::setConfig(const UpdaterConfig& config) {
  const std::string why = config.validate();
  if (!why.empty()) throw std::invalid_argument("updater configuration: " + why);
  if (config.mode != config_.mode) {
    damping_ = config.gn_damping;
    covariance_.resize(0, 0);  // a covariance of p exists only from a gauss_newton fit
    velocity_p_.setZero();
    for (auto& v : velocity_w_) v.setZero();
    for (auto& v : velocity_b_) v.setZero();
  }
  config_ = config;
  setPBox();
  while (static_cast<int>(buffer_u_.size()) > config_.n_max) {
    buffer_u_.pop_front();
    buffer_x_.pop_front();
  }
}

}  // namespace tbnpb
