#include "tbnpb_sim/musashi_sim.h"

#include "tbnpb_sim/scene.h"

#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <random>
#include <set>
#include <stdexcept>

namespace tbnpb_sim {
namespace {

void ensureOde() {
  static std::once_flag once;
  std::call_once(once, [] { dInitODE2(0); });
}

Eigen::Isometry3d translation(const Eigen::Vector3d& v) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = v;
  return t;
}

void toOde(const Eigen::Matrix3d& r, dMatrix3 out) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out[4 * i + j] = r(i, j);
    out[4 * i + 3] = 0;
  }
}

// A double in [0, 1) from the top 53 bits: the same on every platform (std::uniform_real_distribution is not).
double unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0); }
double uniform(std::mt19937_64& rng, double lo, double hi) { return lo + (hi - lo) * unit(rng); }

std::vector<Primitive> makeWorld(bool objects) {
  std::vector<Primitive> w;
  w.push_back(Primitive::plane({0, 0, -1.0}, {0, 0, 1}, {0.45f, 0.45f, 0.42f}));  // floor, 1 m below the chest
  w.push_back(Primitive::plane({2.4, 0, 0}, {-1, 0, 0}, {0.85f, 0.82f, 0.72f}));  // wall ahead
  w.push_back(Primitive::plane({0, 2.0, 0}, {0, -1, 0}, {0.80f, 0.80f, 0.78f}));  // wall to the left
  if (!objects) return w;
  // A low table ahead and to the left, with objects in cool colours, clear of the cloth's hue.
  const Eigen::Vector3f wood(0.6f, 0.45f, 0.3f);
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translation() << 1.1, 0.5, -0.72;
  w.push_back(Primitive::box(p, {0.6, 0.9, 0.04}, wood));
  p.translation() << 1.15, 0.75, -0.62;
  w.push_back(Primitive::box(p, {0.12, 0.12, 0.16}, {0.1f, 0.3f, 0.8f}));
  w.push_back(Primitive::sphere({1.0, 0.2, -0.63}, 0.07, {0.2f, 0.7f, 0.3f}));
  return w;
}

}  // namespace

const char* const kFreeGraspNames[4] = {"grasp1", "grasp2", "grasp3", "grasp4"};

std::map<std::string, double> musashiWorkingPosture() {
  return {{"l_shoulder_p_joint", -0.6},
          {"l_shoulder_r_joint", 0.15},
          {"l_shoulder_y_joint", 0.0},
          {"l_elbow_p_joint", -0.9},
          {"l_elbow_y_joint", 0.0}};
}

DusterParams musashiDusterParams() {
  DusterParams d;
  d.grip = "compliant";
  return d;
}

FreeGrasp freeGrasp(const std::string& name, uint64_t seed) {
  int k = -1;
  for (int i = 0; i < 4; ++i)
    if (name == kFreeGraspNames[i]) k = i;
  if (k < 0) throw std::invalid_argument("unknown free grasp '" + name + "' (known: grasp1, grasp2, grasp3, grasp4)");
  // One stream per (seed, grasp): a grasp does not change when another is added.
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ULL + static_cast<uint64_t>(k + 1));
  FreeGrasp g;
  g.grasp.name = name;
  g.grasp.tool_type = "normal";
  g.grasp.l_tool = uniform(rng, 0.40, 0.60);                    // where along the stick the hand closes
  g.grasp.phi_tool = uniform(rng, -10.0, 65.0) * M_PI / 180.0;  // how far the stick points down
  g.grasp.psi_tool = uniform(rng, -40.0, 40.0) * M_PI / 180.0;  // and to the side
  g.stiffness_phi = uniform(rng, 2.5, 8.0);                     // how firmly
  g.stiffness_psi = uniform(rng, 2.5, 8.0);
  return g;
}

CameraParams astraSCamera() {
  CameraParams c;
  c.width = 640;
  c.height = 480;
  c.fx = 320.0 / std::tan(30.0 * M_PI / 180.0);   // 60 deg across
  c.fy = 240.0 / std::tan(24.75 * M_PI / 180.0);  // 49.5 deg up-down
  c.cx = 319.5;
  c.cy = 239.5;
  c.min_range = 0.4;
  c.max_range = 2.0;
  return c;
}

