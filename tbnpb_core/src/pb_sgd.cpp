#include "tbnpb_core/pb_sgd.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <type_traits>

#include "tbnpb_core/panel_gemm.h"

namespace tbnpb {
namespace {

using Stride = Eigen::OuterStride<>;
using Block = Eigen::Map<Matrix, 0, Stride>;

// Columns c0 .. c0 + n - 1, first `rows` rows, of a buffer whose leading dimension is its row count.
Block cols(Matrix& m, int rows, int c0, int n) {
  return Block(m.data() + static_cast<Eigen::Index>(c0) * m.rows(), rows, n, Stride(m.rows()));
}

// Grows a buffer to `cols` columns, keeping the columns it has.
template <typename M>
void reserveCols(M& m, int rows, int n_cols) {
  if (m.rows() != rows) {
    m = M::Zero(rows, n_cols);
  } else if (m.cols() < n_cols) {
    const Eigen::Index old = m.cols();
    m.conservativeResize(rows, n_cols);
    m.rightCols(n_cols - old).setZero();
  }
}

// The panel kernel exists for float only; the float64 build (gradient tests) never selects it.
// (Templates, so that the float64 build never instantiates the float-only branches.)
template <typename S>
void packInto(const Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>& w, std::vector<float>& out) {
  if constexpr (std::is_same<S, float>::value) {
    out.assign(panel_gemm::packedSize(static_cast<int>(w.rows()), static_cast<int>(w.cols())), 0.f);
    panel_gemm::pack(w.data(), static_cast<int>(w.rows()), static_cast<int>(w.cols()), w.rows(), out.data());
  } else {
    out.clear();
  }
}

// y[:, c0 : c0 + n] = packed * x[:, c0 : c0 + n] + bias
template <typename S>
void panelMultiply(const std::vector<float>& packed, int m, int k,
                   const Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>& x, int c0, int n,
                   const std::vector<float>* bias, Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>& y) {
  if constexpr (std::is_same<S, float>::value) {
    panel_gemm::multiply(packed.data(), m, k, x.data() + c0 * x.rows(), x.rows(), n, bias ? bias->data() : nullptr,
                         y.data() + c0 * y.rows(), y.rows());
  } else {
    throw std::logic_error("the panel kernel is float only");
  }
}

}  // namespace

PbSgd& PbSgd::operator=(const PbSgd& other) {
  if (this != &other) {
    kernel_ = other.kernel_;
    prepared_ = false;
    cache_valid_ = false;
    columns_.clear();
  }
  return *this;
}

void PbSgd::setKernel(Kernel kernel) {
  kernel_ = kernel;
  prepared_ = false;
}

void PbSgd::prepare(const Mlp& net, int dim_p) {
  if (net.numLayers() < 1 || net.inputSize() < dim_p) throw std::invalid_argument("PbSgd: network and dim(p) differ");
  sizes_ = net.layerSizes();
  use_panel_ = kernel_ == Kernel::kAuto && std::is_same<Scalar, float>::value && panel_gemm::available();
  const size_t n_layers = static_cast<size_t>(net.numLayers());
  fwd_.assign(n_layers, {});
  bwd_.assign(n_layers, {});
  bias_.assign(n_layers, {});
  if (use_panel_) {
    for (size_t l = 1; l < n_layers; ++l) {
      const Matrix& w = net.weights()[l];
      packInto(w, fwd_[l]);
      packInto(Matrix(w.transpose()), bwd_[l]);
      bias_[l].assign(static_cast<size_t>(panel_gemm::paddedRows(sizes_[l + 1])), 0.f);
      for (int r = 0; r < sizes_[l + 1]; ++r) bias_[l][static_cast<size_t>(r)] = static_cast<float>(net.biases()[l][r]);
    }
  }
  columns_.clear();
  cache_valid_ = false;
  prepared_ = true;
}

void PbSgd::forward(const Mlp& net, int dim_p, Columns& c, int c0, int n, const Vector& p_in) const {
  if (n <= 0) return;
  const int n_layers = net.numLayers();
  // Layer 0: the cached u part plus the p part, the same for every column.
  if (dim_p > 0) {
    c.p_term.noalias() = net.weights()[0].rightCols(dim_p) * p_in;
  } else {
    c.p_term.setZero();
  }
  Block z0 = cols(c.act[0], sizes_[1], c0, n);
  z0 = cols(c.first_u, sizes_[1], c0, n).colwise() + c.p_term;
  if (n_layers > 1) z0 = z0.array().tanh();
  for (int l = 1; l < n_layers; ++l) {
    const size_t li = static_cast<size_t>(l);
    if (use_panel_) {
      panelMultiply(fwd_[li], sizes_[li + 1], sizes_[li], c.act[li - 1], c0, n, &bias_[li], c.act[li]);
    } else {
      Block z = cols(c.act[li], sizes_[li + 1], c0, n);
      z.noalias() = net.weights()[li] * cols(c.act[li - 1], sizes_[li], c0, n);
      z.colwise() += net.biases()[li];
    }
    if (l + 1 < n_layers) {
      Block z = cols(c.act[li], sizes_[li + 1], c0, n);
      z = z.array().tanh();
    }
  }
}

void PbSgd::backward(const Mlp& net, int dim_p, Columns& c, int n, double* grad) const {
  // c.delta holds dL/d(output) of the n columns.
  const int n_layers = net.numLayers();
  for (int l = n_layers - 1; l >= 1; --l) {
    const size_t li = static_cast<size_t>(l);
    if (use_panel_) {
      panelMultiply(bwd_[li], sizes_[li], sizes_[li + 1], c.delta, 0, n, nullptr, c.delta_prev);
    } else {
      cols(c.delta_prev, sizes_[li], 0, n).noalias() =
          net.weights()[li].transpose() * cols(c.delta, sizes_[li + 1], 0, n);
    }
    // tanh'(z) = 1 - tanh(z)^2, from the stored activation of the layer's input
    cols(c.delta_prev, sizes_[li], 0, n).array() *= Scalar(1) - cols(c.act[li - 1], sizes_[li], 0, n).array().square();
    c.delta.swap(c.delta_prev);
  }
  // p enters every column the same: dL/dp_in = W0[:, p]^T * (sum of the columns' dL/dz0).
  c.delta_sum.noalias() = cols(c.delta, sizes_[1], 0, n).rowwise().sum();
  for (int j = 0; j < dim_p; ++j) {
    grad[j] = static_cast<double>(net.weights()[0].col(sizes_[0] - dim_p + j).dot(c.delta_sum));
  }
}

void PbSgd::moveColumn(Columns& c, int from, int to) const {
  if (from == to) return;
  c.u_in.col(to) = c.u_in.col(from);
  c.first_u.col(to) = c.first_u.col(from);
  for (Matrix& a : c.act) a.col(to) = a.col(from);
}

int PbSgd::arrange(const Eigen::Ref<const Matrix>& in, int dim_u, int threads, bool reuse) {
  // Gives every batch column a slot in one thread's buffers. With `reuse`, a column whose u is
  // already in a slot (its activations at this p are there from the last run's final forward)
  // keeps it; the others take the free slots, those of each thread after its kept ones. Returns
  // the number of columns whose activations must be computed.
  const int n = static_cast<int>(in.cols());
  std::vector<char> claimed(static_cast<size_t>(n), 0);
  int kept_total = 0;
  for (int t = 0; t < threads; ++t) {
    Columns& c = columns_[static_cast<size_t>(t)];
    const int target = n * (t + 1) / threads - n * t / threads;
    int kept = 0;
    for (int s = 0; reuse && s < c.used && kept < target; ++s) {
      for (int j = 0; j < n; ++j) {
        if (!claimed[static_cast<size_t>(j)] && in.col(j).head(dim_u) == c.u_in.col(s)) {
          claimed[static_cast<size_t>(j)] = 1;
          moveColumn(c, s, kept);
          c.batch_index[static_cast<size_t>(kept)] = j;
          ++kept;
          break;
        }
      }
    }
    c.kept = kept;
    kept_total += kept;
  }
  int next = 0;
  for (int t = 0; t < threads; ++t) {
    Columns& c = columns_[static_cast<size_t>(t)];
    const int target = n * (t + 1) / threads - n * t / threads;
    for (int s = c.kept; s < target; ++s) {
      while (claimed[static_cast<size_t>(next)]) ++next;
      claimed[static_cast<size_t>(next)] = 1;
      c.batch_index[static_cast<size_t>(s)] = next;
      c.u_in.col(s) = in.col(next).head(dim_u);
    }
    c.used = target;
  }
  return n - kept_total;
}

PbSgd::Losses PbSgd::run(const Mlp& net, const Normalization& norm, int dim_p, const Eigen::Ref<const Matrix>& in,
                         const Eigen::Ref<const Matrix>& y, const Eigen::Ref<const MatrixD>& tips, int epochs,
                         double lr, double momentum, VectorD& p, VectorD& velocity) {
  const int n = static_cast<int>(in.cols());
  if (!prepared_ || sizes_ != net.layerSizes()) prepare(net, dim_p);
  const int n_layers = net.numLayers(), n_out = sizes_.back(), dim_u = sizes_[0] - dim_p;
  if (n < 1 || in.rows() != sizes_[0] || y.rows() != n_out || y.cols() != n || tips.rows() != n_out ||
      tips.cols() != n || p.size() != dim_p || velocity.size() != dim_p) {
    throw std::invalid_argument("PbSgd::run: sizes do not match");
  }
  // The columns are split between two threads when there are enough.
  const int threads = (n >= 8 && omp_get_max_threads() >= 2) ? 2 : 1;
  const int per_thread = (n + threads - 1) / threads;
  const VectorD p_mean = norm.input_mean.tail(dim_p), p_std = norm.input_std.tail(dim_p);
  const Vector p_in0 = ((p - p_mean).array() / p_std.array()).matrix().cast<Scalar>();
  // The last run's final activations hold for this run's first epoch when p has not moved since.
  const bool reuse = cache_valid_ && static_cast<int>(columns_.size()) == threads &&
                     cached_p_in_.size() == p_in0.size() && p_in0 == cached_p_in_;
  if (static_cast<int>(columns_.size()) != threads) columns_.assign(static_cast<size_t>(threads), {});
  int max_rows = 0;
  for (int s : sizes_) max_rows = std::max(max_rows, panel_gemm::paddedRows(s));
  for (Columns& c : columns_) {
    if (c.cols >= per_thread) continue;
    c.cols = per_thread;
    reserveCols(c.u_in, dim_u, per_thread);
    reserveCols(c.first_u, sizes_[1], per_thread);
    c.act.resize(static_cast<size_t>(n_layers));
    for (int l = 0; l < n_layers; ++l) reserveCols(c.act[l], panel_gemm::paddedRows(sizes_[l + 1]), per_thread);
    reserveCols(c.delta, max_rows, per_thread);
    reserveCols(c.delta_prev, max_rows, per_thread);
    reserveCols(c.y, n_out, per_thread);
    reserveCols(c.tips, n_out, per_thread);
    c.batch_index.resize(static_cast<size_t>(per_thread));
    c.p_term = Vector::Zero(sizes_[1]);
    c.delta_sum = Vector::Zero(sizes_[1]);
  }
  cache_valid_ = false;  // until this run has finished
  fresh_columns_ = arrange(in, dim_u, threads, reuse);
  for (Columns& c : columns_) {
    for (int s = 0; s < c.used; ++s) {
      c.y.col(s) = y.col(c.batch_index[static_cast<size_t>(s)]);
      c.tips.col(s) = tips.col(c.batch_index[static_cast<size_t>(s)]);
    }
  }
  partial_grad_.assign(static_cast<size_t>(2 * threads * std::max(dim_p, 1)), 0.0);
  double err_before[2] = {0, 0}, err_after[2] = {0, 0};
  const Scalar scale = Scalar(2) / static_cast<Scalar>(n_out * n);  // d(MSE)/d(output)
  const Eigen::Array<Scalar, Eigen::Dynamic, 1> out_std = norm.output_std.cast<Scalar>().array();
  Vector p_in_final(dim_p);

#pragma omp parallel num_threads(threads)
  {
    // Group g of columns is columns_[g]. The team can be smaller than asked (a nested region,
    // OMP_DYNAMIC): a thread then runs several groups.
    const int team = omp_get_num_threads(), t = omp_get_thread_num();
    for (int g = t; g < threads; g += team) {
      Columns& c = columns_[static_cast<size_t>(g)];
      const int m = c.used, fresh = reuse ? c.kept : 0;
      cols(c.first_u, sizes_[1], fresh, m - fresh).noalias() =
          net.weights()[0].leftCols(dim_u) * cols(c.u_in, dim_u, fresh, m - fresh);
      cols(c.first_u, sizes_[1], fresh, m - fresh).colwise() += net.biases()[0];
    }
    VectorD p_t = p, v_t = velocity;  // every thread steps its own copy the same way
    Vector p_in = p_in0;
    for (int e = 0; e < epochs; ++e) {
      if (e > 0) p_in = ((p_t - p_mean).array() / p_std.array()).matrix().cast<Scalar>();
      for (int g = t; g < threads; g += team) {
        Columns& c = columns_[static_cast<size_t>(g)];
        const int m = c.used, fresh = (reuse && e == 0) ? c.kept : 0;
        forward(net, dim_p, c, fresh, m - fresh, p_in);  // in epoch 0 the kept columns are at p_in already
        Block dy = cols(c.delta, n_out, 0, m);
        dy = cols(c.act.back(), n_out, 0, m) - c.y.leftCols(m);
        if (e == 0) {
          double err = 0;
          for (int s = 0; s < m; ++s) err += static_cast<double>((dy.col(s).array() * out_std).matrix().norm());
          err_before[g] = err;
        }
        dy *= scale;
        backward(net, dim_p, c, m, partial_grad_.data() + static_cast<size_t>(((e % 2) * threads + g) * dim_p));
      }
#pragma omp barrier
      // Every thread adds the groups in the same order, so the copies of p stay equal.
      const double* sum = partial_grad_.data() + static_cast<size_t>((e % 2) * threads * dim_p);
      for (int j = 0; j < dim_p; ++j) {
        double grad = 0;
        for (int h = 0; h < threads; ++h) grad += sum[h * dim_p + j];
        v_t[j] = momentum * v_t[j] - lr * grad;
        p_t[j] += v_t[j];
      }
    }
    // The residual at the final p, in metres; these activations stay for the next run.
    p_in = ((p_t - p_mean).array() / p_std.array()).matrix().cast<Scalar>();
    for (int g = t; g < threads; g += team) {
      Columns& c = columns_[static_cast<size_t>(g)];
      const int m = c.used;
      forward(net, dim_p, c, 0, m, p_in);
      const Block out = cols(c.act.back(), n_out, 0, m);
      double err = 0;
      for (int s = 0; s < m; ++s) {
        double sq = 0;
        for (int r = 0; r < n_out; ++r) {
          const double tip = static_cast<double>(out(r, s)) * norm.output_std[r] + norm.output_mean[r];
          sq += (tip - c.tips(r, s)) * (tip - c.tips(r, s));
        }
        err += std::sqrt(sq);
      }
      err_after[g] = err;
    }
    if (t == 0) {
      p = p_t;
      velocity = v_t;
      p_in_final = p_in;
    }
  }
  cached_p_in_ = p_in_final;
  cache_valid_ = true;
  Losses losses;
  losses.before = (err_before[0] + err_before[1]) / static_cast<double>(n);
  losses.after = (err_after[0] + err_after[1]) / static_cast<double>(n);
  return losses;
}

}  // namespace tbnpb
