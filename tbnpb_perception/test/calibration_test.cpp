// The colour calibration's core (no ROS): percentiles, the HSV fit with hue wrap-around, the selections, the
// parameter file it writes, and that the fitted bounds make the detector find a cloth of any colour.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

#include "tbnpb_perception/color_calibration.h"
#include "tbnpb_perception/synthetic_scene.h"
#include "tbnpb_perception/tool_tip.h"

using namespace tbnpb_perception;

namespace {

constexpr double kTipTolerance = 0.002;  // [m] the detector on a synthetic scene (as core_test's)

std::vector<Hsv> coloursAround(int r, int g, int b, int noise, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> d(-noise, noise);
  auto ch = [&](int v) { return static_cast<std::uint8_t>(std::min(255, std::max(0, v + d(rng)))); };
  std::vector<Hsv> out;
  for (int i = 0; i < n; ++i) out.push_back(rgbToHsv(ch(r), ch(g), ch(b)));
  return out;
}

std::vector<Hsv> selectedColours(const CloudView& view, const std::vector<std::uint32_t>& idx) {
  std::vector<Hsv> out;
  for (std::uint32_t i : idx) out.push_back(hsvAt(view, i));
  return out;
}

std::string readFile(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace

TEST(Calibration, Percentiles) {
  EXPECT_TRUE(std::isnan(percentile({}, 50.f)));
  EXPECT_FLOAT_EQ(percentile({3.f}, 2.f), 3.f);
  EXPECT_FLOAT_EQ(percentile({4.f, 1.f, 3.f, 2.f, 5.f}, 0.f), 1.f);
  EXPECT_FLOAT_EQ(percentile({4.f, 1.f, 3.f, 2.f, 5.f}, 50.f), 3.f);
  EXPECT_FLOAT_EQ(percentile({4.f, 1.f, 3.f, 2.f, 5.f}, 100.f), 5.f);
  EXPECT_FLOAT_EQ(percentile({0.f, 10.f}, 25.f), 2.5f);
}

TEST(Calibration, RedWrapsThroughZero) {
  // the simulator's red: hue ~357 deg, its noisy samples either side of 0
  const std::vector<Hsv> red = coloursAround(220, 25, 35, 12, 2000, 1);
  int below = 0, above = 0;
  for (const Hsv& c : red) (c.h < 180.f ? below : above) += 1;
  ASSERT_GT(below, 50) << "the samples do not straddle 0 deg";
  ASSERT_GT(above, 50);
  CalibrationParams p;
  const HsvFit fit = fitHsvRange(red, p);
  EXPECT_TRUE(fit.wraps()) << fit.range.h_min << " .. " << fit.range.h_max;
  EXPECT_GT(fit.range.h_min, 330.f);
  EXPECT_LT(fit.range.h_max, 30.f);
  EXPECT_NEAR(fit.hue_centre, 357.f, 2.f);
  EXPECT_EQ(fit.cloth_points, red.size());
  // 2 .. 98 percentiles widened by the margins: all of the samples pass, and colours 40 deg off do not
  EXPECT_EQ(countPassing(red, fit.range), red.size());
  EXPECT_FALSE(hsvInRange(Hsv{40.f, 0.8f, 0.8f}, fit.range));   // orange
  EXPECT_FALSE(hsvInRange(Hsv{310.f, 0.8f, 0.8f}, fit.range));  // magenta
  EXPECT_FALSE(hsvInRange(Hsv{357.f, 0.1f, 0.8f}, fit.range));  // pale: below s_min
  EXPECT_NEAR(fit.range.s_min, fit.s_low - p.saturation_margin, 1e-6);
  EXPECT_EQ(fit.range.s_max, 1.f);  // clamped
  EXPECT_NO_THROW(validate(FilterParams{fit.range, Region(), 0.f}));
}

TEST(Calibration, GreenDoesNotWrapAndNarrowMarginsNarrowTheRange) {
  const std::vector<Hsv> green = coloursAround(40, 180, 60, 8, 1000, 2);
  CalibrationParams p;
  const HsvFit fit = fitHsvRange(green, p);
  EXPECT_FALSE(fit.wraps());
  EXPECT_LT(fit.range.h_min, fit.hue_centre);
  EXPECT_GT(fit.range.h_max, fit.hue_centre);
  EXPECT_NEAR(fit.range.h_max - fit.range.h_min, fit.hue_spread + 2 * p.hue_margin, 1e-3);
  p.hue_margin = 0.f;
  p.low_percentile = 25.f;
  p.high_percentile = 75.f;
  const HsvFit narrow = fitHsvRange(green, p);
  EXPECT_LT(narrow.range.h_max - narrow.range.h_min, fit.range.h_max - fit.range.h_min - 20.f);
  const std::size_t passing = countPassing(green, narrow.range);
  EXPECT_GT(passing, green.size() / 3);
  EXPECT_LT(passing, green.size() * 2 / 3 + 100);  // hue alone cuts to about the middle half
}

TEST(Calibration, RefusesWhatIsNotOneColour) {
  CalibrationParams p;
  EXPECT_THROW(fitHsvRange(coloursAround(220, 25, 35, 5, 20, 3), p), std::invalid_argument);     // too few
  EXPECT_THROW(fitHsvRange(coloursAround(128, 128, 128, 3, 500, 4), p), std::invalid_argument);  // grey: no hue
  // red, green and blue, none of them 40%: not one colour
  std::vector<Hsv> three = coloursAround(220, 25, 35, 5, 300, 6), green = coloursAround(40, 180, 60, 5, 250, 7),
                   blue = coloursAround(30, 70, 200, 5, 250, 10);
  three.insert(three.end(), green.begin(), green.end());
  three.insert(three.end(), blue.begin(), blue.end());
  EXPECT_THROW(fitHsvRange(three, p), std::invalid_argument);
  three.resize(300 + 150);  // red 2/3 of them: red fitted
  EXPECT_EQ(fitHsvRange(three, p).cloth_points, 300u);
  // a third grey (a shaft) beside the red: the red fitted alone
  std::vector<Hsv> shaft = coloursAround(220, 25, 35, 5, 600, 8), grey = coloursAround(70, 70, 80, 3, 300, 9);
  shaft.insert(shaft.end(), grey.begin(), grey.end());
  const HsvFit with_shaft = fitHsvRange(shaft, p);
  EXPECT_EQ(with_shaft.cloth_points, 600u);
  EXPECT_GT(with_shaft.range.s_min, 0.6f) << "the grey pulled s_min down";
  std::vector<Hsv> rainbow;
  for (int i = 0; i < 720; ++i) rainbow.push_back(Hsv{static_cast<float>(i % 360), 0.8f, 0.8f});
  try {
    fitHsvRange(rainbow, p);
    FAIL() << "a rainbow was fitted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not mostly one colour"), std::string::npos) << e.what();
  }
  CalibrationParams bad;
  bad.low_percentile = 90.f;
  bad.high_percentile = 10.f;
  EXPECT_THROW(fitHsvRange(coloursAround(220, 25, 35, 5, 500, 5), bad), std::invalid_argument);
}