MusashiSim::MusashiSim(const std::string& urdf_xml, const MusashiParams& params, const DusterParams& duster,
                       const GraspState& grasp)
    : params_(params), duster_params_(duster), duster_nominal_(duster), initial_grasp_(grasp), urdf_(urdf_xml) {
  ensureOde();
  if (!(params_.dt > 0 && params_.dt <= 0.002)) throw std::invalid_argument("dt must be within (0, 0.002] s");
  kin_ = std::make_unique<tbnpb_kinematics::TreeKinematics>(urdf_xml);
  geometry_ = std::make_unique<tbnpb_musashi::MuscleGeometry>(*kin_, tbnpb_musashi::musashiMuscleRoutes());
  mapping_ = std::make_unique<tbnpb_musashi::JointMuscleMapping>(*geometry_, params_.muscle.margin);
  visuals_ = std::make_unique<RobotModel>(urdf_xml);
  for (const auto& name : params_.commanded_joints)
    if (kin_->jointIndex(name) < 0) throw std::invalid_argument("the robot model has no movable joint " + name);
  sprung_.assign(kin_->joints().size(), false);
  for (const auto& name : params_.spring_joints) {
    const int j = kin_->jointIndex(name);
    if (j < 0) throw std::invalid_argument("the robot model has no movable joint " + name);
    sprung_[j] = true;
  }
  for (const auto& kv : params_.initial)
    if (kin_->jointIndex(kv.first) < 0) throw std::invalid_argument("initial posture: unknown joint " + kv.first);
  for (const std::string* f : {&params_.tool_frame, &params_.camera_frame, &params_.model_frame})
    if (kin_->linkIndex(*f) < 0) throw std::invalid_argument("the robot model has no link " + *f);
  if (params_.with_tool) {
    const std::string why = validateGrasp(duster_params_, grasp);
    if (!why.empty()) throw std::invalid_argument("initial grasp: " + why);
  }
  static_scene_ = makeWorld(params_.scene_objects);
  grasp_ = initial_grasp_;
  build();
}

MusashiSim::~MusashiSim() { teardown(); }

void MusashiSim::teardown() {
  duster_.reset();  // the tool's bodies and joints first: they live in the arm's world
  if (world_) dWorldDestroy(world_);
  world_ = nullptr;
  bodies_.clear();
  hinges_.clear();
}

Eigen::Isometry3d MusashiSim::bodyPose(int b) const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  if (b < 0) return t;
  const dReal* p = dBodyGetPosition(bodies_[b]);
  const dReal* q = dBodyGetQuaternion(bodies_[b]);
  t.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
  t.translation() << p[0], p[1], p[2];
  return t;
}

