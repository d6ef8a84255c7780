// rosrun tbnpb_learning make_kinematic_dataset: samples the PR2 of the URDF + rigid duster (the
// method's geometric simulator; kinematics through tbnpb_kinematics) into a CSV and/or bag dataset.
#include <cmath>
#include <cstdio>
#include <cstdlib>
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

Samples joint angles uniformly within the PR2 right arm's limits (the URDF's) and records the
tip of a rigid duster (stick of l_tool at phi_tool in the gripper, cloth 0.1 m below its end)
for every grasp of the grid. Labels are l<mm>_phi<deg>.

  --out PATH          .csv or .bag (repeat --out to write both)
  --urdf PATH         the PR2's URDF (default: tbnpb_description's urdf/pr2_arm.urdf, found by rospack)
  --per-state N       samples per grasping state (default 1000: the paper's 9000 for 9 states)
  --l LIST            stick lengths [m], comma separated (default 0.3,0.5,0.7)
  --phi LIST          holding angles [deg] (default 0,30,60)
  --torso X           torso_lift_joint [m] (default 0.3)
  --fraction F        fraction of each joint range to sample around its centre (default 1)
  --centre LIST       sample within +-spread of this posture (7 joint angles [rad]) instead
  --spread X          [rad] (default 0.3)
  --seed N            (default 1)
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

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> outs;
  std::vector<double> ls{0.3, 0.5, 0.7}, phis{0.0, M_PI / 6, M_PI / 3};
  int per_state = 1000;
  uint64_t seed = 1;
  double fraction = 1.0, spread = 0.3;
  std::vector<double> centre;
  double torso_lift = 0.3;
  std::string urdf_path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::fputs(kHelp, stdout);
      return 0;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "make_kinematic_dataset: %s needs a value (--help)\n", a.c_str());
      return 2;
    }
    const std::string v = argv[++i];
    if (a == "--out")
      outs.push_back(v);
    else if (a == "--per-state")
      per_state = std::atoi(v.c_str());
    else if (a == "--l")
      ls = list(v, 1.0);
    else if (a == "--phi")
      phis = list(v, M_PI / 180.0);
    else if (a == "--urdf")
      urdf_path = v;
    else if (a == "--torso")
      torso_lift = std::atof(v.c_str());
    else if (a == "--fraction")
      fraction = std::atof(v.c_str());
    else if (a == "--centre")
      centre = list(v, 1.0);
    else if (a == "--spread")
      spread = std::atof(v.c_str());
    else if (a == "--seed")
      seed = std::strtoull(v.c_str(), nullptr, 10);
    else {
      std::fprintf(stderr, "make_kinematic_dataset: unknown flag %s (--help)\n", a.c_str());
      return 2;
    }
  }
  if (outs.empty() || per_state < 1 || !(fraction > 0 && fraction <= 1)) {
    std::fprintf(stderr, "make_kinematic_dataset: need --out, --per-state >= 1 and 0 < --fraction <= 1 (--help)\n");
    return 2;
  }
  if (urdf_path.empty()) {
    const std::string description = ros::package::getPath("tbnpb_description");
    if (description.empty()) {
      std::fprintf(stderr, "make_kinematic_dataset: rospack does not find tbnpb_description: give --urdf (--help)\n");
      return 2;
    }
    urdf_path = description + "/urdf/pr2_arm.urdf";
  }
  try {
    const DusterArm arm = pr2DusterArm(tbnpb_kinematics::readFile(urdf_path), torso_lift);
    const Dataset d = kinematicDusterDataset(arm, ls, phis, per_state, seed, fraction, centre, spread);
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
