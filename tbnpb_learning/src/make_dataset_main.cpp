// rosrun tbnpb_learning make_kinematic_dataset: samples a URDF arm holding the method's rigid
// duster (the method's geometric simulator: tbnpb_learning/urdf_duster_arm.h, kinematics through
// tbnpb_kinematics) into a CSV and/or bag dataset. The PR2's right arm by default; any chain of
// any URDF with --joints and --tool-frame (the MusashiLarm's test model is made this way).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <ros/package.h>

#include "tbnpb_core/kinematic_duster.h"
#include "tbnpb_kinematics/tree_kinematics.h"
#include "tbnpb_learning/bag_io.h"
#include "tbnpb_learning/urdf_duster_arm.h"

using namespace tbnpb;

namespace {

const char* kHelp = R"(usage: rosrun tbnpb_learning make_kinematic_dataset --out D.csv|D.bag [options]

Samples joint angles uniformly within the arm's limits (the URDF's) and records the tip of a
rigid duster (stick of l_tool along R_z(psi_tool) R_y(phi_tool) x of the tool frame, cloth 0.1 m
below its end) for every grasp of the grid l x phi x psi. Labels are l<mm>_phi<deg>[_psi<deg>].

  --out PATH          .csv or .bag (repeat --out to write both)
  --urdf PATH         the robot's URDF (default: tbnpb_description's urdf/pr2_arm.urdf, found by rospack)
  --per-state N       samples per grasping state (default 1000: the paper's 9000 for 9 states)
  --l LIST            stick lengths [m], comma separated (default 0.3,0.5,0.7)
  --phi LIST          holding angles [deg] (default 0,30,60)
  --psi LIST          perpendicular angles [deg] (default 0)
  --fraction F        fraction of each joint range to sample around its centre (default 1)
  --centre LIST       sample within +-spread of this posture (one angle per joint [rad]) instead
  --spread X          [rad] (default 0.3)
  --seed N            (default 1)

The arm (default: the PR2's right arm, base_link -> r_gripper_tool_frame, the 7 joints below
torso_lift_link):
  --torso X           the PR2's torso_lift_joint [m] (default 0.3)
  --joints LIST       the joints of u, comma separated (another arm; needs --tool-frame)
  --tool-frame NAME   the frame that holds the tool
  --base-frame NAME   the frame of the tips (default base_link)
  --held LIST         name=position of chain joints outside u (default 0 each)
)";

std::vector<double> list(const std::string& s, double scale) {
  std::vector<double> v;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const double d = std::strtod(item.c_str(), &end);
    if (end == item.c_str() || *end || !std::isfinite(d)) {
      std::fprintf(stderr, "make_kinematic_dataset: '%s' is not a number list\n", s.c_str());
      std::exit(2);
    }
    v.push_back(d * scale);
  }
  return v;
}

std::vector<std::string> words(const std::string& s) {
  std::vector<std::string> v;
  std::stringstream in(s);
  for (std::string w; std::getline(in, w, ',');) v.push_back(w);
  return v;
}

[[noreturn]] void usageError(const std::string& why) {
  std::fprintf(stderr, "make_kinematic_dataset: %s (--help)\n", why.c_str());
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> outs;
  std::vector<double> ls{0.3, 0.5, 0.7}, phis{0.0, M_PI / 6, M_PI / 3}, psis{0.0};
  int per_state = 1000;
  uint64_t seed = 1;
  double fraction = 1.0, spread = 0.3;
  std::vector<double> centre;
  double torso_lift = 0.3;
  bool torso_given = false;
  std::string urdf_path, tool_frame, base_frame = "base_link";
  std::vector<std::string> joints;
  std::map<std::string, double> held;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::fputs(kHelp, stdout);
      return 0;
    }
    if (i + 1 >= argc) usageError(a + " needs a value");
    const std::string v = argv[++i];
    if (a == "--out") {
      outs.push_back(v);
    } else if (a == "--per-state") {
      per_state = std::atoi(v.c_str());
    } else if (a == "--l") {
      ls = list(v, 1.0);
    } else if (a == "--phi") {
      phis = list(v, M_PI / 180.0);
    } else if (a == "--psi") {
      psis = list(v, M_PI / 180.0);
    } else if (a == "--urdf") {
      urdf_path = v;
    } else if (a == "--torso") {
      torso_lift = std::atof(v.c_str());
      torso_given = true;
    } else if (a == "--fraction") {
      fraction = std::atof(v.c_str());
    } else if (a == "--centre") {
      centre = list(v, 1.0);
    } else if (a == "--spread") {
      spread = std::atof(v.c_str());
    } else if (a == "--seed") {
      seed = std::strtoull(v.c_str(), nullptr, 10);
    } else if (a == "--joints") {
      joints = words(v);
    } else if (a == "--tool-frame") {
      tool_frame = v;
    } else if (a == "--base-frame") {
      base_frame = v;
    } else if (a == "--held") {
      for (const auto& w : words(v)) {
        const size_t eq = w.find('=');
        const std::vector<double> x = eq == std::string::npos ? std::vector<double>{} : list(w.substr(eq + 1), 1.0);
        if (eq == 0 || x.size() != 1) usageError("--held wants name=position, not '" + w + "'");
        held[w.substr(0, eq)] = x[0];
      }
    } else {
      usageError("unknown flag " + a);
    }
  }
  if (outs.empty() || per_state < 1 || !(fraction > 0 && fraction <= 1) || !(spread >= 0)) {
    usageError("need --out, --per-state >= 1, 0 < --fraction <= 1 and --spread >= 0");
  }
  if (joints.empty() != tool_frame.empty()) usageError("--joints and --tool-frame go together");
  if (!joints.empty() && torso_given) usageError("--torso is the PR2's; another arm holds joints with --held");
  if (urdf_path.empty()) {
    const std::string description = ros::package::getPath("tbnpb_description");
    if (description.empty()) usageError("rospack does not find tbnpb_description: give --urdf");
    urdf_path = description + "/urdf/pr2_arm.urdf";
  }
  try {
    const std::string xml = tbnpb_kinematics::readFile(urdf_path);
    const DusterArm arm =
        joints.empty() ? pr2DusterArm(xml, torso_lift) : urdfDusterArm(xml, base_frame, tool_frame, joints, held);
    const Dataset d = kinematicDusterDataset(arm, ls, phis, per_state, seed, fraction, centre, spread, psis);
    for (const auto& o : outs) {
      if (o.size() > 4 && o.compare(o.size() - 4, 4, ".bag") == 0)
        writeBag(d, o);
      else
        writeCsv(d, o);
      std::printf("make_kinematic_dataset: %d samples of %zu states written to %s\n", d.size(), d.labels.size(),
                  o.c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_kinematic_dataset: %s\n", e.what());
    return 1;
  }
  return 0;
}
