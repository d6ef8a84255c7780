#include "tbnpb_sim/camera.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tbnpb_sim {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kTile = 16;
constexpr double kHousing = 0.1;  // [m] hits nearer than this are the camera's own head: ignored
}  // namespace

Primitive Primitive::plane(const Eigen::Vector3d& point, const Eigen::Vector3d& normal, const Eigen::Vector3f& c) {
  Primitive p;
  p.type = kPlane;
  p.center = point;
  p.axis = normal.normalized();
  p.color = c;
  return p;
}

Primitive Primitive::sphere(const Eigen::Vector3d& center, double r, const Eigen::Vector3f& c) {
  Primitive p;
  p.type = kSphere;
  p.center = center;
  p.half << r, 0, 0;
  p.color = c;
  return p;
}

Primitive Primitive::capsule(const Eigen::Vector3d& center, const Eigen::Vector3d& axis, double r, double length,
                             const Eigen::Vector3f& c) {
  if (length <= 0) return sphere(center, r, c);
  Primitive p;
  p.type = kCapsule;
  p.center = center;
  p.axis = axis.normalized();
  p.half << r, 0.5 * length, 0;
  p.color = c;
  return p;
}

Primitive Primitive::box(const Eigen::Isometry3d& pose, const Eigen::Vector3d& size, const Eigen::Vector3f& c) {
  Primitive p;
  p.type = kBox;
  p.center = pose.translation();
  p.rotation = pose.linear();
  p.half = 0.5 * size;
  p.color = c;
  return p;
}

double Primitive::boundingRadius() const {
  switch (type) {
    case kSphere:
      return half.x();
    case kCapsule:
      return half.x() + half.y();
    case kBox:
      return half.norm();
    case kPlane:
      return kInf;
  }
  return kInf;
}

double Primitive::intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min) const {
  switch (type) {
    case kPlane: {
      const double den = d.dot(axis);
      if (std::abs(den) < 1e-12) return kInf;
      const double t = (center - o).dot(axis) / den;
      return t > t_min ? t : kInf;
    }
    case kSphere: {
      const Eigen::Vector3d oc = o - center;
      const double a = d.squaredNorm(), b = oc.dot(d), c = oc.squaredNorm() - half.x() * half.x();
      const double disc = b * b - a * c;
      if (disc < 0) return kInf;
      const double s = std::sqrt(disc);
      double t = (-b - s) / a;
      if (t > t_min) return t;
      t = (-b + s) / a;
      return t > t_min ? t : kInf;
    }
    case kCapsule: {
      // Capsule between a = center - h axis and b = center + h axis, radius r.
      const double r = half.x(), h = half.y();
      const Eigen::Vector3d pa = center - h * axis;
      const Eigen::Vector3d ba = 2 * h * axis;
      const Eigen::Vector3d oa = o - pa;
      const double baba = ba.dot(ba), bard = ba.dot(d), baoa = ba.dot(oa), rdoa = d.dot(oa), oaoa = oa.dot(oa),
                   rdrd = d.dot(d);
      const double a = baba * rdrd - bard * bard;
      const double b = baba * rdoa - baoa * bard;
      const double c = baba * oaoa - baoa * baoa - r * r * baba;
      double best = kInf;
      if (a > 1e-12) {
        const double disc = b * b - a * c;
        if (disc >= 0) {
          const double t = (-b - std::sqrt(disc)) / a;
          const double y = baoa + t * bard;
          if (t > t_min && y > 0 && y < baba) best = t;
        }
      }
      if (best == kInf) {
        // the hemispherical caps
        for (const Eigen::Vector3d& cap : {pa, Eigen::Vector3d(pa + ba)}) {
          const Primitive s = sphere(cap, r, color);
          best = std::min(best, s.intersect(o, d, t_min));
        }
      }
      return best;
    }
    case kBox: {
      const Eigen::Vector3d lo = rotation.transpose() * (o - center);
      const Eigen::Vector3d ld = rotation.transpose() * d;
      double t0 = -kInf, t1 = kInf;
      for (int i = 0; i < 3; ++i) {
        if (std::abs(ld[i]) < 1e-12) {
          if (std::abs(lo[i]) > half[i]) return kInf;
          continue;
        }
        double a = (-half[i] - lo[i]) / ld[i], b = (half[i] - lo[i]) / ld[i];
        if (a > b) std::swap(a, b);
        t0 = std::max(t0, a);
        t1 = std::min(t1, b);
        if (t0 > t1) return kInf;
      }
      if (t0 > t_min) return t0;
      if (t1 > t_min) return t1;
      return kInf;
    }
  }
  return kInf;
}

double quantizeDepth(double z, double step_at_1m) {
  if (!(step_at_1m > 0) || !(z > 0)) return z;
  const double level = std::round(1.0 / (z * step_at_1m));
  return level > 0 ? 1.0 / (level * step_at_1m) : z;
}

CameraParams CameraParams::scaled(int w, int h) const {
  CameraParams p = *this;
  const double sx = static_cast<double>(w) / width, sy = static_cast<double>(h) / height;
  p.width = w;
  p.height = h;
  p.fx *= sx;
  p.fy *= sy;
  p.cx = (cx + 0.5) * sx - 0.5;
  p.cy = (cy + 0.5) * sy - 0.5;
  return p;
}

DepthCamera::DepthCamera(const CameraParams& p) : p_(p), rng_(p.seed) {}

void DepthCamera::seedFrame(uint64_t frame) {
  std::seed_seq s{static_cast<uint32_t>(p_.seed), static_cast<uint32_t>(p_.seed >> 32), static_cast<uint32_t>(frame),
                  static_cast<uint32_t>(frame >> 32)};
  rng_.seed(s);
}

