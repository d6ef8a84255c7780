// rosrun tbnpb_learning replay BAG --model FILE [options]: the learning node's pairing, estimates
// and online update over a recorded bag, in one process without a master (tbnpb/replay.h).
#include <geometry_msgs/PointStamped.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/JointState.h>
#include <sys/stat.h>
#include <tbnpb_learning/UpdaterConfig.h>
#include <tbnpb_msgs/GraspingState.h>
#include <tf2/buffer_core.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <tf2_msgs/TFMessage.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "tbnpb_core/model_io.h"
#include "tbnpb_core/state_file.h"
#include "tbnpb_learning/replay.h"
#include "tbnpb_learning/updater_reconfigure.h"

namespace {

using tbnpb::VectorD;

const char* kUsage =
    "usage: rosrun tbnpb_learning replay BAG --model FILE [options]\n"
    "\n"
    "Runs the learning node's tip pairing, estimates and online update of p over a recorded bag\n"
    "(the node's own TipPairing and GraspingStateUpdater), without a ROS master.\n"
    "\n"
    "  --model FILE           the model the node ran with (required)\n"
    "  --params YAML          the node's parameters, flat 'name: value' lines (e.g.\n"
    "                         $(rospack find tbnpb_learning)/config/updater.yaml)\n"
    "  --NAME VALUE           one of the node's parameters, over the file's: the updater's (mode,\n"
    "                         change_detection, n_thre, n_max, c_collect_deg, lr_p, gn_*, change_*, ...),\n"
    "                         command_source, pairing_tolerance, max_tip_age, estimate_rate,\n"
    "                         pair_at_rest_window, pair_at_rest_tolerance,\n"
    "                         initial_label, initial_p ([a, b]), joint_names ([j1, j2, ...]),\n"
    "                         continuous_joints ([j1, ...]: joint-state angles wrapped, as the node's)\n"
    "  --state FILE           p at the start from the node's state file (its ~state_path)\n"
    "  --initial-from-bag     p at the start from the bag's first grasping state\n"
    "  --lock-step            command_source command: the node ran in lock step (estimates\n"
    "                         throttled by the commands' stamps)\n"
    "  --joint-states-topic T (/joint_states)   --command-topic T (/r_arm_controller/command)\n"
    "  --tip-topic T          (/tool_tip/measured)\n"
    "  --tf-topic T (/tf)     --tf-static-topic T (/tf_static)\n"
    "  --state-topic T        (/tbnpb/grasping_state, for --initial-from-bag)\n"
    "  --after N              the figures after N collected samples too (20)\n"
    "  --out DIR              write DIR/trajectory.csv, DIR/estimates.csv, DIR/summary.json\n"
    "  --quiet                print the figures only\n";

struct Args {
  std::string bag, model, params, state, out;
  std::string joint_states_topic = "/joint_states", command_topic = "/r_arm_controller/command";
  std::string tip_topic = "/tool_tip/measured", tf_topic = "/tf", tf_static_topic = "/tf_static";
  std::string state_topic = "/tbnpb/grasping_state";
  bool initial_from_bag = false, lock_step = false, quiet = false;
  int after = 20;
  std::map<std::string, std::string> set;  // --NAME VALUE
};

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The node's parameters that are not the updater's.
const std::set<std::string> kNodeParams = {
    "command_source",         "pairing_tolerance", "max_tip_age", "estimate_rate", "pair_at_rest_window",
    "pair_at_rest_tolerance", "initial_label",     "initial_p",   "joint_names",   "continuous_joints"};
// Node parameters that mean nothing offline.
const std::set<std::string> kIgnoredParams = {"model_path", "state_path", "adapted_model_path", "diagnostic_period"};

bool isUpdaterParam(const std::string& name) {
  for (const auto& d : tbnpb_learning::UpdaterConfig::__getParamDescriptions__()) {
    if (d->name == name) return true;
  }
  return false;
}

int toInt(const std::string& v, const std::string& what) {
  char* end = nullptr;
  errno = 0;
  const long r = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || errno != 0 || r < INT32_MIN || r > INT32_MAX) {
    throw std::invalid_argument(what + " must be an integer, not '" + v + "'");
  }
  return static_cast<int>(r);
}

