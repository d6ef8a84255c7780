#include "tbnpb_core/pca.h"

#include <Eigen/Eigenvalues>
#include <stdexcept>

namespace tbnpb {

Pca pca(const Eigen::Ref<const MatrixD>& points, int k) {
  if (points.cols() == 0 || k < 1) throw std::invalid_argument("PCA needs at least one point and k >= 1");
  const Eigen::Index dim = points.rows();
  Pca r;
  r.mean = points.rowwise().mean();
  const MatrixD centered = points.colwise() - r.mean;
  const MatrixD cov = centered * centered.transpose() / static_cast<double>(points.cols());
  Eigen::SelfAdjointEigenSolver<MatrixD> es(cov);
  r.components = MatrixD::Zero(dim, k);
  r.explained_variance = VectorD::Zero(k);
  for (int i = 0; i < k && i < dim; ++i) {
    const Eigen::Index src = dim - 1 - i;  // eigenvalues ascend
    VectorD c = es.eigenvectors().col(src);
    Eigen::Index arg;
    c.cwiseAbs().maxCoeff(&arg);
    if (c[arg] < 0) c = -c;
    r.components.col(i) = c;
    r.explained_variance[i] = std::max(0.0, es.eigenvalues()[src]);
  }
  r.projected = r.components.transpose() * centered;
  return r;
}

}  // namespace tbnpb
