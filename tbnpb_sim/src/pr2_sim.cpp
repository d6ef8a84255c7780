#include "tbnpb_sim/pr2_sim.h"

#include "tbnpb_sim/scene.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tbnpb_sim {
namespace {

std::vector<Primitive> makeWorld(bool objects) {
  std::vector<Primitive> w;
  w.push_back(Primitive::plane({0, 0, 0}, {0, 0, 1}, {0.45f, 0.45f, 0.42f}));     // floor
  w.push_back(Primitive::plane({2.6, 0, 0}, {-1, 0, 0}, {0.85f, 0.82f, 0.72f}));  // wall ahead
  w.push_back(Primitive::plane({0, -2.2, 0}, {0, 1, 0}, {0.80f, 0.80f, 0.78f}));  // wall to the right
  if (!objects) return w;
  // A shelf ahead and to the right (wood), with objects in cool colours, clear of the cloth's hue.
  const Eigen::Vector3f wood(0.6f, 0.45f, 0.3f);
  auto box = [&](double x, double y, double z, double sx, double sy, double sz, const Eigen::Vector3f& c) {
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.translation() << x, y, z;
    w.push_back(Primitive::box(p, {sx, sy, sz}, c));
  };
  for (double z : {0.02, 0.75, 1.2}) box(1.55, -0.4, z, 0.4, 1.2, 0.03, wood);  // boards
  box(1.55, -1.0, 0.62, 0.4, 0.03, 1.25, wood);                                 // sides
  box(1.55, 0.2, 0.62, 0.4, 0.03, 1.25, wood);
  box(1.75, -0.4, 0.62, 0.03, 1.2, 1.25, wood);                // back
  box(1.5, -0.7, 0.85, 0.15, 0.12, 0.18, {0.1f, 0.3f, 0.8f});  // objects
  box(1.5, -0.1, 1.3, 0.12, 0.2, 0.17, {0.2f, 0.7f, 0.3f});
  w.push_back(Primitive::sphere({1.45, -0.35, 0.84}, 0.07, {0.9f, 0.8f, 0.1f}));
  w.push_back(Primitive::capsule({1.5, -0.75, 1.31}, {0, 0, 1}, 0.04, 0.12, {0.3f, 0.3f, 0.35f}));
  return w;
}

}  // namespace

Pr2Sim::Pr2Sim(const RobotModel& model, const SimParams& params, const DusterParams& duster, const GraspState& grasp)
    : model_(model), params_(params), duster_(duster), initial_grasp_(grasp) {
  for (const auto& name : params_.arm_joints) {
    const JointInfo* j = model_.joint(name);
    if (!j || !j->movable()) throw std::invalid_argument("the robot model has no movable joint " + name);
  }
  if (!model_.hasLink(params_.tool_frame)) throw std::invalid_argument("no link " + params_.tool_frame);
  if (!model_.hasLink(params_.camera_frame)) throw std::invalid_argument("no link " + params_.camera_frame);
  if (!(params_.dt > 0 && params_.dt <= 0.01)) throw std::invalid_argument("dt must be within (0, 0.01] s");
  if (params_.control_mode != "pd" && params_.control_mode != "kinematic") {
    throw std::invalid_argument("control_mode must be pd or kinematic, not " + params_.control_mode);
  }
  // Effective inertia of each joint: the mass it carries at a quarter of the remaining arm's
  // reach (a plausible figure; the joints are not coupled in this model).
  double carried = 0.5;  // gripper and tool
  for (auto it = params_.arm_joints.rbegin(); it != params_.arm_joints.rend(); ++it) {
    const JointInfo* j = model_.joint(*it);
    carried += model_.mass(j->child_link);
    inertia_[*it] = std::max(0.02, 0.05 * carried);
  }
  for (const auto& kv : params_.counterbalance_residual) {
    if (!params_.pid.count(kv.first) || !std::isfinite(kv.second)) {
      throw std::invalid_argument("counterbalance_residual of " + kv.first + " needs pid gains and a finite value");
    }
  }
  const auto& kin = model_.kinematics();
  for (const auto& kv : params_.pid) {
    const JointInfo* j = model_.joint(kv.first);
    if (!j || !j->movable()) throw std::invalid_argument("pid gains for " + kv.first + ", not a movable joint");
    const SimParams::PidGains& g = kv.second;
    if (!(g.p > 0 && g.i >= 0 && g.i_clamp >= 0 && std::isfinite(g.i) && std::isfinite(g.i_clamp))) {
      throw std::invalid_argument("pid gains of " + kv.first + ": p must be > 0, i and i_clamp >= 0");
    }
    LoadedJoint l;
    l.joint = j;
    l.gains = g;
    const auto residual = params_.counterbalance_residual.find(kv.first);
    if (residual != params_.counterbalance_residual.end()) {
      l.residual = residual->second;
      const int ji = kin.jointIndex(kv.first);
      for (const auto& link : kin.linkNames()) {
        if (kin.moves(ji, kin.linkIndex(link))) l.links.emplace_back(link, model_.mass(link));
      }
    }
    loaded_.push_back(l);
  }
  if (!(params_.joint_noise >= 0 && params_.joint_noise < 0.1)) {
    throw std::invalid_argument("joint_noise must be within [0, 0.1) rad");
  }
  joint_rng_.seed(params_.noise_seed * 7919u + 17u);
  static_scene_ = makeWorld(params_.scene_objects);
  reset();
  if (!params_.camera_mount_joint.empty()) camera_error_ = cameraMountError();
}

