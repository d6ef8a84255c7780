// The fast path of the updater's mode p: N_epoch steps of momentum SGD on p with the weights
// fixed, on one batch, computing only what p needs. Against a plain forward/backward
// (Mlp::forward, Mlp::backward) it
//  - computes the u part of the first layer once per update (u does not change between epochs)
//    and the p part as one small product shared by every column;
//  - runs no weight gradient and sums dL/d(layer 1) over the batch before the product with the
//    p columns of the first layer;
//  - keeps the activations of its last forward pass (at the final p of the last update): the
//    next update starts from that p, so its first epoch recomputes only the columns whose u is
//    new (one per update once the buffer is full);
//  - splits the batch's columns between two threads for the whole update (one barrier per
//    epoch to add the two halves of the gradient), not one fork and join per epoch;
//  - uses preallocated buffers (nothing is allocated during the epochs);
//  - runs the hidden and output layers' products with the AVX-512 panel kernel (panel_gemm.h)
//    when the CPU has it and Scalar is float, else with Eigen.
// The result is the reference's up to float rounding (the products sum in another order).
#pragma once

#include <vector>

#include "tbnpb_core/mlp.h"
#include "tbnpb_core/model.h"
#include "tbnpb_core/types.h"

namespace tbnpb {

class PbSgd {
 public:
  enum class Kernel {
    kAuto,   // the AVX-512 panel kernel when available (float builds), else Eigen
    kEigen,  // always Eigen's products
  };
  struct Losses {
    double before = 0;  // mean tip residual over the batch at the starting p [m]
    double after = 0;   // the same at the final p
  };

  PbSgd() = default;
  // A copy keeps the kernel choice only: the packed weights and buffers are a cache.
  PbSgd(const PbSgd& other) : kernel_(other.kernel_) {}
  PbSgd& operator=(const PbSgd& other);

  void setKernel(Kernel kernel);
  Kernel kernel() const { return kernel_; }
  // True when the last run() used the AVX-512 panel kernel.
  bool usedPanelKernel() const { return use_panel_; }
  // Call after the network's weights changed (the packed copy and the kept activations are
  // rebuilt on the next run).
  void invalidate() { prepared_ = false; }
  // Columns whose first-epoch forward pass the last run computed (the others were kept).
  int freshColumns() const { return fresh_columns_; }

  // Runs `epochs` steps of velocity = momentum * velocity - lr * dMSE/dp_in, p += velocity, where
  // MSE is the mean squared error of the normalised output over the batch and p_in = the
  // network's input p (p normalised by `norm`). in: network inputs ((dim_u + dim_p) x n; only the
  // u rows are read), y: normalised targets (3 x n), tips: the targets in metres (3 x n).
  Losses run(const Mlp& net, const Normalization& norm, int dim_p, const Eigen::Ref<const Matrix>& in,
             const Eigen::Ref<const Matrix>& y, const Eigen::Ref<const MatrixD>& tips, int epochs, double lr,
             double momentum, VectorD& p, VectorD& velocity);

 private:
  // One thread's columns (slots): each buffer has capacity for `cols` columns, leading
  // dimension = its rows; slots 0 .. used - 1 are in use.
  struct Columns {
    int cols = 0, used = 0, kept = 0;
    std::vector<int> batch_index;  // slot -> column of the batch
    Matrix u_in;                   // network input u of each slot
    Matrix first_u;                // u part of the first layer plus its bias
    std::vector<Matrix> act;       // act[l] = output of layer l (after tanh for the hidden layers)
    Matrix delta, delta_prev;
    Matrix y;
    MatrixD tips;
    Vector p_term, delta_sum;
  };

  void prepare(const Mlp& net, int dim_p);
  int arrange(const Eigen::Ref<const Matrix>& in, int dim_u, int threads, bool reuse);
  void moveColumn(Columns& c, int from, int to) const;
  void forward(const Mlp& net, int dim_p, Columns& c, int c0, int n, const Vector& p_in) const;
  void backward(const Mlp& net, int dim_p, Columns& c, int n, double* grad) const;

  Kernel kernel_ = Kernel::kAuto;
  bool prepared_ = false;
  bool use_panel_ = false;
  std::vector<int> sizes_;                // the prepared network's layer sizes
  std::vector<std::vector<float>> fwd_;   // fwd_[l]: W_l packed (l >= 1), panel kernel only
  std::vector<std::vector<float>> bwd_;   // bwd_[l]: W_l^T packed (l >= 1), panel kernel only
  std::vector<std::vector<float>> bias_;  // bias_[l]: b_l padded, panel kernel only
  std::vector<Columns> columns_;          // one per thread
  std::vector<double> partial_grad_;      // [epoch parity][thread][dim_p]
  bool cache_valid_ = false;              // act holds the last run's final forward at cached_p_in_
  Vector cached_p_in_;
  int fresh_columns_ = 0;
};

}  // namespace tbnpb
