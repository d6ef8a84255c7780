// The online grasping-state updater: collects (u, x_tool) samples by the method's rule and,
// once enough are buffered, adapts p (W fixed) by momentum SGD on the whole buffer after
// every new sample. The baseline mode adapts the weights instead (p fixed). Mode gauss_newton
// fits p (W fixed) to the buffer by damped Gauss-Newton (Levenberg-Marquardt) on the tip
// residuals, and gives the covariance of p from the fit.
#pragma once

#include <deque>
#include <limits>
#include <string>

#include "tbnpb_core/model.h"
#include "tbnpb_core/pb_sgd.h"

namespace tbnpb {

enum class UpdateMode { kP, kW, kGaussNewton };
std::string updateModeName(UpdateMode m);
// "p", "W" or "gauss_newton"; throws std::invalid_argument
UpdateMode updateModeFromName(const std::string& name);

struct UpdaterConfig {
  bool enabled = true;
  double c_collect = 10.0 * M_PI / 180.0;  // collect when ||u - u_prev|| > this [rad]
  int n_thre = 10;                         // update once more than this many samples are buffered
  int n_max = 20;                          // ring buffer size (oldest dropped first)
  int n_epoch = 3;                         // gradient steps per update, batch = whole buffer
  double lr_p = 0.1;                       // momentum SGD on p (mode p)
  double lr_w = 0.01;                      // momentum SGD on W (mode W, the baseline)
  double momentum = 0.9;
  UpdateMode mode = UpdateMode::kP;
  // Mode gauss_newton: Levenberg-Marquardt iterations per update, the damping it starts from
  // (relative to diag(J^T J)), and the longest step, as a fraction of the diagonal of the box
  // the PB table spans; p stays within that box widened by gn_margin of its size on every side.
  int gn_iterations = 3;
  double gn_damping = 1e-3;
  double gn_max_step = 0.25;
  double gn_margin = 0.25;
  // Mode gauss_newton fits from this many buffered samples on (N_thre is the SGD modes' rule;
  // 3 tips give 9 residuals for a 2-D p).
  int gn_min_samples = 3;
  // Grasp-change detection (any mode): a one-sided CUSUM on each new sample's prediction error
  // e = ||h(u, p) - x|| (before the sample is fitted) in units of the recent ones' median s
  // (at least change_floor): S = max(0, S + e / s - change_drift); at S > change_threshold the
  // samples before the rise are dropped, so the buffer holds the new grasp only.
  bool change_detection = false;
  double change_floor = 0.01;  // [m] the smallest scale: perception noise and model error
  double change_drift = 2.0;
  double change_threshold = 8.0;
  int change_window = 10;  // prediction errors the median s is taken over

  std::string validate() const;  // empty when usable
};

class GraspingStateUpdater {
 public:
  struct Outcome {
    bool collected = false;  // the sample entered the buffer
    bool updated = false;    // an update ran
    double loss_before = 0;  // mean tip residual over the buffer before / after [m]
    double loss_after = 0;
    std::string reason;            // why a sample was not collected / no update ran
    bool change_detected = false;  // the sample raised the grasp-change alarm
    int dropped = 0;               // samples dropped on the alarm
    double prediction_error = std::numeric_limits<double>::quiet_NaN();  // [m] of the sample, before its fit
  };

  // Works on its own copy of the model (mode W changes that copy's weights). p0 is the
  // starting PB (dim_p values). Throws std::invalid_argument.
  GraspingStateUpdater(const TbnpbModel& model, const VectorD& p0, const UpdaterConfig& config = {});

  // The method's rule: collect when the buffer is empty or ||u - u_prev|| > C_collect
  // (u_prev = the last collected command), then update if more than N_thre are buffered.
  // Throws std::invalid_argument on wrong sizes or NaN; the state is then unchanged.
  Outcome offer(const VectorD& u, const VectorD& x);
  // Adds a sample without the collection rule and without updating.
  void add(const VectorD& u, const VectorD& x);
  // Runs one update (N_epoch steps) on the current buffer, whatever its size (> 0).
  Outcome update();