void MusashiSim::build() {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf_);
  if (!model) throw std::runtime_error("cannot parse the URDF");
  world_ = dWorldCreate();
  dWorldSetGravity(world_, 0, 0, -9.81);
  dWorldSetERP(world_, 0.2);
  dWorldSetCFM(world_, 1e-7);

  const size_t nl = kin_->linkNames().size(), nj = kin_->joints().size();
  std::vector<Eigen::Isometry3d> pose0, pose_init;
  std::vector<tbnpb_kinematics::TreeKinematics::Axis> axes0;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(nj));
  kin_->forward(zero, pose0, axes0);
  Eigen::VectorXd q0 = zero;
  for (const auto& kv : params_.initial) q0[kin_->jointIndex(kv.first)] = kv.second;
  kin_->forward(q0, pose_init);

  // Bodies: a link behind a movable joint starts one; a link behind a fixed joint joins its
  // parent's (the torso, head and camera are the fixed world, -1). Masses are gathered in the
  // world frame at the zero posture; each body's frame is world-aligned there, at its centre of mass.
  link_body_.assign(nl, -1);
  std::vector<int> body_root;  // the link that starts each body
  std::vector<int> parent_of(nl, -1);
  for (size_t i = 0; i < nl; ++i) {
    const urdf::LinkConstSharedPtr l = model->getLink(kin_->linkNames()[i]);
    if (!l) throw std::runtime_error("no link " + kin_->linkNames()[i] + " in the URDF");
    if (l->parent_joint) {
      parent_of[i] = kin_->linkIndex(l->parent_joint->parent_link_name);
      const bool movable = kin_->jointIndex(l->parent_joint->name) >= 0;
      if (movable) {
        link_body_[i] = static_cast<int>(body_root.size());
        body_root.push_back(static_cast<int>(i));
      } else {
        link_body_[i] = link_body_[parent_of[i]];
      }
    }
  }
  const size_t nb = body_root.size();
  std::vector<dMass> mass(nb);
  for (auto& m : mass) dMassSetZero(&m);
  for (size_t i = 0; i < nl; ++i) {
    const int b = link_body_[i];
    const urdf::LinkConstSharedPtr l = model->getLink(kin_->linkNames()[i]);
    if (b < 0 || !l->inertial || l->inertial->mass <= 0) continue;
    const urdf::Inertial& in = *l->inertial;
    dMass m;
    dMassSetParameters(&m, in.mass, 0, 0, 0, in.ixx, in.iyy, in.izz, in.ixy, in.ixz, in.iyz);
    double qx, qy, qz, qw;
    in.origin.rotation.getQuaternion(qx, qy, qz, qw);
    const Eigen::Isometry3d io =
        pose0[i] * (translation({in.origin.position.x, in.origin.position.y, in.origin.position.z}) *
                    Eigen::Quaterniond(qw, qx, qy, qz));
    dMatrix3 r;
    toOde(io.linear(), r);
    dMassRotate(&m, r);
    dMassTranslate(&m, io.translation().x(), io.translation().y(), io.translation().z());
    dMassAdd(&mass[b], &m);
  }
  bodies_.resize(nb);
  body_com0_.resize(nb);
  for (size_t b = 0; b < nb; ++b) {
    if (mass[b].mass <= 0) throw std::runtime_error("link " + kin_->linkNames()[body_root[b]] + " has no mass");
    const Eigen::Vector3d c(mass[b].c[0], mass[b].c[1], mass[b].c[2]);
    dMassTranslate(&mass[b], -c.x(), -c.y(), -c.z());
    bodies_[b] = dBodyCreate(world_);
    dBodySetMass(bodies_[b], &mass[b]);
    dBodySetPosition(bodies_[b], c.x(), c.y(), c.z());
    body_com0_[b] = c;
  }
  link_offset_.resize(nl);
  for (size_t i = 0; i < nl; ++i) {
    const int b = link_body_[i];
    link_offset_[i] = b < 0 ? pose0[i] : translation(-body_com0_[b]) * pose0[i];
  }

  // Hinges, at the zero posture (their zero angle).
  hinges_.assign(nj, nullptr);
  hinge_damping_.assign(nj, 0.0);
  for (size_t j = 0; j < nj; ++j) {
    const tbnpb_kinematics::TreeKinematics::Joint& jt = kin_->joints()[j];
    const int child = kin_->linkIndex(jt.child_link);
    const int cb = link_body_[child], pb = link_body_[parent_of[child]];
    dJointID h = dJointCreateHinge(world_, nullptr);
    dJointAttach(h, bodies_[cb], pb < 0 ? nullptr : bodies_[pb]);
    const auto& ax = axes0[j];
    dJointSetHingeAnchor(h, ax.origin.x(), ax.origin.y(), ax.origin.z());
    dJointSetHingeAxis(h, ax.direction.x(), ax.direction.y(), ax.direction.z());
    if (std::isfinite(jt.lower)) dJointSetHingeParam(h, dParamLoStop, jt.lower);
    if (std::isfinite(jt.upper)) dJointSetHingeParam(h, dParamHiStop, jt.upper);
    const urdf::JointConstSharedPtr uj = model->getJoint(jt.name);
    if (uj && uj->dynamics) hinge_damping_[j] = uj->dynamics->damping;
    hinges_[j] = h;
  }
  // Then to the initial posture: each body moves with the link that starts it.
  for (size_t b = 0; b < nb; ++b) {
    const int r = body_root[b];
    const Eigen::Isometry3d t = pose_init[r] * pose0[r].inverse() * translation(body_com0_[b]);
    dBodySetPosition(bodies_[b], t.translation().x(), t.translation().y(), t.translation().z());
    const Eigen::Quaterniond q(t.linear());
    const dQuaternion dq = {q.w(), q.x(), q.y(), q.z()};
    dBodySetQuaternion(bodies_[b], dq);
  }

  // Muscle route points in their bodies' frames.
  const size_t nm = geometry_->size();
  point_body_.assign(nm, {});
  point_local_.assign(nm, {});
  for (size_t m = 0; m < nm; ++m) {
    for (size_t k = 0; k < geometry_->routes()[m].points.size(); ++k) {
      const int li = geometry_->linkOf(m, k);
      point_body_[m].push_back(link_body_[li]);
      point_local_[m].push_back(link_offset_[li] * geometry_->routes()[m].points[k].point);
    }
  }
  commanded_ = q0;
  mapping_->convert(q0, target_);
  wire_ = target_;
  wire_rate_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(nm));
  tension_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(nm));

  if (params_.with_tool) {
    const int tool = kin_->linkIndex(params_.tool_frame);
    if (link_body_[tool] < 0) throw std::invalid_argument("the tool frame is not on a moving link");
    duster_ = std::make_unique<DusterWorld>(duster_params_, world_, bodies_[link_body_[tool]], link_offset_[tool]);
    duster_->setGrasp(grasp_, duster_->handPose());
  }
  t_ = 0;
}

