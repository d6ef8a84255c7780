#include "tbnpb_sim/scene.h"

#include <algorithm>

namespace tbnpb_sim {

void appendShapes(const std::vector<Shape>& shapes, const Eigen::Isometry3d& link, std::vector<Primitive>& out) {
  for (const Shape& sh : shapes) {
    const Eigen::Isometry3d pose = link * sh.origin;
    switch (sh.type) {
      case Shape::kBox:
        out.push_back(Primitive::box(pose, sh.size, sh.color));
        break;
      case Shape::kCylinder: {
        const double r = sh.size.x(), len = std::max(0.0, sh.size.y() - 2 * r);
        out.push_back(Primitive::capsule(pose.translation(), pose.linear().col(2), r, len, sh.color));
        break;
      }
      case Shape::kSphere:
        out.push_back(Primitive::sphere(pose.translation(), sh.size.x(), sh.color));
        break;
    }
  }
}

void appendCapsules(const std::vector<Capsule>& capsules, std::vector<Primitive>& out) {
  for (const Capsule& c : capsules) out.push_back(Primitive::capsule(c.center, c.axis, c.radius, c.length, c.color));
}

}  // namespace tbnpb_sim
