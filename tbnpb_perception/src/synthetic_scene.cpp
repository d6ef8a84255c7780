#include "tbnpb_perception/synthetic_scene.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace tbnpb_perception {

namespace {

enum Label { kBackground = 0, kTip = 1, kDistractor = 2 };

struct Rgb {
  int r, g, b;
};

struct Sphere {
  Eigen::Vector3f c;
  float r;
  Rgb rgb;
  Label label;
};

struct Box {
  Eigen::Vector3f lo, hi;
  Rgb rgb;
};

// Nearest positive hit distance along the ray (origin 0, direction d), or +inf.
float hitSphere(const Sphere& s, const Eigen::Vector3f& d) {
  const float a = d.squaredNorm(), b = -2.f * d.dot(s.c), c = s.c.squaredNorm() - s.r * s.r;
  const float disc = b * b - 4.f * a * c;
  if (disc < 0.f) return std::numeric_limits<float>::infinity();
  const float t = (-b - std::sqrt(disc)) / (2.f * a);
  return t > 0.f ? t : std::numeric_limits<float>::infinity();
}

float hitBox(const Box& box, const Eigen::Vector3f& d) {
  float t0 = 0.f, t1 = std::numeric_limits<float>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-9f) {
      if (0.f < box.lo[a] || 0.f > box.hi[a]) return std::numeric_limits<float>::infinity();
      continue;
    }
    float ta = box.lo[a] / d[a], tb = box.hi[a] / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return std::numeric_limits<float>::infinity();
  }
  return t0 > 0.f ? t0 : std::numeric_limits<float>::infinity();
}

}  // namespace

Scene makeScene(const SceneParams& sp) {
  std::mt19937 rng(sp.seed);
  std::normal_distribution<float> depth_noise(0.f, std::max(sp.depth_noise, 0.f));
  std::uniform_int_distribution<int> colour_noise(-std::abs(sp.colour_noise), std::abs(sp.colour_noise));
  std::uniform_real_distribution<float> unit(0.f, 1.f);

  std::vector<Sphere> spheres;
  std::vector<Box> boxes;
  const Rgb tip{sp.tip_r, sp.tip_g, sp.tip_b};
  spheres.push_back({sp.tip_center, sp.tip_radius, tip, kTip});
  // The tool's shaft, grey, up from the tip.
  const Eigen::Vector3f& t = sp.tip_center;
  boxes.push_back({{t.x() - 0.008f, t.y() - 0.45f, t.z() - 0.008f},
                   {t.x() + 0.008f, t.y() - sp.tip_radius * 0.8f, t.z() + 0.008f},
                   {70, 70, 80}});
  if (sp.distractor) spheres.push_back({{-0.3f, -0.1f, 1.2f}, 0.012f, tip, kDistractor});
  if (sp.clutter) {
    boxes.push_back({{-0.7f, 0.25f, 0.8f}, {0.7f, 0.3f, 1.8f}, {200, 200, 192}});     // table top
    boxes.push_back({{-0.45f, 0.1f, 1.0f}, {-0.3f, 0.25f, 1.15f}, {40, 160, 60}});    // green box
    boxes.push_back({{0.25f, 0.03f, 1.1f}, {0.42f, 0.25f, 1.3f}, {40, 60, 180}});     // blue box
    boxes.push_back({{-0.1f, 0.17f, 1.35f}, {0.05f, 0.25f, 1.5f}, {200, 150, 150}});  // pale pink (low saturation)
    spheres.push_back({{0.3f, -0.02f, 1.0f}, 0.04f, {230, 110, 20}, kBackground});    // orange (hue ~26 deg)
    spheres.push_back({{-0.15f, 0.19f, 1.1f}, 0.05f, {210, 30, 150}, kBackground});   // magenta (hue ~320 deg)
    spheres.push_back({{0.15f, 0.2f, 1.25f}, 0.05f, {90, 20, 20}, kBackground});      // dark red (value ~0.35)
  }

  Scene scene;
  scene.cloud.reset(new pcl::PointCloud<pcl::PointXYZRGB>(sp.width, sp.height));
  pcl::PointCloud<pcl::PointXYZRGB>& cloud = *scene.cloud;
  cloud.is_dense = false;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  Eigen::Vector3d tip_sum = Eigen::Vector3d::Zero(), dis_sum = Eigen::Vector3d::Zero();
  const Rgb wall[] = {{128, 128, 128}, {200, 180, 150}, {230, 120, 30}, {200, 40, 160}, {150, 180, 220}};
  for (int v = 0; v < sp.height; ++v) {
    for (int u = 0; u < sp.width; ++u) {
      const Eigen::Vector3f d(static_cast<float>((u - sp.cx) / sp.fx), static_cast<float>((v - sp.cy) / sp.fy), 1.f);
      // Background: a wall at 2.5 m with patches of colour, and a floor 0.6 m below the camera.
      float best = 2.5f;
      Rgb rgb = wall[(static_cast<int>(std::floor(d.x() * best / 0.3f)) * 7 +
                      static_cast<int>(std::floor(d.y() * best / 0.3f)) * 3 + 100) %
                     5];
      if (sp.clutter && d.y() > 0.f && 0.6f / d.y() < best) {
        best = 0.6f / d.y();
        rgb = {100, 110, 100};
      }
      Label label = kBackground;
      for (const Box& b : boxes) {
        const float h = hitBox(b, d);
        if (h < best) {
          best = h;
          rgb = b.rgb;
          label = kBackground;
        }
      }
      for (const Sphere& s : spheres) {
        const float h = hitSphere(s, d);
        if (h < best) {
          best = h;
          rgb = s.rgb;
          label = s.label;
        }
      }
      pcl::PointXYZRGB& p = cloud.at(u, v);
      const float z = best + depth_noise(rng);
      p.x = d.x() * z;
      p.y = d.y() * z;
      p.z = z;
      auto noisy = [&](int c) { return static_cast<std::uint8_t>(std::clamp(c + colour_noise(rng), 0, 255)); };
      p.r = noisy(rgb.r);
      p.g = noisy(rgb.g);
      p.b = noisy(rgb.b);
      p.a = 255;
      // Missing depth: a band at the left edge (as on a Kinect) and random pixels; the colour stays.
      if (u < 8 || unit(rng) < sp.nan_fraction) {
        p.x = p.y = p.z = nan;
        continue;
      }
      if (label == kTip) {
        tip_sum += p.getVector3fMap().cast<double>();
        ++scene.tip_points;
      } else if (label == kDistractor) {
        dis_sum += p.getVector3fMap().cast<double>();
        ++scene.distractor_points;
      }
    }
  }
  if (scene.tip_points) scene.tip_centroid = tip_sum / static_cast<double>(scene.tip_points);
  if (scene.distractor_points) scene.distractor_centroid = dis_sum / static_cast<double>(scene.distractor_points);
  return scene;
}

}  // namespace tbnpb_perception
