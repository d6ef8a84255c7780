#include "tbnpb_perception/reference.h"

#include <pcl/common/centroid.h>
#include <pcl/filters/conditional_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types_conversion.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

namespace tbnpb_perception {

namespace {

using Point = pcl::PointXYZRGB;

// One bound on one HSV channel; converts the colour with PCL's own function at every evaluation, like
// pcl::PackedHSIComparison does for HSI.
class HsvComparison : public pcl::ComparisonBase<Point> {
 public:
  enum Channel { H, S, V };
  HsvComparison(Channel channel, pcl::ComparisonOps::CompareOp op, float value) : channel_(channel), value_(value) {
    capable_ = true;
    op_ = op;
  }
  bool evaluate(const Point& point) const override {
    pcl::PointXYZHSV hsv;
    pcl::PointXYZRGBtoXYZHSV(point, hsv);
    const float x = channel_ == H ? hsv.h : channel_ == S ? hsv.s : hsv.v;
    return op_ == pcl::ComparisonOps::GE ? x >= value_ : x <= value_;
  }

 private:
  Channel channel_;
  float value_;
};

class RangeComparison : public pcl::ComparisonBase<Point> {
 public:
  RangeComparison(float min_range, float max_range) : min_(min_range), max_(max_range) { capable_ = true; }
  bool evaluate(const Point& p) const override {
    const float d2 = p.x * p.x + p.y * p.y + p.z * p.z;
    return d2 >= min_ * min_ && d2 <= max_ * max_;
  }

 private:
  float min_, max_;
};

}  // namespace

TipResult referenceDetect(const pcl::PointCloud<Point>::ConstPtr& cloud, const DetectorParams& params) {
  validate(params);
  TipResult result;
  if (!cloud || cloud->empty()) {
    result.status = TipStatus::kEmptyCloud;
    return result;
  }
  using Cmp = pcl::ComparisonOps::CompareOp;
  const HsvRange& h = params.filter.hsv;
  pcl::ConditionAnd<Point>::Ptr cond(new pcl::ConditionAnd<Point>);
  if (h.h_min <= h.h_max) {
    cond->addComparison(std::make_shared<HsvComparison>(HsvComparison::H, pcl::ComparisonOps::GE, h.h_min));
    cond->addComparison(std::make_shared<HsvComparison>(HsvComparison::H, pcl::ComparisonOps::LE, h.h_max));
  } else {
    pcl::ConditionOr<Point>::Ptr wrap(new pcl::ConditionOr<Point>);
    wrap->addComparison(std::make_shared<HsvComparison>(HsvComparison::H, pcl::ComparisonOps::GE, h.h_min));
    wrap->addComparison(std::make_shared<HsvComparison>(HsvComparison::H, pcl::ComparisonOps::LE, h.h_max));
    cond->addCondition(wrap);
  }
  cond->addComparison(std::make_shared<HsvComparison>(HsvComparison::S, Cmp::GE, h.s_min));
  cond->addComparison(std::make_shared<HsvComparison>(HsvComparison::S, Cmp::LE, h.s_max));
  cond->addComparison(std::make_shared<HsvComparison>(HsvComparison::V, Cmp::GE, h.v_min));
  cond->addComparison(std::make_shared<HsvComparison>(HsvComparison::V, Cmp::LE, h.v_max));
  const Region& g = params.filter.region;
  if (g.crop_enabled) {
    const std::pair<const char*, std::pair<float, float>> axes[] = {
        {"x", {g.min_x, g.max_x}}, {"y", {g.min_y, g.max_y}}, {"z", {g.min_z, g.max_z}}};
    for (const auto& a : axes) {
      cond->addComparison(std::make_shared<pcl::FieldComparison<Point>>(a.first, Cmp::GE, a.second.first));
      cond->addComparison(std::make_shared<pcl::FieldComparison<Point>>(a.first, Cmp::LE, a.second.second));
    }
  }
  if (g.min_range > 0.f || std::isfinite(g.max_range))
    cond->addComparison(std::make_shared<RangeComparison>(g.min_range, g.max_range));

  pcl::ConditionalRemoval<Point> removal;
  removal.setCondition(cond);
  removal.setInputCloud(cloud);
  removal.setKeepOrganized(false);
  pcl::PointCloud<Point>::Ptr filtered(new pcl::PointCloud<Point>);
  removal.filter(*filtered);

  if (params.filter.voxel_leaf > 0.f && !filtered->empty()) {
    pcl::VoxelGrid<Point> grid;
    grid.setInputCloud(filtered);
    const float leaf = params.filter.voxel_leaf;
    grid.setLeafSize(leaf, leaf, leaf);
    pcl::PointCloud<Point>::Ptr down(new pcl::PointCloud<Point>);
    grid.filter(*down);
    filtered = down;
  }
  result.num_filtered = filtered->size();
  if (filtered->empty()) {
    std::size_t finite = 0;
    for (const Point& p : *cloud) finite += pcl::isFinite(p) ? 1 : 0;
    result.status = finite == 0 ? TipStatus::kNoFinitePoint : TipStatus::kNoColourMatch;
    return result;
  }

  pcl::search::KdTree<Point>::Ptr tree(new pcl::search::KdTree<Point>);
  tree->setInputCloud(filtered);
  pcl::EuclideanClusterExtraction<Point> ece;
  ece.setClusterTolerance(params.cluster.tolerance);
  ece.setMinClusterSize(params.cluster.min_size);
  ece.setMaxClusterSize(params.cluster.max_size);
  ece.setSearchMethod(tree);
  ece.setInputCloud(filtered);
  std::vector<pcl::PointIndices> clusters;
  ece.extract(clusters);
  result.num_clusters = clusters.size();
  if (clusters.empty()) {
    result.status = TipStatus::kNoCluster;
    return result;
  }
  Eigen::Vector4f centroid = Eigen::Vector4f::Zero();
  pcl::compute3DCentroid(*filtered, clusters.front().indices, centroid);
  result.centroid = centroid.head<3>().cast<double>();
  result.cluster_size = clusters.front().indices.size();
  // Spread, for comparison with the detector's.
  std::vector<Eigen::Vector3f> pts;
  for (const int i : clusters.front().indices) pts.push_back((*filtered)[i].getVector3fMap());
  TipResult stats;
  clusterStats(pts, nullptr, &stats);
  result.stddev = stats.stddev;
  result.extent = stats.extent;
  result.status = TipStatus::kFound;
  return result;
}

}  // namespace tbnpb_perception
