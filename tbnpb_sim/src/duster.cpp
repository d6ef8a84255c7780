#include "tbnpb_sim/duster.h"

#include <cmath>
#include <cstdio>
#include <mutex>
#include <stdexcept>

#include "tbnpb_msgs/grasp_label.h"

namespace tbnpb_sim {
namespace {

const Eigen::Vector3f kStickColor(0.55f, 0.35f, 0.18f);
const Eigen::Vector3f kClothColor(1.0f, 0.08f, 0.35f);  // saturated pink-red: hue ~340 deg

void ensureOde() {
  static std::once_flag once;
  std::call_once(once, [] { dInitODE2(0); });
}

Eigen::Vector3d pos(dBodyID b) {
  const dReal* p = dBodyGetPosition(b);
  return {p[0], p[1], p[2]};
}

Eigen::Quaterniond quat(dBodyID b) {
  const dReal* q = dBodyGetQuaternion(b);
  return {q[0], q[1], q[2], q[3]};
}

// Body-local z is the stick axis.
Eigen::Vector3d axisZ(dBodyID b) { return quat(b) * Eigen::Vector3d::UnitZ(); }

void setPose(dBodyID b, const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  dBodySetPosition(b, p.x(), p.y(), p.z());
  const dQuaternion dq = {q.w(), q.x(), q.y(), q.z()};
  dBodySetQuaternion(b, dq);
}

}  // namespace

std::string GraspState::label() const {
  if (!name.empty()) return name;
  // tbnpb_msgs' one definition of the label; a grasp with NaN has none (checkGrasp refuses such grasps)
  if (!std::isfinite(l_tool) || !std::isfinite(phi_tool) || !std::isfinite(psi_tool)) return "invalid";
  return tbnpb_msgs::graspLabel(l_tool, phi_tool, psi_tool);
}

std::string GraspState::describe() const {
  char buf[96];
  std::snprintf(buf, sizeof(buf), " (l %.3f m, phi %.1f deg, psi %.1f deg)", l_tool, phi_tool * 180.0 / M_PI,
                psi_tool * 180.0 / M_PI);
  return label() + buf;
}

DusterWorld::DusterWorld(const DusterParams& params) : params_(params) {
  ensureOde();
  world_ = dWorldCreate();
  dWorldSetGravity(world_, 0, 0, -9.81);
  dWorldSetERP(world_, 0.2);
  dWorldSetCFM(world_, 1e-7);
  joints_ = dJointGroupCreate(0);
  hand_ = dBodyCreate(world_);
  dBodySetKinematic(hand_);
}

DusterWorld::DusterWorld(const DusterParams& params, dWorldID world, dBodyID hand,
                         const Eigen::Isometry3d& tool_in_hand)
    : params_(params), world_(world), own_world_(false), hand_(hand), tool_in_hand_(tool_in_hand) {
  ensureOde();
  if (!world || !hand) throw std::invalid_argument("DusterWorld: need a world and a hand body");
  joints_ = dJointGroupCreate(0);
  hand_pose_ = handPose();
}

DusterWorld::~DusterWorld() {
  if (own_world_) {
    dJointGroupDestroy(joints_);
    dWorldDestroy(world_);
  } else {
    destroyTool();
    dJointGroupDestroy(joints_);
  }
}

Eigen::Isometry3d DusterWorld::handPose() const {
  if (own_world_) return hand_pose_;
  Eigen::Isometry3d b = Eigen::Isometry3d::Identity();
  b.linear() = quat(hand_).toRotationMatrix();
  b.translation() = pos(hand_);
  return b * tool_in_hand_;
}

void DusterWorld::destroyTool() {
  dJointGroupEmpty(joints_);
  for (dBodyID b : cloth_) dBodyDestroy(b);
  cloth_.clear();
  if (stick_) dBodyDestroy(stick_);
  if (stick2_) dBodyDestroy(stick2_);
  stick_ = stick2_ = nullptr;
  grasp_joint_ = foam_joint_ = nullptr;
}

std::string validateGrasp(const DusterParams& params, const GraspState& g) {
  if (params.grip != "friction" && params.grip != "compliant") {
    return "unknown grip '" + params.grip + "' (known: friction, compliant)";
  }
  if (!(params.stick_flexural_rigidity >= 0 && std::isfinite(params.stick_flexural_rigidity)) ||
      !(params.stick_bend_damping >= 0 && std::isfinite(params.stick_bend_damping))) {
    return "the stick's flexural rigidity and bend damping must be finite and >= 0";
  }
  if (g.tool_type != "normal" && g.tool_type != "connected") {
    return "unknown tool type '" + g.tool_type + "' (known: normal, connected)";
  }
  if (!std::isfinite(g.l_tool) || !std::isfinite(g.phi_tool) || !std::isfinite(g.psi_tool)) return "NaN in the grasp";
  if (g.l_tool < params.l_min || g.l_tool > params.l_max) {
    char b[128];
    std::snprintf(b, sizeof(b), "l_tool %.3f m is outside %.2f .. %.2f m", g.l_tool, params.l_min, params.l_max);
    return b;
  }
  if (std::abs(g.phi_tool) > params.phi_max || std::abs(g.psi_tool) > params.phi_max) {
    char b[128];
    std::snprintf(b, sizeof(b), "phi_tool / psi_tool must be within +-%.2f rad", params.phi_max);
    return b;
  }
  return "";
}

dBodyID DusterWorld::makeStick(const Eigen::Vector3d& from, const Eigen::Vector3d& dir, double length) {
  dBodyID b = dBodyCreate(world_);
  dMass m;
  dMassSetCapsuleTotal(&m, params_.stick_mass_per_m * length, 3, params_.stick_radius, length);
  dBodySetMass(b, &m);
  setPose(b, from + 0.5 * length * dir, Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), dir));
  dBodySetAngularDamping(b, 0.01);
  return b;
}