void MusashiSim::reset() {
  teardown();
  grasp_ = initial_grasp_;
  duster_params_ = duster_nominal_;
  build();
}

bool MusashiSim::setMuscleTargets(const std::vector<std::string>& names, const std::vector<double>& lengths,
                                  std::string& why) {
  if (names.size() != lengths.size()) {
    why = std::to_string(names.size()) + " muscle names but " + std::to_string(lengths.size()) + " lengths";
    return false;
  }
  if (names.empty()) {
    why = "no muscles named";
    return false;
  }
  std::vector<int> idx;
  std::set<int> seen;
  for (size_t i = 0; i < names.size(); ++i) {
    const auto& all = geometry_->names();
    const auto it = std::find(all.begin(), all.end(), names[i]);
    if (it == all.end()) {
      why = "unknown muscle '" + names[i] + "'";
      return false;
    }
    const int m = static_cast<int>(it - all.begin());
    if (!seen.insert(m).second) {
      why = "muscle '" + names[i] + "' is named twice";
      return false;
    }
    if (!std::isfinite(lengths[i]) || lengths[i] <= 0) {
      why = "the length of " + names[i] + " must be finite and > 0";
      return false;
    }
    idx.push_back(m);
  }
  for (size_t i = 0; i < idx.size(); ++i) target_[idx[i]] = lengths[i];
  return true;
}

void MusashiSim::setMuscleTargets(const Eigen::VectorXd& lengths) { target_ = lengths; }

bool MusashiSim::commandJoints(const std::vector<std::string>& joints, const std::vector<double>& angles,
                               std::string& why) {
  Eigen::VectorXd l;
  if (!mapping_->convert(joints, angles, l, why)) return false;
  target_ = l;
  commanded_.setZero();
  for (size_t i = 0; i < joints.size(); ++i) commanded_[kin_->jointIndex(joints[i])] = angles[i];
  return true;
}

bool MusashiSim::moveJoints(const std::vector<std::string>& joints, const std::vector<double>& angles,
                            double /*move_time*/, std::string& why, bool* clamped) {
  if (clamped) *clamped = false;
  return commandJoints(joints, angles, why);
}

