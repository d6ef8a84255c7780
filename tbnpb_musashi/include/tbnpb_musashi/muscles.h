// The MusashiLarm's muscles without ROS: their via-point routes on the links, their path
// lengths and moment arms from the URDF's kinematics (TreeKinematics, KDL), the tension of a
// muscle (a wire wound by a motor in series with a nonlinear elastic element), and the
// geometric joint-muscle mapping that turns joint angles into muscle-length commands.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "tbnpb_kinematics/tree_kinematics.h"

namespace tbnpb_musashi {

// A point of a muscle's path, fixed in a link's frame [m].
struct MuscleAttachment {
  std::string link;
  Eigen::Vector3d point;
};

// Origin, via points, insertion.
struct MuscleRoute {
  std::string name;
  std::vector<MuscleAttachment> points;
};

// The MusashiLarm's 15 muscles (origin -> via points -> insertion; see musashi_muscles.cpp):
// shoulder pitch, roll and yaw each pulled both ways (two of them turn the upper arm only), biceps and the long
// head of triceps spanning shoulder and elbow, and a pair for the forearm rotation.
std::vector<MuscleRoute> musashiMuscleRoutes();

// One muscle's actuator and elastic element (the same for every muscle).
//  - tension f = stiffness * max(0, stretch)^2 + damping * d(stretch)/dt, never below 0,
//    stretch = path length - wire length;
//  - the motor drives its wire length towards the command at motor_gain [1/s], at most
//    motor_speed [m/s], and gives way (pays out wire) rather than pull harder than max_tension.
// Defaults: 300 N at 2.4 mm of stretch (the quadratic element of a few hundred N that the
// robot's muscle modules carry), a 0.8 mm pre-tension margin in the mapping (32 N in every
// muscle at the commanded posture, so none goes slack); with moment arms of 2-6 cm the joints
// are stiff enough (about 100-800 N m/rad) that the arm's own weight moves a commanded joint by
// less than 1 deg, and soft enough that a tool's load moves it measurably.
struct MuscleParams {
  double stiffness = 5e7;      // [N/m^2]
  double damping = 150.0;      // [N s/m]
  double max_tension = 300.0;  // [N]
  double motor_speed = 0.1;    // [m/s]
  double motor_gain = 60.0;    // [1/s]
  double margin = 0.0008;      // [m] pre-tension margin of the joint-muscle mapping
  // Tension of a stretch [m] at a stretch rate [m/s] (>= 0; clipped at max_tension).
  double tension(double stretch, double stretch_rate) const;
};

class MuscleGeometry {
 public:
  // Throws std::invalid_argument when a route names an unknown link or has fewer than 2 points.
  MuscleGeometry(const tbnpb_kinematics::TreeKinematics& kinematics, const std::vector<MuscleRoute>& routes);

  const tbnpb_kinematics::TreeKinematics& kinematics() const { return kin_; }
  const std::vector<MuscleRoute>& routes() const { return routes_; }
  const std::vector<std::string>& names() const { return names_; }
  size_t size() const { return routes_.size(); }

  // Path lengths [m] at joint positions q (indexed like kinematics().joints()).
  void lengths(const Eigen::VectorXd& q, Eigen::VectorXd& out) const;
  // Moment arms [m] (muscles x joints): R(i, j) = -dL_i/dq_j, so that a tension f_i gives the
  // joint torque tau_j = sum_i f_i R(i, j). Analytic, from the joint axes.
  Eigen::MatrixXd momentArms(const Eigen::VectorXd& q) const;
  // The world points of every route, for link poses indexed like kinematics().linkNames().
  void points(const std::vector<Eigen::Isometry3d>& poses, std::vector<std::vector<Eigen::Vector3d>>& out) const;
  static double pathLength(const std::vector<Eigen::Vector3d>& points);

  // The index of each route point's link in kinematics().linkNames().
  int linkOf(size_t muscle, size_t point) const { return link_index_[muscle][point]; }

 private:
  tbnpb_kinematics::TreeKinematics kin_;
  std::vector<MuscleRoute> routes_;
  std::vector<std::string> names_;
  std::vector<std::vector<int>> link_index_;
  mutable std::vector<Eigen::Isometry3d> poses_;  // scratch
};

// The muscle-length conversion: joint angles -> the muscle lengths to command, the path lengths
// at those angles less the pre-tension margin. Not thread-safe (scratch buffers); one per thread.
class JointMuscleMapping {
 public:
  JointMuscleMapping(const MuscleGeometry& geometry, double margin);

  // Joints named (a subset of the model's movable joints; the others at 0) and their angles
  // [rad]. false and a sentence in `why` for an unknown or repeated joint, sizes that differ, no
  // joint, NaN or Inf, or an angle outside the joint's limits; `lengths` is then untouched.
  bool convert(const std::vector<std::string>& joints, const std::vector<double>& angles, Eigen::VectorXd& lengths,
               std::string& why) const;
  // Same, with every movable joint's angle in the model's order (no validation of limits).
  void convert(const Eigen::VectorXd& q, Eigen::VectorXd& lengths) const;

  const MuscleGeometry& geometry() const { return geometry_; }
  double margin() const { return margin_; }

 private:
  const MuscleGeometry& geometry_;
  double margin_;
  mutable Eigen::VectorXd q_;
};

}  // namespace tbnpb_musashi