void DusterWorld::setGrasp(const GraspState& g, const Eigen::Isometry3d& hand) {
  const std::string why = validate(g);
  if (!why.empty()) throw std::invalid_argument(why);
  destroyTool();
  grasp_ = g;
  if (own_world_) {
    hand_pose_ = hand;
    setPose(hand_, hand.translation(), Eigen::Quaterniond(hand.linear()));
    dBodySetLinearVel(hand_, 0, 0, 0);
    dBodySetAngularVel(hand_, 0, 0, 0);
  }

  // Stick direction in the gripper frame: R_z(psi) R_y(phi) x.
  const Eigen::Vector3d d_hand = Eigen::AngleAxisd(g.psi_tool, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(g.phi_tool, Eigen::Vector3d::UnitY()) * Eigen::Vector3d::UnitX();
  const Eigen::Vector3d d = hand.linear() * d_hand;
  const Eigen::Vector3d grasp_point = hand.translation();
  // a bending stick: its inner half (with the butt) here, the outer half on the bend joint below
  const bool bends = g.tool_type == "normal" && params_.stick_flexural_rigidity > 0;
  const double inner = bends ? 0.5 * g.l_tool : g.l_tool;
  stick_length_ = inner + params_.butt;
  stick_ = makeStick(grasp_point - params_.butt * d, d, stick_length_);

  if (params_.grip == "compliant") {
    // The hand of springs: a universal joint at the grip, about the hand's z (psi) and the
    // turned y (phi), both sprung towards the angles it is created at (applyForces()).
    grasp_joint_ = dJointCreateUniversal(world_, joints_);
    dJointAttach(grasp_joint_, hand_, stick_);
    dJointSetUniversalAnchor(grasp_joint_, grasp_point.x(), grasp_point.y(), grasp_point.z());
    const Eigen::Vector3d z = hand.linear() * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d y =
        hand.linear() * (Eigen::AngleAxisd(g.psi_tool, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d::UnitY());
    dJointSetUniversalAxis1(grasp_joint_, z.x(), z.y(), z.z());
    dJointSetUniversalAxis2(grasp_joint_, y.x(), y.y(), y.z());
    grip_rest_[0] = grip_rest_[1] = 0;
  } else {
    // The grasp: a PR joint (slide along the stick, turn about the finger axis) held by friction.
    grasp_joint_ = dJointCreatePR(world_, joints_);
    dJointAttach(grasp_joint_, hand_, stick_);
    dJointSetPRAnchor(grasp_joint_, grasp_point.x(), grasp_point.y(), grasp_point.z());
    dJointSetPRAxis1(grasp_joint_, d.x(), d.y(), d.z());
    const Eigen::Vector3d finger = hand.linear() * Eigen::Vector3d::UnitY();
    dJointSetPRAxis2(grasp_joint_, finger.x(), finger.y(), finger.z());
    dJointSetPRParam(grasp_joint_, dParamVel, 0);
    dJointSetPRParam(grasp_joint_, dParamFMax, params_.grasp_force);
    dJointSetPRParam(grasp_joint_, dParamVel2, 0);
    dJointSetPRParam(grasp_joint_, dParamFMax2, params_.grasp_torque);
    // Stops: the stick cannot slide out past its butt or in past l_min, nor turn beyond phi_max.
    // (The PR position is the slide of the stick along d: l = l0 + position; its angle is phi - phi0.)
    dJointSetPRParam(grasp_joint_, dParamLoStop, params_.l_min - g.l_tool);
    dJointSetPRParam(grasp_joint_, dParamHiStop, std::min(params_.l_max - g.l_tool, params_.butt - 0.01));
    dJointSetPRParam(grasp_joint_, dParamLoStop2, -params_.phi_max - g.phi_tool);
    dJointSetPRParam(grasp_joint_, dParamHiStop2, params_.phi_max - g.phi_tool);
  }

  Eigen::Vector3d end = grasp_point + inner * d;
  if (g.tool_type == "connected" || bends) {
    stick2_length_ = bends ? g.l_tool - inner : params_.connected_length;
    bend_stiffness_ = bends ? 0.75 * params_.stick_flexural_rigidity / g.l_tool : params_.connected_stiffness;
    bend_damping_ = bends ? params_.stick_bend_damping : params_.connected_damping;
    stick2_ = makeStick(end, d, stick2_length_);
    // The foam cover (or the bending stick) bends but does not twist: a universal joint (two
    // bending axes across the stick), sprung and damped in applyForces(). (A ball joint let the
    // thin sticks roll against each other, and the damper on that roll, with its tiny inertia,
    // blew up.)
    foam_joint_ = dJointCreateUniversal(world_, joints_);
    dJointAttach(foam_joint_, stick_, stick2_);
    dJointSetUniversalAnchor(foam_joint_, end.x(), end.y(), end.z());
    const Eigen::Vector3d across = d.unitOrthogonal();
    const Eigen::Vector3d across2 = d.cross(across);
    dJointSetUniversalAxis1(foam_joint_, across.x(), across.y(), across.z());
    dJointSetUniversalAxis2(foam_joint_, across2.x(), across2.y(), across2.z());
    end += stick2_length_ * d;
  }
  // Cloth: balls hanging straight down from the end, joined by ball joints.
  const int n = std::max(1, params_.cloth_segments);
  const double seg = params_.cloth_length / n;
  dBodyID prev = stick2_ ? stick2_ : stick_;
  Eigen::Vector3d joint_at = end;
  for (int i = 0; i < n; ++i) {
    dBodyID b = dBodyCreate(world_);
    dMass m;
    dMassSetSphereTotal(&m, params_.cloth_mass / n, 0.5 * seg);
    dBodySetMass(b, &m);
    setPose(b, end - (i + 0.5) * seg * Eigen::Vector3d::UnitZ(), Eigen::Quaterniond::Identity());
    dBodySetLinearDamping(b, params_.cloth_linear_damping);
    dBodySetAngularDamping(b, params_.cloth_angular_damping);
    dJointID j = dJointCreateBall(world_, joints_);
    dJointAttach(j, prev, b);
    dJointSetBallAnchor(j, joint_at.x(), joint_at.y(), joint_at.z());
    cloth_.push_back(b);
    prev = b;
    joint_at -= seg * Eigen::Vector3d::UnitZ();
  }
  push_left_ = 0;
}

void DusterWorld::push(const Eigen::Vector3d& force, double duration) {
  push_force_ = force;
  push_left_ = duration;
}

void DusterWorld::step(const Eigen::Isometry3d& hand, double dt) {
  if (!own_world_) throw std::logic_error("DusterWorld::step: the world's owner steps it");
  // Kinematic hand: velocities that carry it from the last pose to the new one in dt.
  const Eigen::Vector3d v = (hand.translation() - hand_pose_.translation()) / dt;
  const Eigen::AngleAxisd dr(hand.linear() * hand_pose_.linear().transpose());
  const Eigen::Vector3d w = dr.axis() * (dr.angle() / dt);
  setPose(hand_, hand_pose_.translation(), Eigen::Quaterniond(hand_pose_.linear()));
  dBodySetLinearVel(hand_, v.x(), v.y(), v.z());
  dBodySetAngularVel(hand_, w.x(), w.y(), w.z());
  hand_pose_ = hand;
  applyForces(dt);
  dWorldStep(world_, dt);
}

void DusterWorld::applyForces(double dt) {
  if (!own_world_) hand_pose_ = handPose();
  if (stick_ && push_left_ > 0) {
    const Eigen::Vector3d at = stickEnd();
    dBodyAddForceAtPos(stick2_ ? stick2_ : stick_, push_force_.x(), push_force_.y(), push_force_.z(), at.x(), at.y(),
                       at.z());
    push_left_ -= dt;
  }
  if (foam_joint_) {
    // The foam cover or the bending stick: a spring-damper on the relative rotation of the sticks.
    const Eigen::AngleAxisd rel(quat(stick2_) * quat(stick_).conjugate());
    double angle = rel.angle();
    Eigen::Vector3d axis = rel.axis();
    if (angle > M_PI) angle -= 2 * M_PI;
    const dReal* w1 = dBodyGetAngularVel(stick_);
    const dReal* w2 = dBodyGetAngularVel(stick2_);
    const Eigen::Vector3d dw(w2[0] - w1[0], w2[1] - w1[1], w2[2] - w1[2]);
    Eigen::Vector3d t = -bend_stiffness_ * angle * axis - bend_damping_ * dw;
    const Eigen::Vector3d along = axisZ(stick_);
    t -= t.dot(along) * along;  // bending only: the joint holds the twist
    dBodyAddTorque(stick2_, t.x(), t.y(), t.z());
    dBodyAddTorque(stick_, -t.x(), -t.y(), -t.z());
  }
  if (grasp_joint_ && params_.grip == "compliant") {
    // Springs towards the rest angles; a deflection beyond the slip angle drags the rest angle
    // along (a friction element in series with the spring).
    const double angle[2] = {dJointGetUniversalAngle1(grasp_joint_), dJointGetUniversalAngle2(grasp_joint_)};
    const double rate[2] = {dJointGetUniversalAngle1Rate(grasp_joint_), dJointGetUniversalAngle2Rate(grasp_joint_)};
    const double k[2] = {params_.grip_stiffness_psi, params_.grip_stiffness_phi};
    double torque[2];
    for (int i = 0; i < 2; ++i) {
      const double deflection = angle[i] - grip_rest_[i];
      if (std::abs(deflection) > params_.grip_slip_angle) {
        grip_rest_[i] = angle[i] - std::copysign(params_.grip_slip_angle, deflection);
      }
      torque[i] = -k[i] * (angle[i] - grip_rest_[i]) - params_.grip_damping * rate[i];
    }
    dJointAddUniversalTorques(grasp_joint_, torque[0], torque[1]);
  }
}

GraspState DusterWorld::grasp() const {
  GraspState g = grasp_;
  if (!stick_) return g;
  // The stick's axis and end in the gripper frame.
  const Eigen::Isometry3d inv = handPose().inverse();
  const Eigen::Vector3d d = inv.linear() * axisZ(stick_);
  const Eigen::Vector3d end = inv * (pos(stick_) + 0.5 * stick_length_ * axisZ(stick_));
  // (a bending stick: its outer half continues the inner one)
  g.l_tool = end.dot(d) + (grasp_.tool_type == "normal" && stick2_ ? stick2_length_ : 0.0);
  // d = R_z(psi) R_y(phi) x = (cos psi cos phi, sin psi cos phi, -sin phi)
  g.phi_tool = std::asin(std::max(-1.0, std::min(1.0, -d.z())));
  g.psi_tool = std::atan2(d.y(), d.x());
  return g;
}

Eigen::Vector3d DusterWorld::stickEnd() const {
  if (stick2_) return pos(stick2_) + 0.5 * stick2_length_ * axisZ(stick2_);
  if (stick_) return pos(stick_) + 0.5 * stick_length_ * axisZ(stick_);
  return handPose().translation();
}

Eigen::Vector3d DusterWorld::tip() const {
  if (cloth_.empty()) return stickEnd();
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (dBodyID b : cloth_) c += pos(b);
  return c / static_cast<double>(cloth_.size());
}

namespace {
// every body of the tool, with its mass
template <typename F>
void forEachToolBody(dBodyID stick, dBodyID stick2, const std::vector<dBodyID>& cloth, F f) {
  for (dBodyID b : {stick, stick2}) {
    if (b) f(b);
  }
  for (dBodyID b : cloth) f(b);
}
double bodyMass(dBodyID b) {
  dMass m;
  dBodyGetMass(b, &m);
  return m.mass;
}
}  // namespace

double DusterWorld::mass() const {
  double m = 0;
  forEachToolBody(stick_, stick2_, cloth_, [&](dBodyID b) { m += bodyMass(b); });
  return m;
}

Eigen::Vector3d DusterWorld::centreOfMass() const {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  double m = 0;
  forEachToolBody(stick_, stick2_, cloth_, [&](dBodyID b) {
    const double mb = bodyMass(b);
    c += mb * pos(b);
    m += mb;
  });
  return m > 0 ? Eigen::Vector3d(c / m) : handPose().translation();
}

double DusterWorld::bendAngle() const {
  if (!stick2_) return 0.0;
  return std::acos(std::max(-1.0, std::min(1.0, axisZ(stick_).dot(axisZ(stick2_)))));
}

std::vector<Capsule> DusterWorld::shapes() const {
  std::vector<Capsule> out;
  auto stick = [&](dBodyID b, double len) {
    out.push_back({pos(b), axisZ(b), params_.stick_radius, len, kStickColor});
  };
  if (stick_) stick(stick_, stick_length_);
  if (stick2_) stick(stick2_, stick2_length_);
  for (dBodyID b : cloth_) out.push_back({pos(b), Eigen::Vector3d::UnitZ(), params_.cloth_radius, 0.0, kClothColor});
  return out;
}

}  // namespace tbnpb_sim