bool MusashiSim::setGrasp(const GraspState& g, std::string& why) {
  if (!duster_) {
    why = "the arm holds no tool";
    return false;
  }
  DusterParams p = duster_nominal_;
  why = duster_->validate(g);
  if (!why.empty()) return false;
  GraspState geometric = g;
  geometric.name.clear();
  duster_params_ = p;
  duster_->setParams(p);
  duster_->setGrasp(geometric, duster_->handPose());
  grasp_ = geometric;
  return true;
}

bool MusashiSim::setFreeGrasp(const std::string& name, std::string& why) {
  if (!duster_) {
    why = "the arm holds no tool";
    return false;
  }
  FreeGrasp f;
  try {
    f = freeGrasp(name, params_.free_grasp_seed);
  } catch (const std::invalid_argument& e) {
    why = e.what();
    return false;
  }
  DusterParams p = duster_nominal_;
  p.grip_stiffness_phi = f.stiffness_phi;
  p.grip_stiffness_psi = f.stiffness_psi;
  duster_params_ = p;
  duster_->setParams(p);
  duster_->setGrasp(f.grasp, duster_->handPose());
  grasp_ = f.grasp;
  return true;
}

bool MusashiSim::push(const Eigen::Vector3d& f, double duration, std::string& why) {
  if (!duster_) {
    why = "the arm holds no tool";
    return false;
  }
  if (!checkPush(f, duration, why)) return false;
  duster_->push(f, duration);
  return true;
}

void MusashiSim::step() {
  const double dt = params_.dt;
  const tbnpb_musashi::MuscleParams& mp = params_.muscle;
  // Muscles: tension from the stretch of the elastic element, pulling every route point
  // towards its neighbours along the path.
  std::vector<Eigen::Vector3d> x, v;
  for (size_t m = 0; m < point_body_.size(); ++m) {
    const size_t np = point_body_[m].size();
    x.resize(np);
    v.resize(np);
    for (size_t k = 0; k < np; ++k) {
      const int b = point_body_[m][k];
      const Eigen::Vector3d& p = point_local_[m][k];
      if (b < 0) {
        x[k] = p;
        v[k].setZero();
      } else {
        dVector3 r;
        dBodyGetRelPointPos(bodies_[b], p.x(), p.y(), p.z(), r);
        x[k] << r[0], r[1], r[2];
        dBodyGetRelPointVel(bodies_[b], p.x(), p.y(), p.z(), r);
        v[k] << r[0], r[1], r[2];
      }
    }
    double len = 0, rate = 0;
    for (size_t k = 1; k < np; ++k) {
      const Eigen::Vector3d d = x[k] - x[k - 1];
      const double n = d.norm();
      len += n;
      if (n > 1e-9) rate += d.dot(v[k] - v[k - 1]) / n;
    }
    const Eigen::Index mi = static_cast<Eigen::Index>(m);
    // The motor: towards the target at motor_gain, at most motor_speed; it pays out wire
    // rather than hold more than max_tension.
    const double stretch = len - wire_[mi];
    const double f = mp.tension(stretch, rate - wire_rate_[mi]);
    tension_[mi] = f;
    for (size_t k = 1; k < np; ++k) {
      const Eigen::Vector3d d = x[k] - x[k - 1];
      const double n = d.norm();
      if (n < 1e-9) continue;
      const Eigen::Vector3d fu = f * d / n;
      const int ba = point_body_[m][k - 1], bb = point_body_[m][k];
      if (ba >= 0) dBodyAddForceAtPos(bodies_[ba], fu.x(), fu.y(), fu.z(), x[k - 1].x(), x[k - 1].y(), x[k - 1].z());
      if (bb >= 0) dBodyAddForceAtPos(bodies_[bb], -fu.x(), -fu.y(), -fu.z(), x[k].x(), x[k].y(), x[k].z());
    }
    double w_rate = std::max(-mp.motor_speed, std::min(mp.motor_speed, mp.motor_gain * (target_[mi] - wire_[mi])));
    const double s_max = std::sqrt(mp.max_tension / mp.stiffness);
    if (w_rate < 0 && stretch - w_rate * dt > s_max) w_rate = 0;  // winding in would pull beyond the limit
    wire_[mi] += w_rate * dt;
    if (len - wire_[mi] > s_max) wire_[mi] = len - s_max;  // gives way
    wire_rate_[mi] = w_rate;
  }
  // Joint damping (URDF) and the wrist's springs.
  for (size_t j = 0; j < hinges_.size(); ++j) {
    const double rate = dJointGetHingeAngleRate(hinges_[j]);
    double tau = -hinge_damping_[j] * rate;
    if (sprung_[j]) tau -= params_.spring_stiffness * dJointGetHingeAngle(hinges_[j]) + params_.spring_damping * rate;
    dJointAddHingeTorque(hinges_[j], tau);
  }
  if (duster_) duster_->applyForces(dt);
  dWorldStep(world_, dt);
  t_ += dt;
}

