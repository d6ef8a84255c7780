// The simulators' scenes for the depth camera: a robot link's URDF visuals and the tool's
// capsules as camera primitives (pr2_sim and musashi_sim draw their scenes alike).
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "tbnpb_sim/camera.h"
#include "tbnpb_sim/duster.h"
#include "tbnpb_sim/robot_model.h"

namespace tbnpb_sim {

// The visual shapes of a link at `link` (its pose in the scene's frame); URDF cylinders become
// capsules of the same length overall.
void appendShapes(const std::vector<Shape>& shapes, const Eigen::Isometry3d& link, std::vector<Primitive>& out);
// The tool's sticks and cloth.
void appendCapsules(const std::vector<Capsule>& capsules, std::vector<Primitive>& out);

}  // namespace tbnpb_sim
