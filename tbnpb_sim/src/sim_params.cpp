#include "tbnpb_sim/sim_params.h"

#include <map>
#include <stdexcept>
#include <string>

namespace tbnpb_sim {
namespace {

// The real robot's profile beyond the joint offsets: ~pid_gains, ~counterbalance_residual and
// ~camera_mount_error (sim_params.h).
void readRealRobotErrors(const ros::NodeHandle& pnh, SimParams& sp) {
  XmlRpc::XmlRpcValue v;
  auto number = [](XmlRpc::XmlRpcValue& x, const std::string& what) {
    if (x.getType() == XmlRpc::XmlRpcValue::TypeDouble) return static_cast<double>(x);
    if (x.getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<double>(static_cast<int>(x));
    throw std::runtime_error(what + " must be a number");
  };
  if (pnh.getParam("pid_gains", v)) {
    if (v.getType() != XmlRpc::XmlRpcValue::TypeStruct) throw std::runtime_error("'~pid_gains' must be a dictionary");
    for (auto& kv : v) {
      if (kv.second.getType() != XmlRpc::XmlRpcValue::TypeStruct) {
        throw std::runtime_error("'~pid_gains/" + kv.first + "' must be {p, i, i_clamp}");
      }
      SimParams::PidGains g;
      for (const char* key : {"p", "i", "i_clamp"}) {
        if (!kv.second.hasMember(key)) throw std::runtime_error("'~pid_gains/" + kv.first + "' has no " + key);
      }
      g.p = number(kv.second["p"], "'~pid_gains/" + kv.first + "/p'");
      g.i = number(kv.second["i"], "'~pid_gains/" + kv.first + "/i'");
      g.i_clamp = number(kv.second["i_clamp"], "'~pid_gains/" + kv.first + "/i_clamp'");
      sp.pid[kv.first] = g;
    }
  }
  std::map<std::string, double> m;
  if (pnh.getParam("counterbalance_residual", m)) sp.counterbalance_residual = m;
  if (pnh.getParam("camera_mount_error", v)) {
    if (v.getType() != XmlRpc::XmlRpcValue::TypeStruct || !v.hasMember("joint") || !v.hasMember("xyz") ||
        !v.hasMember("rpy") || v["joint"].getType() != XmlRpc::XmlRpcValue::TypeString) {
      throw std::runtime_error("'~camera_mount_error' must be {joint, xyz: [x, y, z], rpy: [r, p, y]}");
    }
    sp.camera_mount_joint = static_cast<std::string>(v["joint"]);
    for (const char* key : {"xyz", "rpy"}) {
      XmlRpc::XmlRpcValue& a = v[key];
      if (a.getType() != XmlRpc::XmlRpcValue::TypeArray || a.size() != 3) {
        throw std::runtime_error(std::string("'~camera_mount_error/") + key + "' must be a list of 3 numbers");
      }
      Eigen::Vector3d& out = std::string(key) == "xyz" ? sp.camera_mount_xyz : sp.camera_mount_rpy;
      for (int i = 0; i < 3; ++i) out[i] = number(a[i], std::string("'~camera_mount_error/") + key + "'");
    }
  }
}

}  // namespace

Pr2SimConfig readPr2SimConfig(const ros::NodeHandle& pnh, int seed) {
  Pr2SimConfig c;
  SimParams& sp = c.sim;
  pnh.param("control_mode", sp.control_mode, sp.control_mode);
  pnh.param("dt", sp.dt, sp.dt);
  pnh.param("scene_objects", sp.scene_objects, true);
  pnh.param("backlash", sp.backlash, 0.0);
  pnh.param("soft_limits", sp.soft_limits, false);
  std::map<std::string, double> m;
  if (pnh.getParam("initial_positions", m)) sp.initial = m;
  if (!sp.initial.count("torso_lift_joint")) sp.initial["torso_lift_joint"] = 0.3;
  if (!sp.initial.count("head_tilt_joint")) sp.initial["head_tilt_joint"] = 0.5;
  m.clear();
  if (pnh.getParam("joint_offsets", m)) sp.joint_offsets = m;
  readRealRobotErrors(pnh, sp);
  pnh.param("joint_noise", sp.joint_noise, 0.0);
  sp.noise_seed = static_cast<uint64_t>(seed);
  DusterParams& dp = c.duster;
  pnh.param("cloth_length", dp.cloth_length, dp.cloth_length);
  pnh.param("cloth_mass", dp.cloth_mass, dp.cloth_mass);
  pnh.param("stick_flexural_rigidity", dp.stick_flexural_rigidity, dp.stick_flexural_rigidity);
  pnh.param("stick_bend_damping", dp.stick_bend_damping, dp.stick_bend_damping);
  pnh.param("grasp_torque", dp.grasp_torque, dp.grasp_torque);
  pnh.param("grasp_force", dp.grasp_force, dp.grasp_force);
  GraspState& g = c.grasp;
  pnh.param<std::string>("tool_type", g.tool_type, "normal");
  pnh.param("l_tool", g.l_tool, 0.5);
  pnh.param("phi_tool", g.phi_tool, 0.0);
  pnh.param("psi_tool", g.psi_tool, 0.0);
  pnh.param("depth_step_at_1m", c.camera.depth_step_at_1m, 0.0);
  if (!(c.camera.depth_step_at_1m >= 0 && c.camera.depth_step_at_1m < 0.1)) {
    throw std::runtime_error("'~depth_step_at_1m' must be within [0, 0.1) m");
  }
  pnh.param("camera_thread", c.camera_thread, false);
  return c;
}

MusashiSimConfig readMusashiSimConfig(const ros::NodeHandle& pnh) {
  MusashiSimConfig c;
  MusashiParams& mp = c.sim;
  pnh.param("dt", mp.dt, mp.dt);
  pnh.param("scene_objects", mp.scene_objects, true);
  mp.free_grasp_seed = static_cast<uint64_t>(pnh.param("free_grasp_seed", 1));
  std::map<std::string, double> m;
  mp.initial = pnh.getParam("initial_positions", m) ? m : musashiWorkingPosture();
  pnh.param("muscle_stiffness", mp.muscle.stiffness, mp.muscle.stiffness);
  pnh.param("muscle_margin", mp.muscle.margin, mp.muscle.margin);
  pnh.param("wrist_stiffness", mp.spring_stiffness, mp.spring_stiffness);
  pnh.param("l_tool", c.grasp.l_tool, 0.5);
  pnh.param("phi_tool", c.grasp.phi_tool, 0.5236);
  pnh.param("psi_tool", c.grasp.psi_tool, 0.0);
  pnh.param<std::string>("grasp_name", c.grasp_name, "");
  return c;
}

}  // namespace tbnpb_sim
