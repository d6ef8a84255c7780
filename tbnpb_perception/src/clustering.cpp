#include "tbnpb_perception/clustering.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace tbnpb_perception {

namespace {

constexpr int kBits = 21;
constexpr std::uint64_t kMask = (std::uint64_t(1) << kBits) - 1;
constexpr std::uint64_t kMaxCell = kMask - 3;  // room for the +-2 neighbour offsets

inline std::uint64_t packKey(std::uint64_t x, std::uint64_t y, std::uint64_t z) {
  return (z << (2 * kBits)) | (y << kBits) | x;
}

}  // namespace

void validate(const ClusterParams& p) {
  if (!std::isfinite(p.tolerance) || p.tolerance <= 0.f)
    throw std::invalid_argument("the cluster tolerance must be a positive distance, got " +
                                std::to_string(p.tolerance));
  if (p.min_size < 1) throw std::invalid_argument("the minimum cluster size must be at least 1");
  if (p.max_size < p.min_size)
    throw std::invalid_argument("the minimum cluster size (" + std::to_string(p.min_size) + ") is above the maximum (" +
                                std::to_string(p.max_size) + ")");
}

int EuclideanClusterer::find(int c) {
  while (parent_[c] != c) {
    parent_[c] = parent_[parent_[c]];
    c = parent_[c];
  }
  return c;
}

void EuclideanClusterer::cluster(const std::vector<Eigen::Vector3f>& points, const ClusterParams& params,
                                 std::vector<std::vector<int>>* clusters) {
  validate(params);
  clusters->clear();
  const std::size_t n = points.size();
  if (n == 0) return;

  // Cells of edge tolerance / sqrt(3) (a hair less, so that any two points in one cell are closer than the
  // tolerance); two points within the tolerance are at most 2 cells apart on each axis.
  const float tol = params.tolerance;
  const double cell = static_cast<double>(tol) / std::sqrt(3.0) * (1.0 - 1e-6);
  const double inv = 1.0 / cell;
  Eigen::Vector3f lo = points[0];
  for (const Eigen::Vector3f& p : points) {
    if (!p.allFinite()) throw std::invalid_argument("euclidean clustering needs finite points");
    lo = lo.cwiseMin(p);
  }
  keyed_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t c[3];
    for (int a = 0; a < 3; ++a) {
      const double k = std::floor((static_cast<double>(points[i][a]) - lo[a]) * inv);
      if (k > static_cast<double>(kMaxCell - 2))
        throw std::invalid_argument("the points span too many cells for the cluster tolerance (" + std::to_string(tol) +
                                    " m)");
      c[a] = static_cast<std::uint64_t>(k) + 2;
    }
    keyed_[i] = {packKey(c[0], c[1], c[2]), static_cast<std::uint32_t>(i)};
  }
  std::sort(keyed_.begin(), keyed_.end());

  cell_keys_.clear();
  cell_begin_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (i == 0 || keyed_[i].first != keyed_[i - 1].first) {
      cell_keys_.push_back(keyed_[i].first);
      cell_begin_.push_back(static_cast<std::uint32_t>(i));
    }
  }
  cell_begin_.push_back(static_cast<std::uint32_t>(n));
  const int m = static_cast<int>(cell_keys_.size());
  parent_.resize(m);
  std::iota(parent_.begin(), parent_.end(), 0);

  // Points in cell order, for contiguous pair tests.
  std::vector<Eigen::Vector3f> sorted(n);
  for (std::size_t i = 0; i < n; ++i) sorted[i] = points[keyed_[i].second];
  const float tol2 = tol * tol;
  auto touch = [&](int a, int b) {
    for (std::uint32_t i = cell_begin_[a]; i < cell_begin_[a + 1]; ++i) {
      const Eigen::Vector3f& p = sorted[i];
      for (std::uint32_t j = cell_begin_[b]; j < cell_begin_[b + 1]; ++j) {
        if ((p - sorted[j]).squaredNorm() <= tol2) return true;
      }
    }
    return false;
  };

  // Join each cell with its neighbours of larger key: the rest of its own x row, then 2 rows above in y of its
  // own z plane, then the 5 x 5 rows of the next 2 z planes. Rows come in increasing key order.
  for (int c = 0; c < m; ++c) {
    const std::uint64_t key = cell_keys_[c];
    const std::uint64_t cx = key & kMask, cy = (key >> kBits) & kMask, cz = key >> (2 * kBits);
    auto from = cell_keys_.begin() + c + 1;
    for (int dz = 0; dz <= 2; ++dz) {
      for (int dy = dz == 0 ? 0 : -2; dy <= 2; ++dy) {
        const std::uint64_t y = cy + dy, z = cz + dz;
        const std::uint64_t first = (dz == 0 && dy == 0) ? key + 1 : packKey(cx - 2, y, z);
        const std::uint64_t last = packKey(cx + 2, y, z);
        from = std::lower_bound(from, cell_keys_.end(), first);
        for (auto it = from; it != cell_keys_.end() && *it <= last; ++it) {
          const int d = static_cast<int>(it - cell_keys_.begin());
          const int rc = find(c), rd = find(d);
          if (rc == rd) continue;
          if (touch(c, d)) parent_[rd] = rc;
        }
      }
    }
  }

  // Points per component, then clusters within the size limits, largest first.
  sizes_.assign(m, 0);
  std::vector<int> point_root(n);
  for (int c = 0; c < m; ++c) {
    const int r = find(c);
    for (std::uint32_t i = cell_begin_[c]; i < cell_begin_[c + 1]; ++i) point_root[keyed_[i].second] = r;
    sizes_[r] += static_cast<int>(cell_begin_[c + 1] - cell_begin_[c]);
  }
  cluster_of_root_.assign(m, -1);
  std::vector<std::pair<int, int>> order;  // (size, first point index) per kept cluster
  for (std::size_t i = 0; i < n; ++i) {
    const int r = point_root[i];
    if (cluster_of_root_[r] != -1 || sizes_[r] < params.min_size || sizes_[r] > params.max_size) continue;
    cluster_of_root_[r] = static_cast<int>(order.size());
    order.emplace_back(sizes_[r], static_cast<int>(i));
  }
  std::vector<int> rank(order.size());
  std::iota(rank.begin(), rank.end(), 0);
  std::sort(rank.begin(), rank.end(), [&](int a, int b) {
    return order[a].first != order[b].first ? order[a].first > order[b].first : order[a].second < order[b].second;
  });
  std::vector<int> slot(order.size());
  for (std::size_t k = 0; k < rank.size(); ++k) slot[rank[k]] = static_cast<int>(k);
  clusters->resize(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) (*clusters)[slot[k]].reserve(order[k].first);
  for (std::size_t i = 0; i < n; ++i) {
    const int id = cluster_of_root_[point_root[i]];
    if (id >= 0) (*clusters)[slot[id]].push_back(static_cast<int>(i));
  }
}

std::vector<std::vector<int>> euclideanClusters(const std::vector<Eigen::Vector3f>& points,
                                                const ClusterParams& params) {
  EuclideanClusterer clusterer;
  std::vector<std::vector<int>> clusters;
  clusterer.cluster(points, params, &clusters);
  return clusters;
}

}  // namespace tbnpb_perception