  // Clears the buffer and momentum; p back to p0 (and, in mode W, the weights to the original).
  void reset();
  void clearBuffer();
  void setP(const VectorD& p);                  // throws std::invalid_argument
  void setConfig(const UpdaterConfig& config);  // throws; a smaller n_max drops the oldest

  const VectorD& p() const { return p_; }
  const VectorD& initialP() const { return p0_; }
  const TbnpbModel& model() const { return model_; }
  const UpdaterConfig& config() const { return config_; }
  int buffered() const { return static_cast<int>(buffer_u_.size()); }
  int updateCount() const { return update_count_; }
  bool active() const {
    return config_.enabled && (config_.mode == UpdateMode::kGaussNewton ? buffered() >= config_.gn_min_samples
                                                                        : buffered() > config_.n_thre);
  }
  int changesDetected() const { return changes_; }
  double changeStatistic() const { return cusum_; }
  const std::deque<VectorD>& bufferU() const { return buffer_u_; }
  const std::deque<VectorD>& bufferX() const { return buffer_x_; }
  // Mean ||h(u_i, p) - x_i|| over the buffer [m]; NaN when empty.
  double meanResidual() const;
  // The covariance of p from the last Gauss-Newton fit, sigma^2 (J^T J)^-1 with sigma^2 the
  // residual variance per coordinate (dim_p x dim_p; infinite when the fit does not determine
  // p, empty before the first fit).
  const MatrixD& pCovariance() const { return covariance_; }
  // The box p is kept in (mode gauss_newton): the PB table's, widened by gn_margin.
  const VectorD& pLower() const { return p_lo_; }
  const VectorD& pUpper() const { return p_hi_; }

  // Mode p runs on PbSgd (pb_sgd.h). With `on`, it runs the plain forward/backward of Mlp
  // instead: the reference the fast path is tested and benchmarked against.
  void useReferencePUpdate(bool on) { reference_p_update_ = on; }
  // The fast path itself (to choose its kernel).
  PbSgd& pSgd() { return pb_sgd_; }

 private:
  void checkSample(const VectorD& u, const VectorD& x) const;
  void push(const VectorD& u, const VectorD& x);
  VectorD pGradient(const Matrix& in, const Matrix& y, const Eigen::Array<Scalar, 3, 1>& out_std, double* loss);
  Outcome gaussNewton(const MatrixD& U, const MatrixD& X);
  // Residuals h(u_i, p) - x_i stacked (3n) [m] at p, by one forward pass into ws_.
  void residuals(const MatrixD& U, const MatrixD& X, const VectorD& p, VectorD* r);
  // Their Jacobian d/dp (3n x dim_p) at the p of the last residuals(), by three backward passes.
  void jacobianP(MatrixD* J);
  void setPBox();
  // The grasp-change test on a collected sample's prediction error; true on an alarm.
  bool detectChange(double error, int* dropped);

  TbnpbModel original_;
  TbnpbModel model_;
  UpdaterConfig config_;
  VectorD p0_, p_, velocity_p_;
  VectorD p_lo_, p_hi_;               // the box of mode gauss_newton
  double damping_ = 0;                // Levenberg-Marquardt's lambda, carried from update to update
  MatrixD covariance_;                // of p, from the last fit
  std::deque<double> recent_errors_;  // the grasp-change test's scale
  double cusum_ = 0;
  int cusum_start_ = 0;  // samples in the buffer since S was last 0
  int changes_ = 0;
  std::vector<Matrix> velocity_w_;
  std::vector<Vector> velocity_b_;
  std::deque<VectorD> buffer_u_, buffer_x_;
  VectorD u_prev_;
  bool has_prev_ = false;
  int update_count_ = 0;
  MlpWorkspace ws_;
  std::vector<MlpWorkspace> ws_chunks_;
  MlpGradients grads_;
  PbSgd pb_sgd_;
  bool reference_p_update_ = false;
};

}  // namespace tbnpb
