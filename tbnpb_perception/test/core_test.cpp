// The core on synthetic clouds, without ROS: the colour function, clustering, the fused detector, and agreement
// with the straightforward PCL pipeline (tbnpb_perception/reference.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>
#include <set>

#include <pcl/common/point_tests.h>
#include <pcl/point_types_conversion.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include "tbnpb_perception/reference.h"
#include "tbnpb_perception/synthetic_scene.h"
#include "tbnpb_perception/tool_tip.h"

using namespace tbnpb_perception;
using Cloud = pcl::PointCloud<pcl::PointXYZRGB>;

namespace {

constexpr double kTipTolerance = 0.002;        // detector vs ground truth [m]
constexpr double kReferenceTolerance = 0.001;  // detector vs the PCL reference pipeline [m]

HsvRange redRange() {
  HsvRange r;
  r.h_min = 340.f;
  r.h_max = 20.f;
  r.s_min = 0.5f;
  r.v_min = 0.4f;
  return r;
}

DetectorParams redParams() {
  DetectorParams p;
  p.filter.hsv = redRange();
  p.cluster.tolerance = 0.02f;
  p.cluster.min_size = 30;
  return p;
}

pcl::PointXYZRGB point(float x, float y, float z, int r, int g, int b) {
  pcl::PointXYZRGB p;
  p.x = x;
  p.y = y;
  p.z = z;
  p.r = static_cast<std::uint8_t>(r);
  p.g = static_cast<std::uint8_t>(g);
  p.b = static_cast<std::uint8_t>(b);
  p.a = 255;
  return p;
}

// n points uniformly in a ball.
void addBlob(Cloud* cloud, const Eigen::Vector3f& c, float radius, int n, int r, int g, int b, std::mt19937* rng) {
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  for (int i = 0; i < n;) {
    const Eigen::Vector3f d(u(*rng), u(*rng), u(*rng));
    if (d.squaredNorm() > 1.f) continue;
    const Eigen::Vector3f p = c + radius * d;
    cloud->push_back(point(p.x(), p.y(), p.z(), r, g, b));
    ++i;
  }
}

Eigen::Vector3d meanOf(const Cloud& cloud, std::size_t begin, std::size_t end) {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (std::size_t i = begin; i < end; ++i) s += cloud[i].getVector3fMap().cast<double>();
  return s / static_cast<double>(end - begin);
}

TipResult detect(const Cloud& cloud, const DetectorParams& params) {
  ToolTipDetector detector(params);
  return detector.detect(viewOf(cloud));
}

}  // namespace

TEST(Colour, ConversionIsPclsExactly) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> c(0, 255);
  for (int i = 0; i < 200000; ++i) {
    const pcl::PointXYZRGB p = point(0, 0, 1, c(rng), c(rng), c(rng));
    pcl::PointXYZHSV ref;
    pcl::PointXYZRGBtoXYZHSV(p, ref);
    const Hsv ours = rgbToHsv(p.r, p.g, p.b);
    ASSERT_EQ(ours.h, ref.h) << "rgb " << int(p.r) << " " << int(p.g) << " " << int(p.b);
    ASSERT_EQ(ours.s, ref.s);
    ASSERT_EQ(ours.v, ref.v);
  }
}

TEST(Colour, FastFilterEqualsPureFunctionOnEveryColour) {
  HsvRange green;
  green.h_min = 90.f;
  green.h_max = 150.f;
  green.s_min = 0.3f;
  green.s_max = 0.9f;
  green.v_min = 0.2f;
  green.v_max = 0.8f;
  HsvRange full;  // every hue: the table alone decides
  full.s_min = 0.5f;
  full.v_min = 0.5f;
  for (const HsvRange& range : {redRange(), green, full}) {
    FilterParams fp;
    fp.hsv = range;
    const ColorFilter filter(fp);
    std::size_t passed = 0;
    for (int r = 0; r < 256; ++r) {
      for (int g = 0; g < 256; ++g) {
        for (int b = 0; b < 256; ++b) {
          const bool fast = filter.colourPasses(r, g, b);
          passed += fast;
          if (fast != colourPasses(r, g, b, range))
            FAIL() << "rgb " << r << " " << g << " " << b << " range h " << range.h_min << ".." << range.h_max;
        }
      }
    }
    EXPECT_GT(passed, 100000u) << "the range selects too little to be a meaningful check";
    EXPECT_LT(passed, 16777216u * 9 / 10);
  }
}