bool MusashiSim::settled(const RestTolerance& tolerance) const {
  for (dJointID h : hinges_)
    if (std::abs(dJointGetHingeAngleRate(h)) > tolerance.velocity) return false;
  return ((wire_ - target_).cwiseAbs().maxCoeff() < 1e-6);
}

JointPositions MusashiSim::positions() const {
  JointPositions q;
  for (size_t j = 0; j < hinges_.size(); ++j) q[kin_->joints()[j].name] = dJointGetHingeAngle(hinges_[j]);
  return q;
}

Eigen::VectorXd MusashiSim::jointAngles() const {
  Eigen::VectorXd q(static_cast<Eigen::Index>(hinges_.size()));
  for (size_t j = 0; j < hinges_.size(); ++j) q[static_cast<Eigen::Index>(j)] = dJointGetHingeAngle(hinges_[j]);
  return q;
}

Eigen::VectorXd MusashiSim::jointVelocities() const {
  Eigen::VectorXd q(static_cast<Eigen::Index>(hinges_.size()));
  for (size_t j = 0; j < hinges_.size(); ++j) q[static_cast<Eigen::Index>(j)] = dJointGetHingeAngleRate(hinges_[j]);
  return q;
}

std::vector<std::vector<Eigen::Vector3d>> MusashiSim::musclePaths() const {
  std::vector<std::vector<Eigen::Vector3d>> out(point_body_.size());
  for (size_t m = 0; m < point_body_.size(); ++m) {
    for (size_t k = 0; k < point_body_[m].size(); ++k) {
      const int b = point_body_[m][k];
      out[m].push_back(b < 0 ? point_local_[m][k] : Eigen::Vector3d(bodyPose(b) * point_local_[m][k]));
    }
  }
  return out;
}

Eigen::Isometry3d MusashiSim::linkPose(const std::string& link) const {
  const int i = kin_->linkIndex(link);
  if (i < 0) throw std::invalid_argument("unknown link " + link);
  return bodyPose(link_body_[i]) * link_offset_[i];
}

Eigen::Vector3d MusashiSim::tipInModelFrame() const {
  const Eigen::Vector3d tip = duster_ ? duster_->tip() : linkPose(params_.tool_frame).translation();
  return linkPose(params_.model_frame).inverse() * tip;
}

std::vector<Capsule> MusashiSim::toolShapes() const { return duster_ ? duster_->shapes() : std::vector<Capsule>{}; }

GraspState MusashiSim::grasp() const {
  if (!duster_) return grasp_;
  GraspState g = duster_->grasp();
  g.name = grasp_.name;
  return g;
}

std::vector<Primitive> MusashiSim::scene() const {
  std::vector<Primitive> s = static_scene_;
  for (const auto& lv : visuals_->visuals()) {
    const int i = kin_->linkIndex(lv.first);
    if (i >= 0) appendShapes(lv.second, bodyPose(link_body_[i]) * link_offset_[i], s);
  }
  if (duster_) appendCapsules(duster_->shapes(), s);
  return s;
}

void MusashiSim::render(DepthCamera& camera, DepthImage& out, bool noise) const {
  camera.render(scene(), linkPose(params_.camera_frame), out, noise);
}

}  // namespace tbnpb_sim
