// make_geometric_data: samples a URDF arm holding a rigid tool (GeometricModel) into a CSV of
// tbnpb_learning (header grasp,u0..,x,y,z), for the test models of robots that have no analytic
// model in tbnpb_learning (the MusashiLarm). A test fixture, not the method's data collection
// (launch_scripts/scripts/collect_data). Joints of the chain outside u are held at 0.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "tbnpb_control/geometric_model.h"
#include "tbnpb_msgs/grasp_label.h"

using namespace tbnpb_control;

namespace {

const char* kHelp = R"(usage: make_geometric_data --urdf F --joints A,B,.. --centre Q,.. --out D.csv [options]

  --urdf FILE        the robot's URDF
  --frame NAME       model frame (default base_link)
  --tool-frame NAME  the frame that holds the tool (default l_hand_tool_frame)
  --joints LIST      the joints of u, comma separated
  --centre LIST      sample uniformly within +-spread of this posture [rad], clamped to the limits
  --spread X         [rad] (default 0.35)
  --l LIST           stick lengths [m] (default 0.5)
  --phi LIST         holding angles [deg] (default 30)
  --psi LIST         perpendicular angles [deg] (default 0)
  --per-state N      samples per grasp (default 1000)
  --seed N           (default 1)
  --out FILE         the CSV to write
)";

[[noreturn]] void fail(const std::string& why) {
  std::fprintf(stderr, "make_geometric_data: %s (--help)\n", why.c_str());
  std::exit(2);
}

std::vector<std::string> words(const std::string& s) {
  std::vector<std::string> v;
  std::stringstream in(s);
  for (std::string w; std::getline(in, w, ',');) v.push_back(w);
  return v;
}

std::vector<double> numbers(const std::string& s, double scale) {
  std::vector<double> v;
  for (const auto& w : words(s)) {
    char* end = nullptr;
    const double d = std::strtod(w.c_str(), &end);
    if (end == w.c_str() || *end || !std::isfinite(d)) fail("'" + s + "' is not a number list");
    v.push_back(d * scale);
  }
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  std::string urdf_path, frame = "base_link", tool_frame = "l_hand_tool_frame", out_path;
  std::vector<std::string> joints;
  std::vector<double> centre, ls{0.5}, phis{M_PI / 6}, psis{0.0};
  double spread = 0.35;
  int per_state = 1000;
  unsigned long seed = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::fputs(kHelp, stdout);
      return 0;
    }
    if (i + 1 >= argc) fail(a + " needs a value");
    const std::string v = argv[++i];
    if (a == "--urdf")
      urdf_path = v;
    else if (a == "--frame")
      frame = v;
    else if (a == "--tool-frame")
      tool_frame = v;
    else if (a == "--joints")
      joints = words(v);
    else if (a == "--centre")
      centre = numbers(v, 1.0);
    else if (a == "--spread")
      spread = numbers(v, 1.0).at(0);
    else if (a == "--l")
      ls = numbers(v, 1.0);
    else if (a == "--phi")
      phis = numbers(v, M_PI / 180);
    else if (a == "--psi")
      psis = numbers(v, M_PI / 180);
    else if (a == "--per-state")
      per_state = std::atoi(v.c_str());
    else if (a == "--seed")
      seed = std::strtoul(v.c_str(), nullptr, 10);
    else if (a == "--out")
      out_path = v;
    else
      fail("unknown option " + a);
  }
  if (urdf_path.empty() || out_path.empty() || joints.empty()) fail("need --urdf, --joints and --out");
  if (centre.size() != joints.size()) fail("--centre needs one angle per joint");
  if (!(spread >= 0) || per_state < 1) fail("need --spread >= 0 and --per-state >= 1");
  std::ifstream in(urdf_path);
  if (!in) fail("cannot read " + urdf_path);
  std::stringstream xml;
  xml << in.rdbuf();
  try {
    const GeometricModel model(xml.str(), frame, tool_frame, joints);
    const VectorD c = Eigen::Map<const VectorD>(centre.data(), static_cast<Eigen::Index>(centre.size()));
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> offset(-spread, spread);
    std::ostringstream csv;
    csv << "grasp";
    for (size_t k = 0; k < joints.size(); ++k) csv << ",u" << k;
    csv << ",x,y,z\n";
    csv.precision(17);
    for (double l : ls) {
      for (double phi : phis) {
        for (double psi : psis) {
          RigidTool tool;
          tool.l_tool = l;
          tool.phi_tool = phi;
          tool.psi_tool = psi;
          const std::string name = tbnpb_msgs::graspLabel(l, phi, psi);  // the simulators' labels
          for (int n = 0; n < per_state; ++n) {
            VectorD u = c;
            for (Eigen::Index k = 0; k < u.size(); ++k) u[k] += offset(rng);
            u = u.cwiseMax(model.lower()).cwiseMin(model.upper());
            const Eigen::Vector3d x = model.tip(u, tool);
            csv << name;
            for (Eigen::Index k = 0; k < u.size(); ++k) csv << ',' << u[k];
            csv << ',' << x.x() << ',' << x.y() << ',' << x.z() << '\n';
          }
        }
      }
    }
    std::ofstream out(out_path);
    out << csv.str();
    out.close();
    if (out.fail()) fail("cannot write " + out_path);
  } catch (const std::exception& e) {
    fail(e.what());
  }
  return 0;
}
