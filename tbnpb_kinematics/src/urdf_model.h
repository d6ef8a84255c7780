// Inside the library: the URDF parsed by urdfdom and turned into KDL's tree by kdl_parser, with
// the joint types KDL would silently make fixed (floating, planar) refused.
#pragma once

#include <urdf_parser/urdf_parser.h>
#include <kdl/tree.hpp>
#include <string>

namespace tbnpb_kinematics {

// Throws std::runtime_error with the reason.
urdf::ModelInterfaceSharedPtr parseUrdf(const std::string& urdf_xml, KDL::Tree& tree);

}  // namespace tbnpb_kinematics