TEST(Colour, HueWrapsAroundZero) {
  HsvRange red = redRange();
  EXPECT_TRUE(colourPasses(230, 30, 60, red));    // hue ~351
  EXPECT_TRUE(colourPasses(230, 60, 30, red));    // hue ~9
  EXPECT_FALSE(colourPasses(230, 130, 30, red));  // orange, hue ~30
  EXPECT_FALSE(colourPasses(200, 40, 160, red));  // magenta, hue ~315
  EXPECT_FALSE(colourPasses(30, 200, 200, red));  // cyan
  HsvRange inverse = red;                         // 20..340: everything but red
  std::swap(inverse.h_min, inverse.h_max);
  EXPECT_FALSE(colourPasses(230, 30, 60, inverse));
  EXPECT_FALSE(colourPasses(230, 60, 30, inverse));
  EXPECT_TRUE(colourPasses(230, 130, 30, inverse));
  EXPECT_TRUE(colourPasses(30, 200, 200, inverse));

  // One blob half at hue ~351 and half at hue ~9 is one tip, centred between the halves.
  std::mt19937 rng(3);
  Cloud cloud;
  addBlob(&cloud, {0.f, 0.f, 1.f}, 0.02f, 300, 230, 30, 60, &rng);
  addBlob(&cloud, {0.02f, 0.f, 1.f}, 0.02f, 300, 230, 60, 30, &rng);
  addBlob(&cloud, {0.3f, 0.f, 1.f}, 0.02f, 900, 230, 130, 30, &rng);  // larger orange blob
  const TipResult res = detect(cloud, redParams());
  ASSERT_TRUE(res.found()) << toString(res.status);
  EXPECT_EQ(res.cluster_size, 600u);
  EXPECT_NEAR((res.centroid - meanOf(cloud, 0, 600)).norm(), 0.0, 1e-6);
  DetectorParams only_351 = redParams();
  only_351.filter.hsv.h_max = 0.f;  // 340..0: wraps, but excludes the hue ~9 half
  EXPECT_EQ(detect(cloud, only_351).cluster_size, 300u);
  DetectorParams no_wrap = redParams();
  no_wrap.filter.hsv.h_min = 0.f;  // 0..20: the hue ~9 half only
  EXPECT_EQ(detect(cloud, no_wrap).cluster_size, 300u);
}

TEST(Detector, FindsTheTipAmongDistractors) {
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    SceneParams sp;
    sp.seed = seed;
    sp.tip_center = Eigen::Vector3f(0.05f * seed - 0.1f, -0.05f, 0.8f + 0.1f * seed);
    const Scene scene = makeScene(sp);
    ASSERT_GT(scene.tip_points, 300u);
    ASSERT_GT(scene.distractor_points, 30u) << "the same-colour distractor must be a cluster of its own";
    const TipResult res = detect(*scene.cloud, redParams());
    ASSERT_TRUE(res.found()) << toString(res.status);
    EXPECT_LT((res.centroid - scene.tip_centroid).norm(), kTipTolerance) << "seed " << seed;
    EXPECT_GE(res.num_clusters, 2u) << "the distractor blob should be a second cluster";
    EXPECT_NEAR(static_cast<double>(res.cluster_size), static_cast<double>(scene.tip_points), 0.02 * scene.tip_points);
    EXPECT_GT(res.extent.maxCoeff(), sp.tip_radius);  // the visible cap spans about a diameter
    EXPECT_LT(res.extent.maxCoeff(), 2.5 * sp.tip_radius);
    EXPECT_GT(res.stddev.minCoeff(), 0.0);
  }
}