double toDouble(const std::string& v, const std::string& what) {
  char* end = nullptr;
  const double r = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0') throw std::invalid_argument(what + " must be a number, not '" + v + "'");
  return r;
}

bool toBool(const std::string& v, const std::string& what) {
  if (v == "true" || v == "True" || v == "TRUE" || v == "1") return true;
  if (v == "false" || v == "False" || v == "FALSE" || v == "0") return false;
  throw std::invalid_argument(what + " must be true or false, not '" + v + "'");
}

// "[a, b, c]" -> {"a", "b", "c"} (quotes dropped).
std::vector<std::string> toList(const std::string& v, const std::string& what) {
  if (v.size() < 2 || v.front() != '[' || v.back() != ']') {
    throw std::invalid_argument(what + " must be a list [a, b, ...], not '" + v + "'");
  }
  std::vector<std::string> out;
  std::stringstream s(v.substr(1, v.size() - 2));
  std::string item;
  while (std::getline(s, item, ',')) {
    const size_t a = item.find_first_not_of(" \t"), b = item.find_last_not_of(" \t");
    item = a == std::string::npos ? "" : item.substr(a, b - a + 1);
    if (item.size() >= 2 && (item[0] == '"' || item[0] == '\'') && item.back() == item[0]) {
      item = item.substr(1, item.size() - 2);
    }
    if (item.empty()) throw std::invalid_argument(what + ": an empty entry in '" + v + "'");
    out.push_back(item);
  }
  return out;
}

Args parseArgs(int argc, char** argv) {
  Args a;
  auto value = [&](int& i) -> std::string {
    if (i + 1 >= argc) throw UsageError(std::string(argv[i]) + " needs a value");
    return argv[++i];
  };
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    if (s == "-h" || s == "--help") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    } else if (s == "--model") {
      a.model = value(i);
    } else if (s == "--params") {
      a.params = value(i);
    } else if (s == "--state") {
      a.state = value(i);
    } else if (s == "--out") {
      a.out = value(i);
    } else if (s == "--joint-states-topic") {
      a.joint_states_topic = value(i);
    } else if (s == "--command-topic") {
      a.command_topic = value(i);
    } else if (s == "--tip-topic") {
      a.tip_topic = value(i);
    } else if (s == "--tf-topic") {
      a.tf_topic = value(i);
    } else if (s == "--tf-static-topic") {
      a.tf_static_topic = value(i);
    } else if (s == "--state-topic") {
      a.state_topic = value(i);
    } else if (s == "--after") {
      a.after = toInt(value(i), "--after");
      if (a.after < 0) throw UsageError("--after must be >= 0");
    } else if (s == "--initial-from-bag") {
      a.initial_from_bag = true;
    } else if (s == "--lock-step") {
      a.lock_step = true;
    } else if (s == "--quiet") {
      a.quiet = true;
    } else if (s.rfind("--", 0) == 0 && s.size() > 2) {
      std::string name = s.substr(2);
      for (char& c : name)
        if (c == '-') c = '_';
      if (!isUpdaterParam(name) && !kNodeParams.count(name)) throw UsageError("unknown option " + s);
      a.set[name] = value(i);
    } else if (a.bag.empty() && s[0] != '-') {
      a.bag = s;
    } else {
      throw UsageError("unexpected argument '" + s + "'");
    }
  }
  if (a.bag.empty()) throw UsageError("give the bag");
  if (a.model.empty()) throw UsageError("give --model FILE (the model the node ran with)");
  return a;
}