TEST(Calibration, AWideSpreadGivesTheWholeCircle) {
  // hues over 160 deg (most at one), widened by 179 deg either side: more than the whole circle
  std::vector<Hsv> wide;
  for (int i = 0; i < 3000; ++i) wide.push_back(Hsv{static_cast<float>((i % 300) * 0.5 + 10.0 * (i % 2)), 0.8f, 0.8f});
  for (int i = 0; i < 3000; ++i) wide.push_back(Hsv{60.f, 0.8f, 0.8f});  // most of them at one hue: one colour
  CalibrationParams p;
  p.low_percentile = 0.f;
  p.high_percentile = 100.f;
  p.hue_margin = 179.f;
  const HsvFit fit = fitHsvRange(wide, p);
  EXPECT_EQ(fit.range.h_min, 0.f);
  EXPECT_EQ(fit.range.h_max, 360.f);
}

TEST(Calibration, FittedBoundsFindACyanClothTheRedOnesMiss) {
  SceneParams sp;  // among the clutter: a blue box, a green one, orange and magenta balls, a pale blue wall patch
  sp.tip_r = 30;
  sp.tip_g = 190;
  sp.tip_b = 200;  // a cyan cloth
  sp.distractor = false;
  const Scene scene = makeScene(sp);
  const CloudView view = viewOf(*scene.cloud);
  ToolTipDetector red;  // the shipped red bounds
  DetectorParams dp;
  dp.filter.hsv = HsvRange{340.f, 20.f, 0.5f, 1.f, 0.4f, 1.f};
  red.setParams(dp);
  const TipResult before = red.detect(view);
  EXPECT_FALSE(before.found() && (before.centroid - scene.tip_centroid).norm() < 0.05)
      << "the red bounds already find the cyan cloth: the test shows nothing";
  // the user's point: the cloth's centre, radius a little over the cloth's
  const std::vector<std::uint32_t> idx = pointsNear(view, sp.tip_center, sp.tip_radius + 0.01f);
  ASSERT_GE(idx.size(), scene.tip_points);
  const HsvFit fit = fitHsvRange(selectedColours(view, idx), CalibrationParams());
  EXPECT_FALSE(fit.wraps());
  EXPECT_NEAR(fit.hue_centre, rgbToHsv(30, 190, 200).h, 3.f);
  dp.filter.hsv = fit.range;
  ToolTipDetector calibrated(dp);
  const TipResult after = calibrated.detect(view);
  ASSERT_TRUE(after.found()) << toString(after.status);
  EXPECT_LT((after.centroid - scene.tip_centroid).norm(), kTipTolerance);
}

