#include "tbnpb_perception/color_calibration.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

namespace tbnpb_perception {
namespace {

constexpr float kDegPerRad = static_cast<float>(180.0 / M_PI);

// angle in [-180, 180)
float wrap180(float deg) {
  float d = std::fmod(deg + 180.f, 360.f);
  if (d < 0.f) d += 360.f;
  return d - 180.f;
}

// angle in [0, 360)
float wrap360(float deg) {
  float d = std::fmod(deg, 360.f);
  if (d < 0.f) d += 360.f;
  if (d >= 360.f) d -= 360.f;  // (rounding)
  return d;
}

float clamp01(float v) { return std::min(1.f, std::max(0.f, v)); }

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

}  // namespace

bool finiteAt(const CloudView& view, std::size_t i) {
  const Eigen::Vector3f p = view.xyz(i);
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z());
}

std::vector<std::uint32_t> pointsNear(const CloudView& view, const Eigen::Vector3f& centre, float radius) {
  if (!(radius > 0.f) || !std::isfinite(radius) || !centre.allFinite()) {
    throw std::invalid_argument("the selection needs a finite centre and a radius > 0");
  }
  std::vector<std::uint32_t> out;
  const float r2 = radius * radius;
  for (std::size_t i = 0; i < view.size(); ++i) {
    const Eigen::Vector3f p = view.xyz(i);
    if (!p.allFinite()) continue;
    if ((p - centre).squaredNorm() <= r2) out.push_back(static_cast<std::uint32_t>(i));
  }
  return out;
}

void validate(const CentreSelection& s) {
  if (!(s.window > 0.f && s.window <= 1.f)) throw std::invalid_argument("the centre window must be in (0, 1]");
  if (!(s.min_depth >= 0.f && s.max_depth > s.min_depth && std::isfinite(s.max_depth))) {
    throw std::invalid_argument("the depth range must satisfy 0 <= min_depth < max_depth (finite)");
  }
  validate(s.cluster);
}

std::vector<std::uint32_t> centreCluster(const CloudView& view, const CentreSelection& s) {
  validate(s);
  if (view.height <= 1) throw std::invalid_argument("the centre window needs an organised cloud (height > 1)");
  const auto half_w = static_cast<std::uint32_t>(0.5f * s.window * static_cast<float>(view.width));
  const auto half_h = static_cast<std::uint32_t>(0.5f * s.window * static_cast<float>(view.height));
  const std::uint32_t cx = view.width / 2, cy = view.height / 2;
  const std::uint32_t c0 = cx > half_w ? cx - half_w : 0, c1 = std::min(view.width, cx + half_w + 1);
  const std::uint32_t r0 = cy > half_h ? cy - half_h : 0, r1 = std::min(view.height, cy + half_h + 1);
  std::vector<Eigen::Vector3f> points;
  std::vector<std::uint32_t> index;
  for (std::uint32_t r = r0; r < r1; ++r) {
    for (std::uint32_t c = c0; c < c1; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * view.width + c;
      const Eigen::Vector3f p = view.xyz(i);
      if (!p.allFinite() || p.z() < s.min_depth || p.z() > s.max_depth) continue;
      points.push_back(p);
      index.push_back(static_cast<std::uint32_t>(i));
    }
  }
  const std::vector<std::vector<int>> clusters = euclideanClusters(points, s.cluster);
  const std::vector<int>* nearest = nullptr;
  float nearest_depth = std::numeric_limits<float>::infinity();
  for (const auto& c : clusters) {
    std::vector<float> z;
    z.reserve(c.size());
    for (int k : c) z.push_back(points[static_cast<std::size_t>(k)].z());
    const float d = percentile(z, 50.f);
    if (d < nearest_depth) {
      nearest_depth = d;
      nearest = &c;
    }
  }
  std::vector<std::uint32_t> out;
  if (!nearest) return out;
  for (int k : *nearest) out.push_back(index[static_cast<std::size_t>(k)]);
  std::sort(out.begin(), out.end());
  return out;
}

