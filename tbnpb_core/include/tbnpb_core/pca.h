// Principal components of a PB table, for the method's PB maps.
#pragma once

#include "tbnpb_core/types.h"

namespace tbnpb {

struct Pca {
  VectorD mean;                // dim
  MatrixD components;          // dim x k, unit columns, by decreasing variance
  VectorD explained_variance;  // k
  MatrixD projected;           // k x N: the points in the components' coordinates
};

// PCA of points (dim x N columns) to k dimensions (k <= dim is padded with zero components
// when dim < k). Each component's sign is fixed so that its largest entry is positive, so the
// result is deterministic.
Pca pca(const Eigen::Ref<const MatrixD>& points, int k = 2);

}  // namespace tbnpb