TEST(Calibration, FittedBoundsOfTheRedTipAmongClutterFindIt) {
  SceneParams sp;  // red tip, a red distractor (smaller), orange and magenta clutter
  const Scene scene = makeScene(sp);
  const CloudView view = viewOf(*scene.cloud);
  const std::vector<std::uint32_t> idx = pointsNear(view, sp.tip_center, sp.tip_radius + 0.01f);
  const HsvFit fit = fitHsvRange(selectedColours(view, idx), CalibrationParams());
  EXPECT_TRUE(fit.wraps());
  DetectorParams dp;
  dp.filter.hsv = fit.range;
  ToolTipDetector detector(dp);
  const TipResult r = detector.detect(view);
  ASSERT_TRUE(r.found()) << toString(r.status);
  EXPECT_LT((r.centroid - scene.tip_centroid).norm(), kTipTolerance);
}

TEST(Calibration, TheCentreClusterIsTheNearestThing) {
  SceneParams sp;
  sp.tip_center = Eigen::Vector3f(0.f, 0.f, 0.7f);  // held up in the middle of the image, before the clutter
  sp.distractor = false;
  const Scene scene = makeScene(sp);
  const CloudView view = viewOf(*scene.cloud);
  CentreSelection sel;
  const std::vector<std::uint32_t> idx = centreCluster(view, sel);
  // the cloth and the grey shaft it hangs from, nothing behind them
  std::size_t on_tip = 0, on_shaft = 0;
  for (std::uint32_t i : idx) {
    const Eigen::Vector3f p = view.xyz(i);
    if ((p - sp.tip_center).norm() < sp.tip_radius + 0.005f) {
      ++on_tip;
    } else if (std::abs(p.x()) < 0.012f && std::abs(p.z() - 0.7f) < 0.012f && p.y() < 0.f) {
      ++on_shaft;
    }
  }
  EXPECT_GE(on_tip, scene.tip_points * 95 / 100);
  EXPECT_EQ(on_tip + on_shaft, idx.size()) << "the selection holds points off the cloth and its shaft";
  const HsvFit fit = fitHsvRange(selectedColours(view, idx), CalibrationParams());
  EXPECT_TRUE(fit.wraps());
  EXPECT_LE(fit.cloth_points, on_tip) << "the shaft's grey was taken for the cloth";
  DetectorParams dp;
  dp.filter.hsv = fit.range;
  ToolTipDetector detector(dp);
  const TipResult r = detector.detect(view);
  ASSERT_TRUE(r.found()) << toString(r.status);
  EXPECT_LT((r.centroid - scene.tip_centroid).norm(), kTipTolerance);
  // nothing within the depth range: empty
  sel.min_depth = 0.1f;
  sel.max_depth = 0.2f;
  EXPECT_TRUE(centreCluster(view, sel).empty());
  // an unorganised cloud has no image centre
  pcl::PointCloud<pcl::PointXYZRGB> flat = *scene.cloud;
  flat.width = static_cast<std::uint32_t>(flat.size());
  flat.height = 1;
  EXPECT_THROW(centreCluster(viewOf(flat), CentreSelection()), std::invalid_argument);
  sel.window = 0.f;
  EXPECT_THROW(centreCluster(view, sel), std::invalid_argument);
  EXPECT_THROW(pointsNear(view, sp.tip_center, 0.f), std::invalid_argument);
}

