#include "tbnpb_control/controller_options.h"

#include <ros/node_handle.h>

#include <cmath>
#include <stdexcept>

namespace tbnpb_control {
namespace {

// The parameters through ros::NodeHandle::getParam (a value of the wrong type is not read).
struct NodeHandleSource {
  const ros::NodeHandle& pnh;
  template <class T>
  bool get(const std::string& name, T& value) const {
    T v;
    if (!pnh.getParam(name, v)) return false;
    value = v;
    return true;
  }
  bool has(const std::string& name) const { return pnh.hasParam(name); }
};

// The same from an XmlRpc struct, with getParam's conversions (an int for a double, a double
// rounded for an int).
struct XmlRpcSource {
  XmlRpc::XmlRpcValue params;  // (operator[] is not const)

  static bool number(XmlRpc::XmlRpcValue& v, double& d) {
    if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) {
      d = static_cast<int>(v);
      return true;
    }
    if (v.getType() != XmlRpc::XmlRpcValue::TypeDouble) return false;
    d = static_cast<double>(v);
    return true;
  }
  XmlRpc::XmlRpcValue* find(const std::string& name) {
    if (params.getType() != XmlRpc::XmlRpcValue::TypeStruct || !params.hasMember(name)) return nullptr;
    return &params[name];
  }
  bool has(const std::string& name) { return find(name) != nullptr; }
  bool get(const std::string& name, double& value) {
    XmlRpc::XmlRpcValue* v = find(name);
    return v && number(*v, value);
  }
  bool get(const std::string& name, int& value) {
    XmlRpc::XmlRpcValue* v = find(name);
    if (!v) return false;
    if (v->getType() == XmlRpc::XmlRpcValue::TypeDouble) {
      const double d = static_cast<double>(*v);
      value = static_cast<int>(std::fmod(d, 1.0) < 0.5 ? std::floor(d) : std::ceil(d));
      return true;
    }
    if (v->getType() != XmlRpc::XmlRpcValue::TypeInt) return false;
    value = static_cast<int>(*v);
    return true;
  }
  bool get(const std::string& name, bool& value) {
    XmlRpc::XmlRpcValue* v = find(name);
    if (!v || v->getType() != XmlRpc::XmlRpcValue::TypeBoolean) return false;
    value = static_cast<bool>(*v);
    return true;
  }
  bool get(const std::string& name, std::string& value) {
    XmlRpc::XmlRpcValue* v = find(name);
    if (!v || v->getType() != XmlRpc::XmlRpcValue::TypeString) return false;
    value = static_cast<std::string>(*v);
    return true;
  }
  bool get(const std::string& name, std::vector<double>& value) {
    XmlRpc::XmlRpcValue* v = find(name);
    if (!v || v->getType() != XmlRpc::XmlRpcValue::TypeArray) return false;
    std::vector<double> out(static_cast<size_t>(v->size()));
    for (int i = 0; i < v->size(); ++i) {
      if (!number((*v)[i], out[static_cast<size_t>(i)])) return false;
    }
    value = out;
    return true;
  }
  bool get(const std::string& name, std::map<std::string, double>& value) {
    XmlRpc::XmlRpcValue* v = find(name);
    if (!v || v->getType() != XmlRpc::XmlRpcValue::TypeStruct) return false;
    std::map<std::string, double> out;
    for (auto& kv : *v) {
      if (!number(kv.second, out[kv.first])) return false;
    }
    value = out;
    return true;
  }
};

// One reading for both sources: what is not set (or of the wrong type) keeps its default.
template <class Source>
ControllerOptions read(Source& s) {
  ControllerOptions o;
  s.get("model_path", o.model_path);
  s.get("trajectory_duration", o.trajectory_duration);
  s.get("goal_tolerance", o.goal_tolerance);
  s.get("arrival_tolerance", o.arrival_tolerance);
  s.get("arrival_timeout", o.arrival_timeout);
  s.get("rest_velocity", o.rest_velocity);
  s.get("iterations", o.iterations);
  s.get("line_search_size", o.line_search_size);
  s.get("gamma_max", o.gamma_max);
  s.get("alpha", o.alpha);
  s.get("refine", o.refine);
  s.get("direction", o.direction);
  s.get("damping", o.damping);
  s.get("mode", o.mode);
  s.get("tool_frame", o.tool_frame);
  s.get("geometric_l_tool", o.geometric_l_tool);
  s.get("geometric_phi_tool", o.geometric_phi_tool);
  s.get("geometric_psi_tool", o.geometric_psi_tool);
  if (!s.get("geometric_fixed_joints", o.geometric_fixed_joints) && s.has("geometric_fixed_joints")) {
    o.geometric_fixed_joints_malformed = true;
  }
  s.get("stream_rate", o.stream_rate);
  s.get("target_timeout", o.target_timeout);
  s.get("enable_streaming", o.enable_streaming);
  s.get("joint_limits", o.joint_limits);
  s.get("max_joint_speed_fraction", o.max_joint_speed_fraction);
  s.get("max_tip_speed", o.max_tip_speed);
  s.get("hold_duration", o.hold_duration);
  s.get("joint_state_timeout", o.joint_state_timeout);
  s.get("grasping_state_timeout", o.grasping_state_timeout);
  s.get("max_consecutive_failures", o.max_consecutive_failures);
  // a box corner set but not a list of numbers: empty, which validate() refuses
  if (!s.get("workspace_min", o.workspace_min) && s.has("workspace_min")) o.workspace_min.clear();
  if (!s.get("workspace_max", o.workspace_max) && s.has("workspace_max")) o.workspace_max.clear();
  s.get("keep_out_frame", o.keep_out_frame);
  s.get("keep_out_radius", o.keep_out_radius);
  s.get("trust_region_k", o.trust_region_k);
  s.get("trust_region", o.trust_region);
  s.get("diagnostic_period", o.diagnostic_period);
  s.get("diagnostic_stale_after", o.diagnostic_stale_after);
  s.get("model_check_period", o.model_check_period);
  return o;
}

bool finite3(const std::vector<double>& v) {
  return v.size() == 3 && std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

Eigen::Vector3d vec3(const std::vector<double>& v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

}  // namespace

ControllerOptions ControllerOptions::fromParams(const ros::NodeHandle& pnh) {
  NodeHandleSource s{pnh};
  return read(s);
}

ControllerOptions ControllerOptions::fromXmlRpc(const XmlRpc::XmlRpcValue& params) {
  XmlRpcSource s{params};
  return read(s);
}

std::string ControllerOptions::validate() const {
  if (model_path.empty()) return "need a '~model_path' parameter (the model file of the learning node)";
  try {
    directionFromName(direction);
  } catch (const std::invalid_argument& e) {
    return std::string("'~direction': ") + e.what();
  }
  if (mode != "tbnpb" && mode != "geometric") return "'~mode' must be tbnpb or geometric";
  if (!(trajectory_duration > 0 && goal_tolerance > 0 && arrival_tolerance > 0 && arrival_timeout > 0 &&
        stream_rate > 0 && rest_velocity >= 0 && std::isfinite(rest_velocity) && target_timeout > 0)) {
    return "durations, tolerances, ~stream_rate and ~target_timeout must be > 0, ~rest_velocity >= 0";
  }
  if (geometric_fixed_joints_malformed) return "'~geometric_fixed_joints' must map joint names to positions [rad]";
  if (joint_limits != "soft" && joint_limits != "hard") return "'~joint_limits' must be soft or hard";
  if (!(max_joint_speed_fraction > 0 && max_joint_speed_fraction <= 1) || !(max_tip_speed > 0) ||
      !std::isfinite(max_tip_speed) || !(hold_duration > 0) || !std::isfinite(hold_duration)) {
    return "'~max_joint_speed_fraction' must be in (0, 1], '~max_tip_speed' [m/s] and '~hold_duration' [s] > 0";
  }
  if (!(joint_state_timeout > 0) || !(grasping_state_timeout >= 0) || !std::isfinite(joint_state_timeout) ||
      !std::isfinite(grasping_state_timeout)) {
    return "'~joint_state_timeout' must be > 0 and '~grasping_state_timeout' >= 0 (0: not checked) [s, wall clock]";
  }
  if (max_consecutive_failures < 1) return "'~max_consecutive_failures' must be >= 1";
  if (!finite3(workspace_min)) return "'~workspace_min' must be a list of 3 finite numbers [m]";
  if (!finite3(workspace_max)) return "'~workspace_max' must be a list of 3 finite numbers [m]";
  {
    Workspace w = workspaceBox();
    w.keep_out.push_back({keep_out_frame, Eigen::Vector3d::Zero(), keep_out_radius});
    const std::string why = w.validate();
    if (!why.empty()) return "'~workspace_min', '~workspace_max', '~keep_out_radius': " + why;
  }
  if (!(trust_region_k > 0) || !std::isfinite(trust_region_k) || !(trust_region >= 0) || !std::isfinite(trust_region)) {
    return "'~trust_region_k' must be > 0 and '~trust_region' [rad] >= 0";
  }
  if (!(diagnostic_period > 0) || !(diagnostic_stale_after > 0)) {
    return "'~diagnostic_period' and '~diagnostic_stale_after' must be > 0 [s]";
  }
  if (!(model_check_period > 0)) return "'~model_check_period' must be > 0 [s]";
  return std::string();
}

OptimizerConfig ControllerOptions::optimizer() const {
  OptimizerConfig c;
  c.iterations = iterations;
  c.line_search = line_search_size;
  c.gamma_max = gamma_max;
  c.alpha = alpha;
  c.refine = refine;
  c.direction = directionFromName(direction);
  c.damping = damping;
  return c;
}

Workspace ControllerOptions::workspaceBox() const {
  Workspace w;
  w.min = vec3(workspace_min);
  w.max = vec3(workspace_max);
  return w;
}

}  // namespace tbnpb_control