// The updater's configuration as the node makes it: the dynamic_reconfigure defaults, the
// parameters given (by their types in cfg/Updater.cfg), then the node's conversion.
tbnpb::UpdaterConfig updaterConfig(const std::map<std::string, std::string>& params) {
  tbnpb_learning::UpdaterConfig rc = tbnpb_learning::UpdaterConfig::__getDefault__();
  dynamic_reconfigure::Config msg;
  for (const auto& d : tbnpb_learning::UpdaterConfig::__getParamDescriptions__()) {
    const auto it = params.find(d->name);
    if (it == params.end()) continue;
    const std::string what = "'" + d->name + "'";
    if (d->type == "bool") {
      dynamic_reconfigure::BoolParameter b;
      b.name = d->name;
      b.value = toBool(it->second, what);
      msg.bools.push_back(b);
    } else if (d->type == "int") {
      dynamic_reconfigure::IntParameter p;
      p.name = d->name;
      p.value = toInt(it->second, what);
      msg.ints.push_back(p);
    } else if (d->type == "double") {
      dynamic_reconfigure::DoubleParameter p;
      p.name = d->name;
      p.value = toDouble(it->second, what);
      msg.doubles.push_back(p);
    } else {
      dynamic_reconfigure::StrParameter p;
      p.name = d->name;
      p.value = it->second;
      msg.strs.push_back(p);
    }
  }
  if (!rc.__fromMessage__(msg)) throw std::invalid_argument("the updater's parameters were not all taken");
  try {
    return tbnpb::updaterFromReconfigure(rc);  // as the learning node takes them
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("updater parameters: ") + e.what());
  }
}

// p at the start, as the node chooses it: ~initial_p, ~initial_label, the PB table's centre.
VectorD initialP(const tbnpb::TbnpbModel& model, const std::map<std::string, std::string>& params) {
  const auto p = params.find("initial_p");
  if (p != params.end()) {
    const std::vector<std::string> items = toList(p->second, "'initial_p'");
    VectorD v(static_cast<Eigen::Index>(items.size()));
    for (size_t i = 0; i < items.size(); ++i) v[static_cast<Eigen::Index>(i)] = toDouble(items[i], "'initial_p'");
    if (v.size() != model.dimP() || !v.allFinite()) {
      throw std::invalid_argument("'initial_p' needs " + std::to_string(model.dimP()) + " finite values");
    }
    return v;
  }
  const auto l = params.find("initial_label");
  if (l != params.end() && !l->second.empty()) {
    const int k = model.pbTable().find(l->second);
    if (k < 0) throw std::invalid_argument("'initial_label' " + l->second + " is not a trained state of the model");
    return model.pbTable().values.col(k);
  }
  if (model.pbTable().size() > 0) return model.pbTable().values.rowwise().mean();
  return VectorD::Zero(model.dimP());
}

std::string topicsOf(rosbag::View& view) {
  std::map<std::string, std::string> topics;
  for (const rosbag::ConnectionInfo* c : view.getConnections()) topics[c->topic] = c->datatype;
  std::string s;
  for (const auto& t : topics) s += (s.empty() ? "" : ", ") + t.first + " (" + t.second + ")";
  return s.empty() ? "none" : s;
}

// The type recorded on a topic ("" when the bag has none).
std::string typeOf(rosbag::View& view, const std::string& topic) {
  for (const rosbag::ConnectionInfo* c : view.getConnections())
    if (c->topic == topic) return c->datatype;
  return "";
}

void mkdirs(const std::string& dir) {
  std::string path;
  std::stringstream s(dir);
  std::string part;
  if (!dir.empty() && dir[0] == '/') path = "/";
  while (std::getline(s, part, '/')) {
    if (part.empty()) continue;
    path += part + "/";
    if (::mkdir(path.c_str(), 0755) != 0 && errno != EEXIST) {
      throw std::runtime_error("cannot make the directory " + path + ": " + std::strerror(errno));
    }
  }
}

std::string mm(double v) {
  char buf[32];
  if (!std::isfinite(v)) return "-";
  std::snprintf(buf, sizeof(buf), "%.2f mm", 1e3 * v);
  return buf;
}