TEST(Detector, WithoutTheTipTheSmallerSameColourBlobWins) {
  SceneParams sp;
  sp.tip_center = Eigen::Vector3f(0.f, 0.f, -1.f);  // behind the camera: not seen
  const Scene scene = makeScene(sp);
  ASSERT_EQ(scene.tip_points, 0u);
  const TipResult res = detect(*scene.cloud, redParams());
  ASSERT_TRUE(res.found());
  EXPECT_LT((res.centroid - scene.distractor_centroid).norm(), kTipTolerance);
}

TEST(Detector, UnorganisedInputGivesTheSameTip) {
  const Scene scene = makeScene(SceneParams());
  Cloud shuffled = *scene.cloud;
  std::mt19937 rng(5);
  std::shuffle(shuffled.points.begin(), shuffled.points.end(), rng);
  shuffled.width = static_cast<std::uint32_t>(shuffled.size());
  shuffled.height = 1;
  const TipResult a = detect(*scene.cloud, redParams()), b = detect(shuffled, redParams());
  ASSERT_TRUE(a.found() && b.found());
  EXPECT_EQ(a.cluster_size, b.cluster_size);
  EXPECT_LT((a.centroid - b.centroid).norm(), 1e-6);
}

TEST(Detector, EqualsThePclReferencePipeline) {
  struct Case {
    std::uint32_t seed;
    Eigen::Vector3f tip;
    float voxel;
    bool crop;
    float max_range;
  };
  const Case cases[] = {{1, {0.05f, -0.05f, 0.9f}, 0.f, false, 5.f},
                        {2, {-0.1f, 0.02f, 1.1f}, 0.f, true, 5.f},
                        {3, {0.15f, -0.1f, 0.7f}, 0.005f, false, 5.f},
                        {4, {0.f, 0.f, 1.f}, 0.f, false, 1.15f},
                        {5, {0.2f, 0.1f, 1.3f}, 0.01f, true, 2.f}};
  for (const Case& c : cases) {
    SceneParams sp;
    sp.seed = c.seed;
    sp.tip_center = c.tip;
    const Scene scene = makeScene(sp);
    DetectorParams p = redParams();
    p.filter.voxel_leaf = c.voxel;
    p.filter.region.crop_enabled = c.crop;
    p.filter.region.max_range = c.max_range;
    if (c.voxel > 0.f) p.cluster.min_size = 5;
    const TipResult ours = detect(*scene.cloud, p);
    const TipResult ref = referenceDetect(scene.cloud, p);
    ASSERT_TRUE(ours.found()) << "seed " << c.seed << ": " << toString(ours.status);
    ASSERT_TRUE(ref.found()) << "seed " << c.seed << ": " << toString(ref.status);
    EXPECT_LT((ours.centroid - ref.centroid).norm(), kReferenceTolerance) << "seed " << c.seed;
    EXPECT_EQ(ours.cluster_size, ref.cluster_size) << "seed " << c.seed;
    EXPECT_EQ(ours.num_clusters, ref.num_clusters) << "seed " << c.seed;
    EXPECT_EQ(ours.num_filtered, ref.num_filtered) << "seed " << c.seed;
    if (c.voxel == 0.f) {
      EXPECT_LT((ours.centroid - scene.tip_centroid).norm(), kTipTolerance) << "seed " << c.seed;
    }
  }
}

TEST(Clustering, SameClustersAsPclOnRandomPoints) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.f, 0.5f);
  for (float tol : {0.008f, 0.012f, 0.016f}) {
    std::vector<Eigen::Vector3f> pts;
    pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
    for (int i = 0; i < 3000; ++i) {
      pts.emplace_back(u(rng), u(rng), 0.2f * u(rng));
      cloud->push_back(pcl::PointXYZ(pts.back().x(), pts.back().y(), pts.back().z()));
    }
    ClusterParams cp;
    cp.tolerance = tol;
    cp.min_size = 2;
    cp.max_size = 2000;
    const std::vector<std::vector<int>> ours = euclideanClusters(pts, cp);
    pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
    tree->setInputCloud(cloud);
    pcl::EuclideanClusterExtraction<pcl::PointXYZ> ece;
    ece.setClusterTolerance(tol);
    ece.setMinClusterSize(cp.min_size);
    ece.setMaxClusterSize(cp.max_size);
    ece.setSearchMethod(tree);
    ece.setInputCloud(cloud);
    std::vector<pcl::PointIndices> ref;
    ece.extract(ref);
    ASSERT_EQ(ours.size(), ref.size()) << "tolerance " << tol;
    ASSERT_GT(ours.size(), 3u) << "tolerance " << tol << ": too few clusters to be a meaningful check";
    std::set<std::vector<int>> a(ours.begin(), ours.end()), b;
    for (const pcl::PointIndices& c : ref) b.insert(c.indices);  // PCL sorts each cluster's indices
    EXPECT_EQ(a, b) << "tolerance " << tol;
    for (std::size_t k = 1; k < ours.size(); ++k) EXPECT_GE(ours[k - 1].size(), ours[k].size());
  }
}

