// The tool-tip detector: colour + region filter -> optional voxel grid -> Euclidean clustering -> centroid of the
// largest cluster, with its size and spread, or a "no tip" status saying why.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tbnpb_perception/clustering.h"
#include "tbnpb_perception/color_filter.h"

namespace tbnpb_perception {

enum class TipStatus {
  kFound,          // centroid, spread and sizes are set
  kEmptyCloud,     // the cloud has no points
  kNoFinitePoint,  // every point is NaN / infinite
  kNoColourMatch,  // finite points exist but none passes the colour and region filter
  kNoCluster,      // points passed, but no cluster has between min_size and max_size points
};

const char* toString(TipStatus status);

struct TipResult {
  TipStatus status = TipStatus::kEmptyCloud;
  bool found() const { return status == TipStatus::kFound; }
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // mean of the largest cluster, cloud frame [m]
  Eigen::Vector3d stddev = Eigen::Vector3d::Zero();    // per-axis standard deviation of its points [m]
  Eigen::Vector3d extent = Eigen::Vector3d::Zero();    // size of its axis-aligned bounding box [m]
  std::size_t cluster_size = 0;                        // points in the largest cluster
  std::size_t num_clusters = 0;                        // clusters within the size limits
  std::size_t num_filtered = 0;                        // points that passed the filter (after voxels)
};

/// Mean, standard deviation and extent of points[indices] (all points when indices is null) into result;
/// status kFound when there is at least one point, kNoCluster otherwise.
void clusterStats(const std::vector<Eigen::Vector3f>& points, const std::vector<int>* indices, TipResult* result);

struct DetectorParams {
  FilterParams filter;
  ClusterParams cluster;
};

/// Throws std::invalid_argument when either part is invalid.
void validate(const DetectorParams& params);

/// The whole chain in one pass over the cloud, reading it in place (no conversion, no copy of the cloud).
/// Keeps its buffers between calls; not thread-safe per instance.
class ToolTipDetector {
 public:
  explicit ToolTipDetector(const DetectorParams& params = DetectorParams());
  void setParams(const DetectorParams& params);  // validates (std::invalid_argument)
  const DetectorParams& params() const { return params_; }

  TipResult detect(const CloudView& view);

  /// From the last detect(): the filtered points and the clusters (indices into them, largest first).
  const std::vector<Eigen::Vector3f>& filteredPoints() const { return points_; }
  const std::vector<std::vector<int>>& clusters() const { return clusters_; }

 private:
  DetectorParams params_;
  ColorFilter filter_;
  EuclideanClusterer clusterer_;
  std::vector<Eigen::Vector3f> points_;
  std::vector<std::vector<int>> clusters_;
};

}  // namespace tbnpb_perception
