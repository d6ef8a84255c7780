// The one API of the physical simulators (Pr2Sim, MusashiSim), without ROS: what their ROS node
// (tbnpb_sim::SimNode, sim_node.h) runs, and what the services' waits (settle.h) use. Each core
// adds what only it has (the PR2's trajectories and encoders, the MusashiLarm's muscles and free
// grasps), which its node's adapter uses.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "tbnpb_sim/camera.h"
#include "tbnpb_sim/duster.h"

namespace tbnpb_sim {

// Joint positions by joint name [rad] (a prismatic joint's in m).
using JointPositions = std::map<std::string, double>;

// What "at rest" allows (Simulation::settled).
struct RestTolerance {
  // [rad] of a commanded joint from its target (the PR2's joints; the MusashiLarm commands
  // muscles, not joints: there every motor within 1 um of its target wire length instead)
  double position = 1e-3;
  double velocity = 1e-2;  // [rad/s] of every joint
};

// What a push may be, on either simulator: finite, for (0, 10] s, at most 200 N (a person's
// hand). false and why otherwise.
inline bool checkPush(const Eigen::Vector3d& force, double duration, std::string& why) {
  if (!force.allFinite() || !std::isfinite(duration)) {
    why = "NaN in the push";
    return false;
  }
  if (duration <= 0 || duration > 10) {
    why = "duration must be within (0, 10] s";
    return false;
  }
  if (force.norm() > 200) {
    why = "a push of more than 200 N is not a person's hand";
    return false;
  }
  return true;
}

class Simulation {
 public:
  virtual ~Simulation() = default;

  virtual void step() = 0;          // one physics step of dt()
  virtual double time() const = 0;  // [s] of simulated time since the start or the last reset()
  virtual double dt() const = 0;    // [s] the physics step
  virtual void reset() = 0;         // the initial posture, commands and grasp, time 0
  virtual bool settled(const RestTolerance& tolerance) const = 0;  // at rest within `tolerance`
  virtual JointPositions positions() const = 0;                    // every movable joint, measured

  // Commands `joints` to `positions`, arriving after `move_time` [s] (the MusashiLarm: through its
  // joint-muscle mapping at once, its motors setting the pace). false and why when refused
  // (unknown joints, NaN, sizes; the MusashiLarm also targets beyond the limits); *clamped: a
  // target was held within the limits instead.
  virtual bool moveJoints(const std::vector<std::string>& joints, const std::vector<double>& positions,
                          double move_time, std::string& why, bool* clamped) = 0;

  // The grasp of the tool, and a push on it [N, in the root frame] for `duration` [s].
  virtual bool setGrasp(const GraspState& g, std::string& why) = 0;
  virtual GraspState grasp() const = 0;
  virtual bool push(const Eigen::Vector3d& force_world, double duration, std::string& why) = 0;
  virtual bool pushing() const = 0;  // a push's force is still applied

  // Frames: the root (the tool's shapes, linkPose), the model frame (the tip) and the camera's.
  virtual const std::string& rootFrame() const = 0;
  virtual const std::string& modelFrame() const = 0;
  virtual const std::string& cameraFrame() const = 0;
  virtual bool hasLink(const std::string& link) const = 0;
  virtual Eigen::Isometry3d linkPose(const std::string& link) const = 0;  // in the root frame
  virtual Eigen::Vector3d tipInModelFrame() const = 0;
  virtual std::vector<Capsule> toolShapes() const = 0;  // in the root frame; none without a tool

  virtual std::vector<Primitive> scene() const = 0;  // world, robot and tool, in the root frame
  // What the head camera sees.
  virtual void render(DepthCamera& camera, DepthImage& out, bool noise) const = 0;
};

}  // namespace tbnpb_sim
