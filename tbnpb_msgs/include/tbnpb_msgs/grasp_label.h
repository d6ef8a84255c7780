// The grasp label, one definition for C++ and Python (src/tbnpb_msgs/grasp_label.py; the two
// agree on the shared vectors in test/grasp_labels.txt):
//
//   l<l_tool in mm>_phi<phi_tool in deg>[_psi<psi_tool in deg>]     l500_phi30, l500_phi30_psi-30
//
// Each value is rounded half away from zero (std::lround: 30.5 deg -> 31, -0.5 deg -> -1), degrees
// as x * 180 / pi; "_psi" only when psi_tool rounds to a non-zero degree. Parsing takes 1-6 digits
// per value (l non-negative, phi and psi optionally negative), surrounding white space ignored,
// degrees back as d * pi / 180. Header-only, the STL alone (no ROS): the learning core uses it.
#ifndef TBNPB_MSGS_GRASP_LABEL_H
#define TBNPB_MSGS_GRASP_LABEL_H

#include <cctype>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tbnpb_msgs {

namespace grasp_label_detail {
constexpr double kPi = 3.14159265358979323846;  // M_PI, Python's math.pi

// Reads [-]digits (1-6 of them) at text[*pos]; false when there are none or too many.
inline bool readInt(const std::string& text, size_t* pos, bool allow_sign, long* value) {
  size_t i = *pos;
  bool negative = false;
  if (allow_sign && i < text.size() && text[i] == '-') {
    negative = true;
    ++i;
  }
  const size_t first = i;
  long v = 0;
  while (i < text.size() && text[i] >= '0' && text[i] <= '9' && i - first < 7) v = 10 * v + (text[i++] - '0');
  if (i == first || i - first > 6) return false;
  *value = negative ? -v : v;
  *pos = i;
  return true;
}

inline bool readLiteral(const std::string& text, size_t* pos, const char* literal) {
  const std::string l(literal);
  if (text.compare(*pos, l.size(), l) != 0) return false;
  *pos += l.size();
  return true;
}
}  // namespace grasp_label_detail

/// "l500_phi30" for l_tool 0.5 m, phi_tool 30 deg; "_psi-30" appended for psi_tool -30 deg.
/// Throws std::invalid_argument on a non-finite value.
inline std::string graspLabel(double l_tool, double phi_tool, double psi_tool = 0.0) {
  if (!std::isfinite(l_tool) || !std::isfinite(phi_tool) || !std::isfinite(psi_tool)) {
    throw std::invalid_argument("a grasp label needs finite l_tool, phi_tool and psi_tool");
  }
  using grasp_label_detail::kPi;
  std::string s =
      "l" + std::to_string(std::lround(l_tool * 1000.0)) + "_phi" + std::to_string(std::lround(phi_tool * 180.0 / kPi));
  const long psi = std::lround(psi_tool * 180.0 / kPi);
  if (psi != 0) s += "_psi" + std::to_string(psi);
  return s;
}

/// The values of a label [m, rad]; has_psi says whether it named a psi_tool (0 otherwise).
struct GraspLabelValues {
  double l_tool = 0.0, phi_tool = 0.0, psi_tool = 0.0;
  bool has_psi = false;
};

/// Parses a geometric label (l500_phi30, l500_phi30_psi-30); false, with a sentence in *why when
/// given, for anything else (free grasps such as grasp1 included).
inline bool parseGraspLabel(const std::string& label, GraspLabelValues* out, std::string* why = nullptr) {
  using namespace grasp_label_detail;
  size_t a = 0, b = label.size();
  while (a < b && std::isspace(static_cast<unsigned char>(label[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(label[b - 1]))) --b;
  const std::string text = label.substr(a, b - a);
  size_t pos = 0;
  long l = 0, phi = 0, psi = 0;
  bool ok = readLiteral(text, &pos, "l") && readInt(text, &pos, false, &l) && readLiteral(text, &pos, "_phi") &&
            readInt(text, &pos, true, &phi);
  bool has_psi = false;
  if (ok && pos < text.size()) {
    has_psi = true;
    ok = readLiteral(text, &pos, "_psi") && readInt(text, &pos, true, &psi) && pos == text.size();
  }
  if (!ok) {
    if (why) {
      *why = "'" + label +
             "' is not a grasp label like l500_phi30 or l500_phi30_psi-30 (l_tool in mm, phi_tool and psi_tool in "
             "deg)";
    }
    return false;
  }
  out->l_tool = static_cast<double>(l) / 1000.0;
  out->phi_tool = static_cast<double>(phi) * kPi / 180.0;
  out->psi_tool = static_cast<double>(psi) * kPi / 180.0;
  out->has_psi = has_psi;
  return true;
}

}  // namespace tbnpb_msgs

#endif  // TBNPB_MSGS_GRASP_LABEL_H