int run(const Args& args) {
  const auto wall_start = std::chrono::steady_clock::now();
  std::map<std::string, std::string> params;
  if (!args.params.empty()) params = tbnpb::readFlatYaml(args.params);
  for (const auto& kv : args.set) params[kv.first] = kv.second;
  for (const auto& kv : params) {
    if (!isUpdaterParam(kv.first) && !kNodeParams.count(kv.first) && !kIgnoredParams.count(kv.first)) {
      std::fprintf(stderr, "replay: warning: %s: '%s' is not a parameter of the learning node; ignored\n",
                   args.params.c_str(), kv.first.c_str());
    }
  }
  const tbnpb::UpdaterConfig config = updaterConfig(params);
  tbnpb::ReplayOptions options;
  if (params.count("command_source")) options.source = tbnpb::commandSourceFromName(params.at("command_source"));
  if (params.count("pairing_tolerance"))
    options.pairing_tolerance = toDouble(params.at("pairing_tolerance"), "'pairing_tolerance'");
  if (params.count("max_tip_age")) options.max_tip_age = toDouble(params.at("max_tip_age"), "'max_tip_age'");
  if (params.count("pair_at_rest_window"))
    options.pair_at_rest_window = toDouble(params.at("pair_at_rest_window"), "'pair_at_rest_window'");
  if (params.count("pair_at_rest_tolerance"))
    options.pair_at_rest_tolerance = toDouble(params.at("pair_at_rest_tolerance"), "'pair_at_rest_tolerance'");
  if (params.count("estimate_rate")) options.estimate_rate = toDouble(params.at("estimate_rate"), "'estimate_rate'");
  options.lock_step = args.lock_step;
  if (params.count("continuous_joints")) {
    options.continuous_joints = toList(params.at("continuous_joints"), "'continuous_joints'");
  }
  const std::string why = options.validate();
  if (!why.empty()) throw std::invalid_argument(why);

  tbnpb::TbnpbModel model;
  try {
    model = tbnpb::loadModel(args.model);
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot load the model " + args.model + ": " + e.what());
  }
  if (params.count("joint_names")) {
    model.joint_names = toList(params.at("joint_names"), "'joint_names'");
    if (static_cast<int>(model.joint_names.size()) != model.dimU()) {
      throw std::invalid_argument("'joint_names' has " + std::to_string(model.joint_names.size()) +
                                  " names, the model's dim(u) is " + std::to_string(model.dimU()));
    }
  }
  if (model.joint_names.empty()) {
    throw std::invalid_argument("the model " + args.model + " has no joint names: give --joint_names [j1, ...]");
  }
  VectorD p0 = initialP(model, params);
  std::string p0_from = params.count("initial_p")       ? "initial_p"
                        : params.count("initial_label") ? "initial_label " + params.at("initial_label")
                                                        : "the centre of the PB table";
  if (!args.state.empty()) {
    const tbnpb::StateFile::Loaded s = tbnpb::StateFile(args.state).load(model.dimP());
    if (s.status != tbnpb::StateFile::Status::kLoaded) {
      throw std::invalid_argument("the state file " + args.state + ": " +
                                  (s.status == tbnpb::StateFile::Status::kAbsent ? "no such file" : s.why));
    }
    p0 = s.record.p;
    p0_from = "the state file " + args.state;
  }

  rosbag::Bag bag;
  try {
    bag.open(args.bag, rosbag::bagmode::Read);
  } catch (const rosbag::BagUnindexedException&) {
    throw std::runtime_error("the bag " + args.bag +
                             " has no index (cut short while recording?): `rosbag reindex` it first");
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot read the bag " + args.bag + " (damaged or cut short?): " + e.what());
  }
  rosbag::View everything(bag);
  const std::string command_topic =
      options.source == tbnpb::CommandSource::kJointStates ? args.joint_states_topic : args.command_topic;
  const std::string command_type = options.source == tbnpb::CommandSource::kJointStates
                                       ? "sensor_msgs/JointState"
                                       : "trajectory_msgs/JointTrajectory";
  const std::vector<std::pair<std::string, std::string>> wanted = {{command_topic, command_type},
                                                                   {args.tip_topic, "geometry_msgs/PointStamped"}};
  for (const auto& w : wanted) {
    const std::string type = typeOf(everything, w.first);
    if (type.empty()) {
      throw std::runtime_error("the bag has no " + w.first + " (" + w.second + "); it has: " + topicsOf(everything));
    }
    if (type != w.second) throw std::runtime_error(w.first + " holds " + type + " in the bag, not " + w.second);
  }
  for (const std::string& t : {args.tf_topic, args.tf_static_topic}) {
    const std::string type = typeOf(everything, t);
    if (!type.empty() && type != "tf2_msgs/TFMessage") {
      throw std::runtime_error(t + " holds " + type + " in the bag, not tf2_msgs/TFMessage");
    }
  }
  const double bag_seconds = (everything.getEndTime() - everything.getBeginTime()).toSec();

  if (args.initial_from_bag) {
    const std::string type = typeOf(everything, args.state_topic);
    if (type != "tbnpb_msgs/GraspingState") {
      throw std::runtime_error("--initial-from-bag: the bag has no " + args.state_topic +
                               " (tbnpb_msgs/GraspingState); it has: " + topicsOf(everything));
    }
    rosbag::View states(bag, rosbag::TopicQuery(args.state_topic));
    for (const rosbag::MessageInstance& m : states) {
      const auto s = m.instantiate<tbnpb_msgs::GraspingState>();
      if (!s) continue;
      if (static_cast<int>(s->p.size()) != model.dimP()) {
        throw std::runtime_error("the bag's first grasping state has a p of " + std::to_string(s->p.size()) +
                                 " values; the model's dim(p) is " + std::to_string(model.dimP()));
      }
      p0 = Eigen::Map<const VectorD>(s->p.data(), static_cast<Eigen::Index>(s->p.size()));
      p0_from = "the bag's first grasping state";
      break;
    }
  }

  // tf: every transform of the bag, looked up at each tip's stamp (the node waits up to 50 ms for
  // one that has not come yet; here all have come)
  tf2::BufferCore tf(ros::Duration(bag_seconds + 60.0));
  int transforms = 0;
  {
    rosbag::View tfs(bag, rosbag::TopicQuery(std::vector<std::string>{args.tf_topic, args.tf_static_topic}));
    for (const rosbag::MessageInstance& m : tfs) {
      const auto msg = m.instantiate<tf2_msgs::TFMessage>();
      if (!msg) continue;
      const bool is_static = m.getTopic() == args.tf_static_topic;
      for (const auto& t : msg->transforms) {
        if (tf.setTransform(t, "bag", is_static)) ++transforms;
      }
    }
  }

  tbnpb::Replay replay(model, p0, config, options);
  const std::string frame = model.frame_id;
  int tip_messages = 0, command_messages = 0;
  rosbag::View inputs(bag, rosbag::TopicQuery(std::vector<std::string>{command_topic, args.tip_topic}));
  for (const rosbag::MessageInstance& m : inputs) {
    const int64_t received = static_cast<int64_t>(m.getTime().toNSec());
    if (m.getTopic() == args.tip_topic) {
      const auto tip = m.instantiate<geometry_msgs::PointStamped>();
      if (!tip) continue;
      ++tip_messages;
      tbnpb::Replay::ToModelFrame to_model;
      if (!tip->header.frame_id.empty() && tip->header.frame_id != frame) {
        to_model = [&](VectorD& x, std::string& why) {
          try {
            geometry_msgs::PointStamped out;
            tf2::doTransform(*tip, out, tf.lookupTransform(frame, tip->header.frame_id, tip->header.stamp));
            x << out.point.x, out.point.y, out.point.z;
            return true;
          } catch (const tf2::TransformException& e) {
            why = "cannot transform the tip from '" + tip->header.frame_id + "' to '" + frame + "': " + e.what();
            return false;
          }
        };
      }
      replay.tip(static_cast<int64_t>(tip->header.stamp.toNSec()), received, tip->point.x, tip->point.y, tip->point.z,
                 to_model);
    } else if (options.source == tbnpb::CommandSource::kJointStates) {
      const auto js = m.instantiate<sensor_msgs::JointState>();
      if (!js) continue;
      ++command_messages;
      replay.jointState(static_cast<int64_t>(js->header.stamp.toNSec()), received, js->name, js->position);
    } else {
      const auto cmd = m.instantiate<trajectory_msgs::JointTrajectory>();
      if (!cmd) continue;
      ++command_messages;
      const bool points = !cmd->points.empty();
      replay.command(static_cast<int64_t>(cmd->header.stamp.toNSec()), received, cmd->joint_names,
                     points ? &cmd->points.back().positions : nullptr,
                     points ? static_cast<int64_t>(cmd->points.back().time_from_start.toNSec()) : 0);
    }
  }
  bag.close();
  const tbnpb::ReplayFigures f = replay.figures(args.after);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const char* what = options.source == tbnpb::CommandSource::kJointStates ? "joint state" : "command";

  if (replay.commandsUsed() == 0) {
    std::string names;
    for (const auto& n : model.joint_names) names += (names.empty() ? "" : ", ") + n;
    throw std::runtime_error("no " + std::string(what) + " of " + command_topic + " (" +
                             std::to_string(command_messages) + " in the bag) names the model's joints (" + names +
                             ")" +
                             (replay.lastCommandRefusal().empty() ? "" : "; last: " + replay.lastCommandRefusal()));
  }
  if (f.paired == 0) {
    std::string reasons;
    for (const auto& r : f.refused) reasons += (reasons.empty() ? "" : ", ") + r.first + " " + std::to_string(r.second);
    std::string last;
    for (const auto& t : replay.tips())
      if (!t.paired()) last = t.why;
    throw std::runtime_error("none of the " + std::to_string(tip_messages) + " tips of " + args.tip_topic +
                             " paired (refused: " + (reasons.empty() ? "none" : reasons) + ")" +
                             (last.empty() ? "" : "; last: " + last));
  }

  if (!args.out.empty()) {
    mkdirs(args.out);
    tbnpb::writeFileAtomically(args.out + "/trajectory.csv", tbnpb::replayTrajectoryCsv(replay));
    tbnpb::writeFileAtomically(args.out + "/estimates.csv", tbnpb::replayEstimatesCsv(replay));
    tbnpb::writeFileAtomically(args.out + "/summary.json",
                               tbnpb::replaySummaryJson(f, args.bag, args.model, bag_seconds, wall));
  }

  if (!args.quiet) {
    std::printf("bag %s: %.1f s recorded; model %s (dim(u) %d, dim(p) %d, frame %s)\n", args.bag.c_str(), bag_seconds,
                args.model.c_str(), model.dimU(), model.dimP(), frame.c_str());
    std::printf("updater: mode %s, change detection %s; p from %s; pairing tips with %s (%s)\n",
                tbnpb::updateModeName(config.mode).c_str(), config.change_detection ? "on" : "off", p0_from.c_str(),
                tbnpb::commandSourceName(options.source), command_topic.c_str());
    std::printf("%ss: %d used, %d refused, %d naming none of the model's joints; %d transforms\n", what, f.commands,
                f.commands_refused, f.commands_foreign, transforms);
    std::string reasons;
    for (const auto& r : f.refused) reasons += (reasons.empty() ? "" : ", ") + r.first + " " + std::to_string(r.second);
    std::printf("tips: %d, paired %d, refused %d (%s)\n", f.tips, f.paired, f.tips - f.paired,
                reasons.empty() ? "none" : reasons.c_str());
  }
  std::printf("samples collected %d, updates %d, grasp changes %d, estimates published %d\n", f.collected, f.updates,
              f.grasp_changes, f.estimates);
  std::printf("|h(u, p) - measured tip| over %d paired tips: mean %s, median %s\n", f.paired, mm(f.mean_error).c_str(),
              mm(f.median_error).c_str());
  std::printf("  after %d collected samples (%d tips): mean %s, median %s\n", f.after_n, f.paired_after,
              mm(f.mean_error_after).c_str(), mm(f.median_error_after).c_str());
  std::string p_end;
  for (int i = 0; i < replay.updater().p().size(); ++i) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%s%.6g", i ? ", " : "", replay.updater().p()[i]);
    p_end += buf;
  }
  std::printf("p at the end: [%s]\n", p_end.c_str());
  std::printf("wall time %.3f s, %.3f s per recorded minute\n", wall,
              bag_seconds > 0 ? wall / (bag_seconds / 60.0) : 0.0);
  if (!args.out.empty()) std::printf("written: %s/{trajectory.csv, estimates.csv, summary.json}\n", args.out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  try {
    args = parseArgs(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "replay: %s\n\n%s", e.what(), kUsage);
    return 2;
  }
  try {
    return run(args);
  } catch (const ros::Exception& e) {
    // rosbag's and the messages' deserialisation: a bag that opened but does not read through
    std::fprintf(stderr, "replay: cannot read the bag %s (damaged or cut short?): %s\n", args.bag.c_str(), e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "replay: %s\n", e.what());
    return 1;
  }
}