TEST(Clustering, SizeLimitsDropClusters) {
  std::mt19937 rng(2);
  Cloud cloud;
  addBlob(&cloud, {0.f, 0.f, 1.f}, 0.02f, 400, 230, 30, 40, &rng);
  addBlob(&cloud, {0.3f, 0.f, 1.f}, 0.02f, 100, 230, 30, 40, &rng);
  DetectorParams p = redParams();
  p.cluster.max_size = 300;  // the large blob is too large: the small one is the tip
  TipResult res = detect(cloud, p);
  ASSERT_TRUE(res.found());
  EXPECT_EQ(res.cluster_size, 100u);
  EXPECT_EQ(res.num_clusters, 1u);
  EXPECT_LT((res.centroid - meanOf(cloud, 400, 500)).norm(), 1e-6);
  p.cluster.min_size = 150;
  res = detect(cloud, p);
  EXPECT_EQ(res.status, TipStatus::kNoCluster);
  EXPECT_EQ(referenceDetect(cloud.makeShared(), p).status, TipStatus::kNoCluster);
}

TEST(Degenerate, EmptyAllNanAndColourlessCloudsGiveNoTip) {
  const DetectorParams p = redParams();
  Cloud empty;
  EXPECT_EQ(detect(empty, p).status, TipStatus::kEmptyCloud);
  EXPECT_EQ(referenceDetect(empty.makeShared(), p).status, TipStatus::kEmptyCloud);
  EXPECT_FALSE(detect(empty, p).found());

  const float nan = std::numeric_limits<float>::quiet_NaN();
  Cloud nans(64, 48, point(nan, nan, nan, 230, 30, 40));  // red, but no depth anywhere
  EXPECT_EQ(detect(nans, p).status, TipStatus::kNoFinitePoint);
  EXPECT_EQ(referenceDetect(nans.makeShared(), p).status, TipStatus::kNoFinitePoint);

  Cloud grey(64, 48, point(0.f, 0.f, 1.f, 120, 120, 120));
  EXPECT_EQ(detect(grey, p).status, TipStatus::kNoColourMatch);
  EXPECT_EQ(referenceDetect(grey.makeShared(), p).status, TipStatus::kNoColourMatch);

  Cloud one;
  one.push_back(point(0.f, 0.f, 1.f, 230, 30, 40));
  EXPECT_EQ(detect(one, p).status, TipStatus::kNoCluster);
  DetectorParams p1 = p;
  p1.cluster.min_size = 1;
  const TipResult r1 = detect(one, p1);
  ASSERT_TRUE(r1.found());
  EXPECT_EQ(r1.cluster_size, 1u);
  EXPECT_EQ(r1.extent, Eigen::Vector3d::Zero());

  // Red points without depth among red points with depth: only the finite ones count.
  std::mt19937 rng(4);
  Cloud mixed;
  addBlob(&mixed, {0.f, 0.f, 1.f}, 0.02f, 200, 230, 30, 40, &rng);
  for (int i = 0; i < 500; ++i) mixed.push_back(point(nan, 0.f, nan, 230, 30, 40));
  const TipResult rm = detect(mixed, p);
  ASSERT_TRUE(rm.found());
  EXPECT_EQ(rm.cluster_size, 200u);
  EXPECT_TRUE(rm.centroid.allFinite());
}