Eigen::Isometry3d Pr2Sim::cameraMountError() const {
  // the joint must be a fixed one between the root and the camera frame
  const JointInfo* mount = model_.joint(params_.camera_mount_joint);
  if (!mount || mount->movable()) {
    throw std::invalid_argument("camera_mount_joint " + params_.camera_mount_joint + " is not a fixed joint");
  }
  bool on_chain = false;
  for (std::string link = params_.camera_frame; !on_chain;) {
    const auto j = std::find_if(model_.joints().begin(), model_.joints().end(),
                                [&](const JointInfo& ji) { return ji.child_link == link; });
    if (j == model_.joints().end()) break;
    on_chain = j->name == mount->name;
    link = j->parent_link;
  }
  if (!on_chain) {
    throw std::invalid_argument("camera_mount_joint " + mount->name + " does not carry " + params_.camera_frame);
  }
  if (!params_.camera_mount_xyz.allFinite() || !params_.camera_mount_rpy.allFinite()) {
    throw std::invalid_argument("camera_mount_xyz and camera_mount_rpy must be finite");
  }
  const Eigen::Vector3d& r = params_.camera_mount_rpy;
  Eigen::Isometry3d moved = Eigen::Isometry3d::Identity();
  moved.linear() =
      (Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()))
          .toRotationMatrix() *
      mount->origin.linear();
  moved.translation() = mount->origin.translation() + params_.camera_mount_xyz;
  // the optical frame in the mount's child, fixed
  const Eigen::Isometry3d child_to_optical = linkPose(mount->child_link).inverse() * linkPose(params_.camera_frame);
  return child_to_optical.inverse() * mount->origin.inverse() * moved * child_to_optical;
}

void Pr2Sim::reset() {
  q_.clear();
  qd_.clear();
  for (const auto& j : model_.joints()) {
    if (!j.movable()) continue;
    const auto it = params_.initial.find(j.name);
    q_[j.name] = j.clamp(it == params_.initial.end() ? 0.0 : it->second);
    qd_[j.name] = 0.0;
  }
  target_ = q_;
  q_meas_ = q_;
  for (auto& l : loaded_) l.load = l.i_term = l.sag = 0;
  has_traj_ = false;
  t_ = 0;
  updateFk();
  duster_.setGrasp(initial_grasp_, linkPose(params_.tool_frame));
  if (!loaded_.empty()) {
    // the arm starts at rest, its integral terms holding the load (no deflection)
    for (auto& l : loaded_) l.i_term = std::max(-l.gains.i_clamp, std::min(l.gains.i_clamp, -loadOn(l)));
    updateLoad(0.0);
    updateFk();
  }
}

void Pr2Sim::updateFk() {
  std::map<std::string, double> q = measured();
  for (const auto& name : params_.arm_joints) q[name] = achieved(name, q[name]);
  fk_ = model_.forwardKinematics(q);
}