void DepthCamera::render(const std::vector<Primitive>& scene, const Eigen::Isometry3d& camera, DepthImage& out,
                         bool noise) {
  const int W = p_.width, H = p_.height;
  const int tiles_x = (W + kTile - 1) / kTile, tiles_y = (H + kTile - 1) / kTile;
  const Eigen::Matrix3d R = camera.linear();
  const Eigen::Vector3d o = camera.translation();

  // Screen-space culling: each bounded primitive goes to the tiles its bounding sphere covers.
  std::vector<int> planes;
  std::vector<std::vector<int>> tiles(static_cast<size_t>(tiles_x * tiles_y));
  for (size_t i = 0; i < scene.size(); ++i) {
    const Primitive& s = scene[i];
    if (s.type == Primitive::kPlane) {
      planes.push_back(static_cast<int>(i));
      continue;
    }
    const Eigen::Vector3d c = R.transpose() * (s.center - o);
    const double r = s.boundingRadius();
    if (c.z() + r < p_.min_range * 0.5) continue;  // behind the camera
    int u0 = 0, u1 = W - 1, v0 = 0, v1 = H - 1;
    if (c.z() - r > 1e-3) {
      const double zn = c.z() - r;
      auto proj = [&](double x, double f, double cc) { return cc + f * x; };
      const double xs[2] = {(c.x() - r) / zn, (c.x() - r) / (c.z() + r)},
                   xe[2] = {(c.x() + r) / zn, (c.x() + r) / (c.z() + r)};
      const double ys[2] = {(c.y() - r) / zn, (c.y() - r) / (c.z() + r)},
                   ye[2] = {(c.y() + r) / zn, (c.y() + r) / (c.z() + r)};
      u0 = static_cast<int>(std::floor(proj(std::min(xs[0], xs[1]), p_.fx, p_.cx)));
      u1 = static_cast<int>(std::ceil(proj(std::max(xe[0], xe[1]), p_.fx, p_.cx)));
      v0 = static_cast<int>(std::floor(proj(std::min(ys[0], ys[1]), p_.fy, p_.cy)));
      v1 = static_cast<int>(std::ceil(proj(std::max(ye[0], ye[1]), p_.fy, p_.cy)));
      if (u1 < 0 || v1 < 0 || u0 >= W || v0 >= H) continue;
      u0 = std::max(0, u0);
      v0 = std::max(0, v0);
      u1 = std::min(W - 1, u1);
      v1 = std::min(H - 1, v1);
    }
    for (int ty = v0 / kTile; ty <= v1 / kTile; ++ty)
      for (int tx = u0 / kTile; tx <= u1 / kTile; ++tx)
        tiles[static_cast<size_t>(ty * tiles_x + tx)].push_back(static_cast<int>(i));
  }

  depth_.assign(static_cast<size_t>(W * H), std::numeric_limits<float>::quiet_NaN());
  hit_.assign(static_cast<size_t>(W * H), -1);
#pragma omp parallel for schedule(dynamic, 4) num_threads(2)
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      // Ray with unit z in the optical frame, so t is the depth.
      const Eigen::Vector3d dir_opt((u - p_.cx) / p_.fx, (v - p_.cy) / p_.fy, 1.0);
      const Eigen::Vector3d d = R * dir_opt;
      double best = kInf;
      int who = -1;
      for (int i : planes) {
        const double t = scene[static_cast<size_t>(i)].intersect(o, d, kHousing);
        if (t < best) {
          best = t;
          who = i;
        }
      }
      for (int i : tiles[static_cast<size_t>((v / kTile) * tiles_x + u / kTile)]) {
        const double t = scene[static_cast<size_t>(i)].intersect(o, d, kHousing);
        if (t < best) {
          best = t;
          who = i;
        }
      }
      const size_t k = static_cast<size_t>(v * W + u);
      if (who >= 0 && best >= p_.min_range && best <= p_.max_range) {
        depth_[k] = static_cast<float>(best);
        hit_[k] = who;
      }
    }
  }

  out.width = W;
  out.height = H;
  out.xyz.assign(static_cast<size_t>(3 * W * H), std::numeric_limits<float>::quiet_NaN());
  out.rgb.assign(static_cast<size_t>(3 * W * H), 0);
  out.valid = 0;
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const size_t k = static_cast<size_t>(v * W + u);
      const float z = depth_[k];
      if (!std::isfinite(z)) continue;
      if (noise) {
        // invalid at depth discontinuities (the Kinect's shadows and mixed pixels) and at random
        const float zr = u + 1 < W ? depth_[k + 1] : z, zd = v + 1 < H ? depth_[k + static_cast<size_t>(W)] : z;
        if ((std::isfinite(zr) && std::abs(zr - z) > p_.edge_jump) ||
            (std::isfinite(zd) && std::abs(zd - z) > p_.edge_jump) || !std::isfinite(zr) || !std::isfinite(zd)) {
          continue;
        }
        if (uni(rng_) < p_.dropout) continue;
      }
      double zn = noise ? z + (p_.noise_a + p_.noise_b * (z - 0.4) * (z - 0.4)) * gauss(rng_) : z;
      if (noise) zn = quantizeDepth(zn, p_.depth_step_at_1m);
      out.xyz[3 * k] = static_cast<float>((u - p_.cx) / p_.fx * zn);
      out.xyz[3 * k + 1] = static_cast<float>((v - p_.cy) / p_.fy * zn);
      out.xyz[3 * k + 2] = static_cast<float>(zn);
      const Eigen::Vector3f& c = scene[static_cast<size_t>(hit_[k])].color;
      for (int i = 0; i < 3; ++i)
        out.rgb[3 * k + static_cast<size_t>(i)] = static_cast<uint8_t>(std::lround(255 * c[i]));
      ++out.valid;
    }
  }
}

}  // namespace tbnpb_sim