TEST(Calibration, WritesTheParameterFileFormat) {
  const std::string base = readFile(TBNPB_PERCEPTION_CONFIG_DIR "/tool_tip_perception.yaml");
  ASSERT_NE(base.find("h_min:"), std::string::npos);
  const HsvRange r{350.f, 12.5f, 0.45f, 1.f, 0.2f, 0.95f};
  const std::string out = calibratedYaml(base, r, "fitted here\nto 1000 points");
  EXPECT_EQ(out.rfind("# fitted here\n# to 1000 points\n", 0), 0u) << out;
  EXPECT_NE(out.find("\nh_min: 350.000\n"), std::string::npos) << out;
  EXPECT_NE(out.find("\nh_max: 12.500\n"), std::string::npos) << out;
  EXPECT_NE(out.find("\ns_min: 0.450\n"), std::string::npos) << out;
  EXPECT_NE(out.find("\nv_max: 0.950\n"), std::string::npos) << out;
  EXPECT_EQ(out.find("h_min: 340.0"), std::string::npos) << "the old value stayed";
  // every other line of the base kept, in order
  std::istringstream lines(base);
  std::string line;
  size_t at = 0;
  while (std::getline(lines, line)) {
    if (line.rfind("h_", 0) == 0 || line.rfind("s_", 0) == 0 || line.rfind("v_", 0) == 0) continue;
    const size_t found = out.find(line + "\n", at);
    ASSERT_NE(found, std::string::npos) << "lost: " << line;
    at = found;
  }
  // a base without them gets them at the end; one with a key twice is refused
  const std::string bare = calibratedYaml("cluster_tolerance: 0.02\n", r, "");
  EXPECT_EQ(bare.rfind("cluster_tolerance: 0.02\n", 0), 0u);
  EXPECT_NE(bare.find("\nv_min: 0.200\n"), std::string::npos);
  EXPECT_THROW(calibratedYaml("h_min: 1\nh_min: 2\n", r, ""), std::invalid_argument);
}

TEST(Calibration, WritesFilesWholeOrNotAtAll) {
  char tmpl[] = "/tmp/calibration_test_XXXXXX";
  const char* d = ::mkdtemp(tmpl);
  ASSERT_NE(d, nullptr);
  const std::string dir = d, path = dir + "/c.yaml";
  writeFileAtomically(path, "a: 1\n");
  writeFileAtomically(path, "a: 2\n");
  EXPECT_EQ(readFile(path), "a: 2\n");
  EXPECT_THROW(writeFileAtomically(dir + "/missing/c.yaml", "a: 3\n"), std::runtime_error);
  std::remove(path.c_str());
  EXPECT_EQ(::rmdir(dir.c_str()), 0) << "a temporary file was left behind";
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