double Pr2Sim::loadOn(const LoadedJoint& l) const {
  const Eigen::Vector3d g(0, 0, -9.81);
  const Eigen::Isometry3d frame = linkPose(l.joint->parent_link) * l.joint->origin;
  const Eigen::Vector3d a = frame.linear() * l.joint->axis, o = frame.translation();
  // torque of a weight m g at c about the joint's axis
  auto torque = [&](double m, const Eigen::Vector3d& c) { return a.dot((c - o).cross(m * g)); };
  double load = torque(duster_.mass(), duster_.centreOfMass());
  if (!l.links.empty()) {
    // along the torque of the arm's own weight beyond the joint (its links' masses at their frames)
    double arm = 0;
    for (const auto& link : l.links) arm += torque(link.second, linkPose(link.first).translation());
    load += arm >= 0 ? l.residual : -l.residual;
  }
  return load;
}

void Pr2Sim::updateLoad(double dt) {
  q_meas_ = q_;
  for (auto& l : loaded_) {
    l.load = loadOn(l);
    const double q = q_.at(l.joint->name);
    if (dt > 0) {
      // the loop's error: the command against the joint where it is (tracked and deflected)
      l.i_term += l.gains.i * (target_.at(l.joint->name) - (q + l.sag)) * dt;
      l.i_term = std::max(-l.gains.i_clamp, std::min(l.gains.i_clamp, l.i_term));
    }
    l.sag = (l.load + l.i_term) / l.gains.p;
    q_meas_[l.joint->name] = q + l.sag;
  }
}

std::map<std::string, double> Pr2Sim::loadTorques() const {
  std::map<std::string, double> out;
  for (const auto& l : loaded_) out[l.joint->name] = l.load;
  return out;
}

std::map<std::string, double> Pr2Sim::deflections() const {
  std::map<std::string, double> out;
  for (const auto& l : loaded_) out[l.joint->name] = l.sag;
  return out;
}

std::map<std::string, double> Pr2Sim::jointReadings() {
  std::map<std::string, double> q = measured();
  if (params_.joint_noise > 0) {
    std::normal_distribution<double> noise(0.0, 1.0);
    for (auto& kv : q) kv.second += params_.joint_noise * noise(joint_rng_);
  }
  return q;
}

double Pr2Sim::achieved(const std::string& joint, double q) const {
  const auto it = params_.joint_offsets.find(joint);
  return it == params_.joint_offsets.end() ? q : q + it->second;
}

Eigen::Isometry3d Pr2Sim::linkPose(const std::string& link) const {
  const auto it = fk_.find(link);
  if (it == fk_.end()) throw std::invalid_argument("unknown link " + link);
  return it->second;
}

Eigen::Vector3d Pr2Sim::tipInModelFrame() const { return modelPose().inverse() * duster_.tip(); }

bool Pr2Sim::setTargets(const std::vector<std::string>& joints, const std::vector<double>& positions, std::string& why,
                        bool* clamped) {
  return moveJoints(joints, positions, 0.0, why, clamped);
}

bool Pr2Sim::moveJoints(const std::vector<std::string>& joints, const std::vector<double>& positions, double move_time,
                        std::string& why, bool* clamped) {
  Trajectory t;
  t.joints = joints;
  t.times = {move_time};
  t.positions = {positions};
  return setTrajectory(t, why, clamped);
}

bool Pr2Sim::setTrajectory(const Trajectory& t, std::string& why, bool* clamped) {
  if (t.joints.empty()) {
    why = "the trajectory names no joints";
    return false;
  }
  for (const auto& name : t.joints) {
    const JointInfo* j = model_.joint(name);
    if (!j || !j->movable()) {
      why = "unknown joint '" + name + "'";
      return false;
    }
  }
  if (t.times.size() != t.positions.size() || t.times.empty()) {
    why = "the trajectory needs one time per point and at least one point";
    return false;
  }
  Trajectory c = t;
  bool any_clamped = false;
  for (size_t i = 0; i < c.positions.size(); ++i) {
    if (c.positions[i].size() != c.joints.size()) {
      why = "point " + std::to_string(i) + " has " + std::to_string(c.positions[i].size()) + " positions for " +
            std::to_string(c.joints.size()) + " joints";
      return false;
    }
    if (!std::isfinite(c.times[i]) || c.times[i] < 0 || (i > 0 && c.times[i] <= c.times[i - 1])) {
      why = "time_from_start must be finite, >= 0 and increasing (point " + std::to_string(i) + ")";
      return false;
    }
    for (size_t k = 0; k < c.joints.size(); ++k) {
      double& v = c.positions[i][k];
      if (!std::isfinite(v)) {
        why = "point " + std::to_string(i) + " has NaN or Inf for " + c.joints[k];
        return false;
      }
      const JointInfo* j = model_.joint(c.joints[k]);
      const double lim = params_.soft_limits ? j->clampSoft(v) : j->clamp(v);
      if (lim != v) any_clamped = true;
      v = lim;
    }
  }
  if (clamped) *clamped = any_clamped;
  traj_ = c;
  traj_start_ = t_;
  traj_from_ = target_;
  has_traj_ = true;
  return true;
}

