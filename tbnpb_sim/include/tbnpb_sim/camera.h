// A simulated depth camera (Kinect-like) that ray-casts the scene's primitives into an
// organised XYZRGB cloud in its optical frame (z forward, x right, y down).
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <random>
#include <vector>

namespace tbnpb_sim {

struct Primitive {
  enum Type { kPlane, kSphere, kCapsule, kBox } type = kSphere;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();        // plane: a point on it
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();         // plane: normal; capsule: unit axis
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // box: orientation (box frame -> world)
  Eigen::Vector3d half =
      Eigen::Vector3d::Zero();  // box: half extents; capsule: (radius, half length, -); sphere: (radius)
  Eigen::Vector3f color{0.5f, 0.5f, 0.5f};

  static Primitive plane(const Eigen::Vector3d& point, const Eigen::Vector3d& normal, const Eigen::Vector3f& c);
  static Primitive sphere(const Eigen::Vector3d& center, double r, const Eigen::Vector3f& c);
  static Primitive capsule(const Eigen::Vector3d& center, const Eigen::Vector3d& axis, double r, double length,
                           const Eigen::Vector3f& c);
  static Primitive box(const Eigen::Isometry3d& pose, const Eigen::Vector3d& size, const Eigen::Vector3f& c);

  // Distance along the ray o + t d to the first hit with t > t_min, or +inf.
  double intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min) const;
  // Bounding sphere (not for planes).
  double boundingRadius() const;
};

struct CameraParams {
  int width = 640, height = 480;
  double fx = 525.0, fy = 525.0, cx = 319.5, cy = 239.5;  // Kinect's nominal intrinsics (VGA)
  double min_range = 0.4, max_range = 4.5;                // [m]; NaN outside
  // Depth noise sigma(z) = a + b (z - 0.4)^2 [m] (an axial-noise model of the Kinect)
  double noise_a = 0.0012, noise_b = 0.0019;
  double dropout = 0.005;   // fraction of pixels randomly invalid
  double edge_jump = 0.05;  // [m] depth jump to a neighbour that makes a pixel invalid
  // [m] step between the depths the sensor can report, at 1 m; it grows with the square of the
  // depth (a structured-light camera measures disparity in sub-pixel steps). 0: continuous depth.
  // Applied with the noise (render(..., noise = true)), after it.
  double depth_step_at_1m = 0.0;
  uint64_t seed = 1;
  // The same camera at another resolution (intrinsics scaled).
  CameraParams scaled(int w, int h) const;
};

// The depth the sensor reports for a depth z [m] > 0: the nearest of the levels whose inverse
// depths are multiples of step_at_1m [1/m], i.e. steps of step_at_1m * z^2 (step_at_1m at 1 m);
// z itself when step_at_1m <= 0.
double quantizeDepth(double z, double step_at_1m);

struct DepthImage {
  int width = 0, height = 0;
  std::vector<float> xyz;    // 3 per pixel, optical frame [m], NaN where invalid
  std::vector<uint8_t> rgb;  // 3 per pixel
  int valid = 0;
};

class DepthCamera {
 public:
  explicit DepthCamera(const CameraParams& p = {});
  const CameraParams& params() const { return p_; }
  // Renders the primitives seen from `camera` (optical frame pose in the world).
  void render(const std::vector<Primitive>& scene, const Eigen::Isometry3d& camera, DepthImage& out, bool noise = true);
  // The noise of the next frame from (the camera's seed, `frame`) alone, whatever was rendered
  // before: lock step renders frame k with the same noise however many frames went unrendered.
  void seedFrame(uint64_t frame);

 private:
  CameraParams p_;
  std::mt19937_64 rng_;
  std::vector<float> depth_;
  std::vector<int> hit_;
};

}  // namespace tbnpb_sim
