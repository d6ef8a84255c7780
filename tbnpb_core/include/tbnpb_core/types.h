// Scalar and matrix types of the TBNPB core.
//
// The network runs in float32: twice the SIMD width of float64 for the same GEMMs, and its
// 7 significant digits are far below what the tool tip can be measured to (millimetres on a
// metre scale). Normalisation statistics, losses reported in metres and the model file's
// metadata are float64. The core compiles once more with TBNPB_CORE_DOUBLE for the gradient
// tests, which compare against finite differences that float32 cannot resolve.
#pragma once

#include <Eigen/Core>

namespace tbnpb {

#ifdef TBNPB_CORE_DOUBLE
using Scalar = double;
#else
using Scalar = float;
#endif

// Column-major; a batch is one sample per column.
using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
using MatrixD = Eigen::MatrixXd;
using VectorD = Eigen::VectorXd;

}  // namespace tbnpb