TEST(Filter, OrganisedOutputKeepsTheGridAndDropsNan) {
  const Scene scene = makeScene(SceneParams());
  FilterParams fp;
  fp.hsv = redRange();
  const Cloud organised = filterCloud(*scene.cloud, fp, true);
  EXPECT_EQ(organised.width, scene.cloud->width);
  EXPECT_EQ(organised.height, scene.cloud->height);
  EXPECT_FALSE(organised.is_dense);
  const Cloud list = filterCloud(*scene.cloud, fp, false);
  EXPECT_EQ(list.height, 1u);
  EXPECT_EQ(list.width, list.size());
  std::size_t finite = 0;
  for (const pcl::PointXYZRGB& q : organised) finite += pcl::isFinite(q);
  EXPECT_EQ(finite, list.size());
  EXPECT_GE(list.size(), scene.tip_points + scene.distractor_points);
  for (const pcl::PointXYZRGB& q : list) {
    ASSERT_TRUE(pcl::isFinite(q));
    ASSERT_TRUE(colourPasses(q.r, q.g, q.b, fp.hsv));
  }
}

TEST(Filter, RegionLimitsSelectTheirPoints) {
  const Scene scene = makeScene(SceneParams());  // tip at z 0.9, distractor at z 1.2
  DetectorParams p = redParams();
  p.filter.region.max_range = 1.1f;  // the distractor is beyond
  TipResult res = detect(*scene.cloud, p);
  ASSERT_TRUE(res.found());
  EXPECT_EQ(res.num_clusters, 1u);
  EXPECT_LT((res.centroid - scene.tip_centroid).norm(), kTipTolerance);
  p.filter.region.min_range = 1.1f;
  p.filter.region.max_range = 5.f;  // only the distractor remains
  res = detect(*scene.cloud, p);
  ASSERT_TRUE(res.found());
  EXPECT_LT((res.centroid - scene.distractor_centroid).norm(), kTipTolerance);
  p = redParams();
  p.filter.region.crop_enabled = true;
  p.filter.region.min_x = 0.2f;  // a box away from both red objects
  EXPECT_EQ(detect(*scene.cloud, p).status, TipStatus::kNoColourMatch);
}

TEST(Params, AbsurdValuesAreRefused) {
  auto expectThrow = [](auto change) {
    DetectorParams p = redParams();
    change(&p);
    EXPECT_THROW(validate(p), std::invalid_argument);
    EXPECT_THROW(ToolTipDetector{p}, std::invalid_argument);
  };
  expectThrow([](DetectorParams* p) { p->filter.hsv.s_min = 0.9f, p->filter.hsv.s_max = 0.1f; });
  expectThrow([](DetectorParams* p) { p->filter.hsv.v_max = 1.5f; });
  expectThrow([](DetectorParams* p) { p->filter.hsv.h_min = 400.f; });
  expectThrow([](DetectorParams* p) { p->filter.hsv.h_max = std::numeric_limits<float>::quiet_NaN(); });
  expectThrow([](DetectorParams* p) { p->filter.region.crop_enabled = true, p->filter.region.min_z = 5.f; });
  expectThrow([](DetectorParams* p) { p->filter.region.min_range = 2.f, p->filter.region.max_range = 1.f; });
  expectThrow([](DetectorParams* p) { p->filter.voxel_leaf = -0.01f; });
  expectThrow([](DetectorParams* p) { p->cluster.tolerance = 0.f; });
  expectThrow([](DetectorParams* p) { p->cluster.min_size = 100, p->cluster.max_size = 10; });
  expectThrow([](DetectorParams* p) { p->cluster.min_size = 0; });
  EXPECT_NO_THROW(validate(redParams()));
  // A refused setParams keeps the previous parameters.
  ToolTipDetector d(redParams());
  DetectorParams bad = redParams();
  bad.cluster.tolerance = -1.f;
  EXPECT_THROW(d.setParams(bad), std::invalid_argument);
  EXPECT_EQ(d.params().cluster.tolerance, 0.02f);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