void validate(const CalibrationParams& p) {
  if (!(p.low_percentile >= 0.f && p.low_percentile < p.high_percentile && p.high_percentile <= 100.f)) {
    throw std::invalid_argument("the percentiles must satisfy 0 <= low < high <= 100");
  }
  if (!(p.hue_margin >= 0.f && p.hue_margin < 180.f)) throw std::invalid_argument("the hue margin must be in [0, 180)");
  if (!(p.saturation_margin >= 0.f && p.saturation_margin <= 1.f && p.value_margin >= 0.f && p.value_margin <= 1.f)) {
    throw std::invalid_argument("the saturation and value margins must be in [0, 1]");
  }
  if (!(p.grey_saturation >= 0.f && p.grey_saturation < 1.f)) {
    throw std::invalid_argument("grey_saturation must be in [0, 1)");
  }
  if (p.min_points < 1) throw std::invalid_argument("min_points must be >= 1");
  if (!(p.hue_window > 0.f && p.hue_window <= 180.f)) throw std::invalid_argument("the hue window must be in (0, 180]");
  if (!(p.min_share >= 0.f && p.min_share <= 1.f)) throw std::invalid_argument("min_share must be in [0, 1]");
}

float percentile(std::vector<float> values, float p) {
  if (values.empty()) return std::numeric_limits<float>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double pos = std::min(100.0, std::max(0.0, static_cast<double>(p))) / 100.0 * (values.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(values.size() - 1, lo + 1);
  const double t = pos - static_cast<double>(lo);
  return static_cast<float>((1.0 - t) * values[lo] + t * values[hi]);
}

HsvFit fitHsvRange(const std::vector<Hsv>& colours, const CalibrationParams& params) {
  validate(params);
  if (colours.size() < params.min_points) {
    throw std::invalid_argument("only " + std::to_string(colours.size()) + " points selected (at least " +
                                std::to_string(params.min_points) + " needed): is the cloth in the selection?");
  }
  HsvFit fit;
  fit.points = colours.size();
  // the colours with a hue: grey ones (the tool's shaft, a white wall, highlights) left out
  std::vector<const Hsv*> saturated;
  for (const Hsv& c : colours)
    if (c.s >= params.grey_saturation) saturated.push_back(&c);
  fit.hue_points = saturated.size();
  if (saturated.size() < params.min_points) {
    throw std::invalid_argument("only " + std::to_string(saturated.size()) + " of the " +
                                std::to_string(colours.size()) +
                                " selected points are saturated enough to have a hue (at least " +
                                std::to_string(params.min_points) + " needed): a grey, white or black cloth?");
  }
  // the commonest hue: the peak of a 5-degree histogram smoothed over +-15 degrees, refined by the circular mean
  // of the hues within hue_window of it
  constexpr int kBins = 72;
  std::vector<double> hist(kBins, 0.0), smooth(kBins, 0.0);
  for (const Hsv* c : saturated) hist[static_cast<int>(wrap360(c->h) / 5.f) % kBins] += 1.0;
  for (int b = 0; b < kBins; ++b)
    for (int k = -3; k <= 3; ++k) smooth[b] += hist[(b + k + kBins) % kBins];
  const int peak = static_cast<int>(std::max_element(smooth.begin(), smooth.end()) - smooth.begin());
  float centre = 5.f * static_cast<float>(peak) + 2.5f;
  for (int pass = 0; pass < 2; ++pass) {
    double sx = 0, sy = 0;
    for (const Hsv* c : saturated) {
      if (std::abs(wrap180(c->h - centre)) > params.hue_window) continue;
      sx += std::cos(c->h / kDegPerRad);
      sy += std::sin(c->h / kDegPerRad);
    }
    if (sx != 0 || sy != 0) centre = wrap360(static_cast<float>(std::atan2(sy, sx)) * kDegPerRad);
  }
  fit.hue_centre = centre;
  std::vector<float> s, v, about;  // about: the hue's angle about the centre, in [-180, 180)
  for (const Hsv* c : saturated) {
    const float a = wrap180(c->h - centre);
    if (std::abs(a) > params.hue_window) continue;
    about.push_back(a);
    s.push_back(c->s);
    v.push_back(c->v);
  }
  fit.cloth_points = about.size();
  const double share = static_cast<double>(about.size()) / static_cast<double>(saturated.size());
  if (about.size() < params.min_points || share < params.min_share) {
    char buf[240];
    std::snprintf(buf, sizeof(buf),
                  "the selected points are not mostly one colour: %zu of the %zu with a hue (%.0f%%) are within %.0f "
                  "deg of the commonest (%.0f deg); select the cloth alone",
                  about.size(), saturated.size(), 100.0 * share, static_cast<double>(params.hue_window),
                  static_cast<double>(centre));
    throw std::invalid_argument(buf);
  }
  fit.s_low = percentile(s, params.low_percentile);
  fit.s_high = percentile(s, params.high_percentile);
  fit.v_low = percentile(v, params.low_percentile);
  fit.v_high = percentile(v, params.high_percentile);
  fit.range.s_min = clamp01(fit.s_low - params.saturation_margin);
  fit.range.s_max = clamp01(fit.s_high + params.saturation_margin);
  fit.range.v_min = clamp01(fit.v_low - params.value_margin);
  fit.range.v_max = clamp01(fit.v_high + params.value_margin);
  const float lo = percentile(about, params.low_percentile), hi = percentile(about, params.high_percentile);
  fit.hue_spread = hi - lo;
  const float lo_m = lo - params.hue_margin, hi_m = hi + params.hue_margin;
  if (hi_m - lo_m >= 360.f) {
    fit.range.h_min = 0.f;
    fit.range.h_max = 360.f;
  } else {
    fit.range.h_min = wrap360(centre + lo_m);
    fit.range.h_max = wrap360(centre + hi_m);
  }
  return fit;
}

std::size_t countPassing(const std::vector<Hsv>& colours, const HsvRange& range) {
  std::size_t n = 0;
  for (const Hsv& c : colours) n += hsvInRange(c, range) ? 1 : 0;
  return n;
}

std::string calibratedYaml(const std::string& base, const HsvRange& range, const std::string& header) {
  const std::vector<std::pair<std::string, float>> values = {{"h_min", range.h_min}, {"h_max", range.h_max},
                                                             {"s_min", range.s_min}, {"s_max", range.s_max},
                                                             {"v_min", range.v_min}, {"v_max", range.v_max}};
  auto format = [](float v) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.3f", static_cast<double>(v));
    return std::string(buf);
  };
  std::ostringstream out;
  std::istringstream h(header);
  std::string line;
  while (std::getline(h, line)) out << "# " << line << '\n';
  std::map<std::string, int> seen;
  std::istringstream in(base);
  while (std::getline(in, line)) {
    const std::string t = trim(line);
    const size_t colon = t.find(':');
    bool replaced = false;
    if (!t.empty() && t[0] != '#' && colon != std::string::npos && line.find_first_not_of(" \t") == 0) {
      const std::string key = trim(t.substr(0, colon));
      for (const auto& kv : values) {
        if (kv.first != key) continue;
        if (seen[key]++) throw std::invalid_argument("the base parameter file sets " + key + " twice");
        out << key << ": " << format(kv.second) << '\n';
        replaced = true;
      }
    }
    if (!replaced) out << line << '\n';
  }
  for (const auto& kv : values) {
    if (!seen.count(kv.first)) out << kv.first << ": " << format(kv.second) << '\n';
  }
  return out.str();
}

void writeFileAtomically(const std::string& path, const std::string& text) {
  std::vector<char> name(path.begin(), path.end());
  const std::string suffix = ".tmp.XXXXXX";
  name.insert(name.end(), suffix.begin(), suffix.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  const std::string tmp = name.data();
  const char* p = text.data();
  std::size_t left = text.size();
  bool ok = true;
  std::string why;
  while (ok && left > 0) {
    const ssize_t w = ::write(fd, p, left);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      ok = false;
      why = std::strerror(errno);
      break;
    }
    p += w;
    left -= static_cast<std::size_t>(w);
  }
  if (ok && (::fchmod(fd, 0644) != 0 || ::fsync(fd) != 0)) {
    ok = false;
    why = std::strerror(errno);
  }
  if (::close(fd) != 0 && ok) {
    ok = false;
    why = std::strerror(errno);
  }
  if (ok && std::rename(tmp.c_str(), path.c_str()) != 0) {
    ok = false;
    why = std::strerror(errno);
  }
  if (!ok) {
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot write " + path + ": " + why);
  }
}

}  // namespace tbnpb_perception