bool Pr2Sim::setGrasp(const GraspState& g, std::string& why) {
  why = duster_.validate(g);
  if (!why.empty()) return false;
  duster_.setGrasp(g, linkPose(params_.tool_frame));
  return true;
}

bool Pr2Sim::push(const Eigen::Vector3d& f, double duration, std::string& why) {
  if (!checkPush(f, duration, why)) return false;
  duster_.push(f, duration);
  return true;
}

void Pr2Sim::hold() {
  has_traj_ = false;
  for (const auto& name : params_.arm_joints) target_[name] = q_.at(name);
}

void Pr2Sim::step() {
  const double dt = params_.dt;
  // Desired positions from the trajectory: linear between waypoints, from where the arm was
  // told to be when the trajectory arrived.
  if (has_traj_) {
    const double s = t_ - traj_start_;
    for (size_t k = 0; k < traj_.joints.size(); ++k) {
      const std::string& name = traj_.joints[k];
      double prev_t = 0, prev_q = traj_from_.count(name) ? traj_from_.at(name) : q_.at(name);
      double q = traj_.positions.back()[k];
      for (size_t i = 0; i < traj_.times.size(); ++i) {
        if (s <= traj_.times[i]) {
          const double span = traj_.times[i] - prev_t;
          const double a = span > 0 ? (s - prev_t) / span : 1.0;
          q = prev_q + a * (traj_.positions[i][k] - prev_q);
          break;
        }
        prev_t = traj_.times[i];
        prev_q = traj_.positions[i][k];
      }
      target_[name] = q;
    }
  }
  for (const auto& j : model_.joints()) {
    if (!j.movable()) continue;
    double& q = q_[j.name];
    double& qd = qd_[j.name];
    double goal = target_[j.name];
    if (params_.backlash > 0) {
      // dead band: the joint stops short of the command by up to half the backlash
      const double e = goal - q;
      if (std::abs(e) <= 0.5 * params_.backlash)
        goal = q;
      else
        goal -= std::copysign(0.5 * params_.backlash, e);
    }
    const double vmax = j.velocity > 0 ? j.velocity : 1.0;
    if (params_.control_mode == "kinematic" || !inertia_.count(j.name)) {
      const double step = std::max(-vmax * dt, std::min(vmax * dt, goal - q));
      qd = step / dt;
      q += step;
    } else {
      const double I = inertia_.at(j.name), w = params_.pd_bandwidth;
      double tau = I * w * w * (goal - q) - 2 * I * w * qd;
      const double eff = j.effort > 0 ? j.effort : 30.0;
      tau = std::max(-eff, std::min(eff, tau));
      qd = std::max(-vmax, std::min(vmax, qd + tau / I * dt));
      q += qd * dt;
    }
    const double c = j.clamp(q);
    if (c != q) {
      q = c;
      qd = 0;
    }
  }
  if (!loaded_.empty()) updateLoad(dt);
  updateFk();
  duster_.step(linkPose(params_.tool_frame), dt);
  t_ += dt;
}

bool Pr2Sim::settled(const RestTolerance& tolerance) const {
  for (const auto& name : params_.arm_joints) {
    if (std::abs(q_.at(name) - target_.at(name)) > tolerance.position + 0.5 * params_.backlash ||
        std::abs(qd_.at(name)) > tolerance.velocity) {
      return false;
    }
  }
  return !has_traj_ || t_ - traj_start_ >= traj_.times.back();
}

std::vector<Primitive> Pr2Sim::scene() const {
  std::vector<Primitive> s = static_scene_;
  for (const auto& lv : model_.visuals()) {
    const auto it = fk_.find(lv.first);
    if (it != fk_.end()) appendShapes(lv.second, it->second, s);
  }
  appendCapsules(duster_.shapes(), s);
  return s;
}

void Pr2Sim::render(DepthCamera& camera, DepthImage& out, bool noise) const {
  camera.render(scene(), cameraPose(), out, noise);
}

}  // namespace tbnpb_sim
