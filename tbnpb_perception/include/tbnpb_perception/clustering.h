// Euclidean clustering: connected components of the graph that links points closer than a tolerance.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace tbnpb_perception {

struct ClusterParams {
  float tolerance = 0.02f;  // points closer than this belong to one cluster [m]
  int min_size = 30;        // clusters with fewer points are dropped
  int max_size = 50000;     // clusters with more points are dropped
};

/// Throws std::invalid_argument with a sentence on a non-positive tolerance or min_size > max_size.
void validate(const ClusterParams& params);

/// The same clusters as pcl::EuclideanClusterExtraction (radius search of `tolerance` grown from seeds), found on a
/// grid instead of a kd-tree: cells of edge tolerance / sqrt(3) are connected inside, and two cells join when a
/// pair of their points is within the tolerance. Clusters are returned largest first (ties: lowest first index),
/// each as sorted indices into the input. Keeps its buffers between calls; not thread-safe per instance.
class EuclideanClusterer {
 public:
  void cluster(const std::vector<Eigen::Vector3f>& points, const ClusterParams& params,
               std::vector<std::vector<int>>* clusters);

 private:
  int find(int c);
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed_;  // (cell key, point index), sorted
  std::vector<std::uint64_t> cell_keys_;                        // unique keys, sorted
  std::vector<std::uint32_t> cell_begin_;                       // first entry of each cell in keyed_ (+ end)
  std::vector<int> parent_;                                     // union-find over cells
  std::vector<int> cluster_of_root_;
  std::vector<int> sizes_;
};

/// Convenience wrapper.
std::vector<std::vector<int>> euclideanClusters(const std::vector<Eigen::Vector3f>& points,
                                                const ClusterParams& params);

}  // namespace tbnpb_perception
