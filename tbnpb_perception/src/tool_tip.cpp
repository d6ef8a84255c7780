#include "tbnpb_perception/tool_tip.h"

namespace tbnpb_perception {

const char* toString(TipStatus status) {
  switch (status) {
    case TipStatus::kFound:
      return "tip found";
    case TipStatus::kEmptyCloud:
      return "the cloud is empty";
    case TipStatus::kNoFinitePoint:
      return "every point of the cloud is NaN";
    case TipStatus::kNoColourMatch:
      return "no point passes the colour and region filter";
    case TipStatus::kNoCluster:
      return "no cluster within the size limits";
  }
  return "unknown status";
}

void clusterStats(const std::vector<Eigen::Vector3f>& points, const std::vector<int>* indices, TipResult* result) {
  const std::size_t n = indices ? indices->size() : points.size();
  result->cluster_size = n;
  if (n == 0) {
    result->status = TipStatus::kNoCluster;
    return;
  }
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum2 = Eigen::Vector3d::Zero();
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  Eigen::Vector3f hi = -lo;
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector3f& p = points[indices ? (*indices)[k] : k];
    const Eigen::Vector3d q = p.cast<double>();
    sum += q;
    sum2 += q.cwiseProduct(q);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double inv = 1.0 / static_cast<double>(n);
  result->centroid = sum * inv;
  result->stddev = (sum2 * inv - result->centroid.cwiseProduct(result->centroid)).cwiseMax(0.0).cwiseSqrt();
  result->extent = (hi - lo).cast<double>();
  result->status = TipStatus::kFound;
}

void validate(const DetectorParams& params) {
  validate(params.filter);
  validate(params.cluster);
}

ToolTipDetector::ToolTipDetector(const DetectorParams& params) { setParams(params); }

void ToolTipDetector::setParams(const DetectorParams& params) {
  validate(params);
  filter_.setParams(params.filter);
  params_ = params;
}

TipResult ToolTipDetector::detect(const CloudView& view) {
  TipResult result;
  points_.clear();
  clusters_.clear();
  if (!view.data || view.size() == 0) {
    result.status = TipStatus::kEmptyCloud;
    return result;
  }
  filter_.filter(view, nullptr, &points_);
  voxelDownsample(&points_, params_.filter.voxel_leaf);
  result.num_filtered = points_.size();
  if (points_.empty()) {
    result.status = countFinite(view) == 0 ? TipStatus::kNoFinitePoint : TipStatus::kNoColourMatch;
    return result;
  }
  clusterer_.cluster(points_, params_.cluster, &clusters_);
  result.num_clusters = clusters_.size();
  if (clusters_.empty()) {
    result.status = TipStatus::kNoCluster;
    return result;
  }
  clusterStats(points_, &clusters_.front(), &result);
  return result;
}

}  // namespace tbnpb_perception
