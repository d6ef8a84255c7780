#include "tbnpb_learning/replay.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace tbnpb {
namespace {

constexpr int64_t kNsPerS = 1000000000;

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double mean(const std::vector<double>& v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  double s = 0;
  for (double e : v) s += e;
  return s / static_cast<double>(v.size());
}

std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

// JSON has no NaN: null.
std::string jsonNumber(double v) { return std::isfinite(v) ? number(v) : "null"; }

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

// The value of a YAML line without its comment (a # after a blank, outside quotes).
std::string stripComment(const std::string& s) {
  char quote = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '#' && (i == 0 || s[i - 1] == ' ' || s[i - 1] == '\t')) {
      return s.substr(0, i);
    }
  }
  return s;
}

}  // namespace

double rosSeconds(int64_t ns) {
  // ros::Time / ros::Duration keep (sec, nsec) with 0 <= nsec < 1e9 and give sec + 1e-9 * nsec
  int64_t sec = ns / kNsPerS, nsec = ns % kNsPerS;
  if (nsec < 0) {
    nsec += kNsPerS;
    --sec;
  }
  return static_cast<double>(sec) + 1e-9 * static_cast<double>(nsec);
}

std::string formatStamp(int64_t ns) {
  char buf[48];
  const char* sign = ns < 0 ? "-" : "";
  const uint64_t a = ns < 0 ? static_cast<uint64_t>(-(ns + 1)) + 1 : static_cast<uint64_t>(ns);
  std::snprintf(buf, sizeof(buf), "%s%llu.%09llu", sign, static_cast<unsigned long long>(a / kNsPerS),
                static_cast<unsigned long long>(a % kNsPerS));
  return buf;
}

std::string ReplayOptions::validate() const {
  if (!(std::isfinite(pairing_tolerance) && pairing_tolerance > 0)) return "pairing_tolerance must be > 0";
  if (!(std::isfinite(max_tip_age) && max_tip_age > 0)) return "max_tip_age must be > 0";
  if (!(std::isfinite(estimate_rate) && estimate_rate > 0)) return "estimate_rate must be > 0";
  if (!(std::isfinite(pair_at_rest_window) && pair_at_rest_window >= 0)) return "pair_at_rest_window must be >= 0";
  if (!(std::isfinite(pair_at_rest_tolerance) && pair_at_rest_tolerance > 0))
    return "pair_at_rest_tolerance must be > 0";
  return "";
}

namespace {
const ReplayOptions& checked(const ReplayOptions& o) {
  const std::string why = o.validate();
  if (!why.empty()) throw std::invalid_argument(why);
  return o;
}
}  // namespace

Replay::Replay(const TbnpbModel& model, const VectorD& p0, const UpdaterConfig& config, const ReplayOptions& options)
    : model_(model),
      options_(checked(options)),
      updater_(model, p0, config),
      pairing_(options.source, options.pairing_tolerance, options.max_tip_age) {
  if (model_.joint_names.empty()) {
    throw std::invalid_argument("the model has no joint names: give joint_names (or train with --joint-names)");
  }
  if (static_cast<int>(model_.joint_names.size()) != model_.dimU()) {
    throw std::invalid_argument(std::to_string(model_.joint_names.size()) + " joint names for a model of dim(u) " +
                                std::to_string(model_.dimU()));
  }
  for (const std::string& name : options_.continuous_joints) {
    if (std::find(model_.joint_names.begin(), model_.joint_names.end(), name) == model_.joint_names.end()) {
      throw std::invalid_argument("continuous joint " + name + " is not one of the model's joints");
    }
  }
  if (!options_.continuous_joints.empty()) {
    wrap_ = JointWrap::fromNames(model_.joint_names, options_.continuous_joints, model_.normalization().input_mean);
  }
  pairing_.setRestWindow(options_.pair_at_rest_window, options_.pair_at_rest_tolerance, wrap_);
  // the node: the updater made with the configuration, then the configuration set again by the
  // dynamic_reconfigure server's first callback
  updater_.setConfig(config);
}

bool Replay::commandFromNames(const std::vector<std::string>& names, const std::vector<double>& positions, VectorD& u,
                              std::string& why, int& kind) const {
  kind = 0;
  if (names.size() != positions.size()) {
    why = std::to_string(names.size()) + " names for " + std::to_string(positions.size()) + " positions";
    kind = 2;
  }
  const auto& want = model_.joint_names;
  u.resize(static_cast<Eigen::Index>(want.size()));
  for (size_t j = 0; kind == 0 && j < want.size(); ++j) {
    const auto it = std::find(names.begin(), names.end(), want[j]);
    if (it == names.end()) {
      why = "no joint " + want[j];
      kind = 1;
    } else {
      u[static_cast<Eigen::Index>(j)] = positions[static_cast<size_t>(it - names.begin())];
    }
  }
  if (kind == 0 && !u.allFinite()) {
    why = "NaN or Inf in the joint positions";
    kind = 2;
  }
  return kind == 0;
}

void Replay::jointState(int64_t stamp, int64_t received, const std::vector<std::string>& names,
                        const std::vector<double>& positions) {
  if (options_.source != CommandSource::kJointStates) return;
  VectorD u;
  std::string why;
  int kind = 0;
  if (!commandFromNames(names, positions, u, why, kind)) {
    const auto& ours = model_.joint_names;
    if (kind != 1 || std::find_first_of(names.begin(), names.end(), ours.begin(), ours.end()) != names.end()) {
      ++commands_refused_;
      last_command_refusal_ = why;
    } else {
      ++commands_foreign_;  // grippers, head: not the arm's
    }
    return;
  }
  const int64_t t = stamp == 0 ? received : stamp;
  commandVector(t, wrap_.wrap(u), t);
}

void Replay::command(int64_t stamp, int64_t received, const std::vector<std::string>& names,
                     const std::vector<double>* last_positions, int64_t last_time_from_start) {
  if (options_.source != CommandSource::kCommand) return;
  if (!last_positions) {
    ++commands_refused_;
    last_command_refusal_ = "a trajectory without points";
    return;
  }
  VectorD u;
  std::string why;
  int kind = 0;
  if (!commandFromNames(names, *last_positions, u, why, kind)) {
    ++commands_refused_;
    last_command_refusal_ = why;
    return;
  }
  const int64_t start = stamp == 0 ? received : stamp;
  const int64_t now = options_.lock_step && stamp != 0 ? start : received;
  commandVector(start + last_time_from_start, u, now);
}

void Replay::commandVector(int64_t stamp, const VectorD& u, int64_t now) {
  pairing_.addCommand(rosSeconds(stamp), u);
  ++commands_used_;
  const double period = 1.0 / options_.estimate_rate;
  if (now >= last_estimate_ && rosSeconds(now - last_estimate_) < period && last_estimate_ != 0) return;
  last_estimate_ = now;
  ReplayEstimate e;
  e.stamp = stamp;
  e.p = updater_.p();
  e.x = updater_.model().estimate(u, updater_.p(), nullptr, nullptr);
  estimates_.push_back(std::move(e));
}

void Replay::tip(int64_t stamp, int64_t received, double x, double y, double z, const ToModelFrame& to_model_frame) {
  ReplayTip t;
  t.received = received;
  t.stamp = stamp == 0 ? received : stamp;
  auto refuse = [&](const char* reason, const std::string& why) {
    t.refusal = reason;
    t.why = why;
    t.p = updater_.p();
    t.update_count = updater_.updateCount();
    t.buffered = updater_.buffered();
    t.samples_collected = samples_collected_;
    tips_.push_back(std::move(t));
  };
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) return refuse("nan", "the tip contains NaN or Inf");
  const TipPairing::Result paired = pairing_.pair(rosSeconds(t.stamp), rosSeconds(received));
  switch (paired.refusal) {
    case TipPairing::Refusal::kNone:
      break;
    case TipPairing::Refusal::kNotNewer:
      return refuse("not_newer", paired.why);
    case TipPairing::Refusal::kStale:
      return refuse("stale", paired.why);
    case TipPairing::Refusal::kUnpaired:
      return refuse("unpaired", paired.why);
    case TipPairing::Refusal::kMoving:
      return refuse("moving", paired.why);
  }
  VectorD m(3);
  m << x, y, z;
  if (to_model_frame) {
    std::string why;
    if (!to_model_frame(m, why)) return refuse("tf", why);
    if (m.size() != 3 || !m.allFinite()) return refuse("tf", "the tip contains NaN or Inf");
  }
  pairing_.accept(rosSeconds(t.stamp));
  t.u = paired.u;
  t.measured = m;
  t.estimate = updater_.model().estimate(paired.u, updater_.p());
  const GraspingStateUpdater::Outcome out = updater_.offer(paired.u, m);
  if (out.collected) ++samples_collected_;
  t.collected = out.collected;
  t.updated = out.updated;
  t.change_detected = out.change_detected;
  t.p = updater_.p();
  t.update_count = updater_.updateCount();
  t.buffered = updater_.buffered();
  t.samples_collected = samples_collected_;
  t.mean_residual = updater_.meanResidual();
  tips_.push_back(std::move(t));
}

ReplayFigures Replay::figures(int after_n) const {
  if (after_n < 0) throw std::invalid_argument("the number of samples to judge after must be >= 0");
  ReplayFigures f;
  f.after_n = after_n;
  std::vector<double> all, after;
  for (const ReplayTip& t : tips_) {
    ++f.tips;
    if (!t.paired()) {
      ++f.refused[t.refusal];
      continue;
    }
    ++f.paired;
    const double e = t.error();
    all.push_back(e);
    // collected before this tip
    if (t.samples_collected - (t.collected ? 1 : 0) >= after_n) after.push_back(e);
  }
  f.collected = samples_collected_;
  f.updates = updater_.updateCount();
  f.grasp_changes = updater_.changesDetected();
  f.estimates = static_cast<int>(estimates_.size());
  f.commands = commands_used_;
  f.commands_refused = commands_refused_;
  f.commands_foreign = commands_foreign_;
  f.paired_after = static_cast<int>(after.size());
  f.mean_error = mean(all);
  f.median_error = median(all);
  f.mean_error_after = mean(after);
  f.median_error_after = median(after);
  return f;
}

std::string replayTrajectoryCsv(const Replay& replay) {
  const int dim_p = replay.model().dimP();
  std::ostringstream s;
  s << "stamp,received";
  for (int i = 0; i < dim_p; ++i) s << ",p" << i;
  s << ",update_count,buffered_samples,samples_collected,collected,updated,grasp_change,estimate_x,estimate_y,"
       "estimate_z,measured_x,measured_y,measured_z,error\n";
  for (const ReplayTip& t : replay.tips()) {
    if (!t.paired()) continue;
    s << formatStamp(t.stamp) << ',' << formatStamp(t.received);
    for (int i = 0; i < dim_p; ++i) s << ',' << number(t.p[i]);
    s << ',' << t.update_count << ',' << t.buffered << ',' << t.samples_collected << ',' << int(t.collected) << ','
      << int(t.updated) << ',' << int(t.change_detected);
    for (int i = 0; i < 3; ++i) s << ',' << number(t.estimate[i]);
    for (int i = 0; i < 3; ++i) s << ',' << number(t.measured[i]);
    s << ',' << number(t.error()) << '\n';
  }
  return s.str();
}

std::string replayEstimatesCsv(const Replay& replay) {
  const int dim_p = replay.model().dimP();
  std::ostringstream s;
  s << "stamp,x,y,z";
  for (int i = 0; i < dim_p; ++i) s << ",p" << i;
  s << '\n';
  for (const ReplayEstimate& e : replay.estimates()) {
    s << formatStamp(e.stamp);
    for (int i = 0; i < 3; ++i) s << ',' << number(e.x[i]);
    for (int i = 0; i < dim_p; ++i) s << ',' << number(e.p[i]);
    s << '\n';
  }
  return s.str();
}

std::string replaySummaryJson(const ReplayFigures& f, const std::string& bag, const std::string& model,
                              double bag_seconds, double wall_seconds) {
  auto quoted = [](const std::string& v) {
    std::string q = "\"";
    for (char c : v) {
      if (c == '"' || c == '\\') q += '\\';
      if (static_cast<unsigned char>(c) < 0x20) continue;
      q += c;
    }
    return q + "\"";
  };
  std::ostringstream s;
  s << "{\n  \"bag\": " << quoted(bag) << ",\n  \"model\": " << quoted(model) << ",\n";
  s << "  \"tips\": " << f.tips << ",\n  \"tips_paired\": " << f.paired << ",\n  \"tips_refused\": {";
  bool first = true;
  for (const auto& r : f.refused) {
    s << (first ? "" : ", ") << quoted(r.first) << ": " << r.second;
    first = false;
  }
  s << "},\n  \"commands_used\": " << f.commands << ",\n  \"commands_refused\": " << f.commands_refused
    << ",\n  \"commands_foreign\": " << f.commands_foreign << ",\n";
  s << "  \"samples_collected\": " << f.collected << ",\n  \"updates\": " << f.updates
    << ",\n  \"grasp_changes\": " << f.grasp_changes << ",\n  \"estimates_published\": " << f.estimates << ",\n";
  s << "  \"error_mean_m\": " << jsonNumber(f.mean_error) << ",\n  \"error_median_m\": " << jsonNumber(f.median_error)
    << ",\n";
  s << "  \"after_samples\": " << f.after_n << ",\n  \"tips_paired_after\": " << f.paired_after
    << ",\n  \"error_mean_after_m\": " << jsonNumber(f.mean_error_after)
    << ",\n  \"error_median_after_m\": " << jsonNumber(f.median_error_after) << ",\n";
  const double per_minute = bag_seconds > 0 ? wall_seconds / (bag_seconds / 60.0) : 0.0;
  s << "  \"bag_duration_s\": " << jsonNumber(bag_seconds) << ",\n  \"wall_time_s\": " << jsonNumber(wall_seconds)
    << ",\n  \"wall_time_per_recorded_minute_s\": " << jsonNumber(per_minute) << "\n}\n";
  return s.str();
}

std::map<std::string, std::string> parseFlatYaml(const std::string& text, const std::string& where) {
  std::map<std::string, std::string> out;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const std::string at = where + ":" + std::to_string(n) + ": ";
    const std::string content = trim(stripComment(line));
    if (content.empty() || content == "---") continue;
    if (line[0] == ' ' || line[0] == '\t' || content[0] == '-') {
      throw std::invalid_argument(at + "only flat 'name: value' lines are read (no nesting, no block lists)");
    }
    const size_t colon = content.find(':');
    if (colon == std::string::npos) throw std::invalid_argument(at + "no 'name: value' in '" + content + "'");
    const std::string key = trim(content.substr(0, colon));
    std::string value = trim(content.substr(colon + 1));
    if (key.empty()) throw std::invalid_argument(at + "an empty name");
    if (value.empty()) throw std::invalid_argument(at + "'" + key + "' has no value (nested maps are not read)");
    if (value.size() >= 2 && (value[0] == '"' || value[0] == '\'')) {
      if (value.back() != value[0]) throw std::invalid_argument(at + "an unterminated quote in '" + value + "'");
      value = value.substr(1, value.size() - 2);
    } else if (value[0] == '{') {
      throw std::invalid_argument(at + "'" + key + "': flow maps are not read");
    } else if (value[0] == '[' && value.back() != ']') {
      throw std::invalid_argument(at + "'" + key + "': a list must close on its line");
    }
    if (!out.emplace(key, value).second) throw std::invalid_argument(at + "'" + key + "' given twice");
  }
  return out;
}

std::map<std::string, std::string> readFlatYaml(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::invalid_argument("cannot read " + path + ": " + std::strerror(errno));
  std::ostringstream s;
  s << f.rdbuf();
  return parseFlatYaml(s.str(), path);
}

void writeFileAtomically(const std::string& path, const std::string& text) {
  std::string tmp = path + ".tmp.XXXXXX";
  std::vector<char> name(tmp.begin(), tmp.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  tmp = name.data();
  const char* p = text.data();
  size_t left = text.size();
  while (left > 0) {
    const ssize_t w = ::write(fd, p, left);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      const std::string why = std::strerror(errno);
      ::close(fd);
      ::unlink(tmp.c_str());
      throw std::runtime_error("cannot write " + path + ": " + why);
    }
    p += w;
    left -= static_cast<size_t>(w);
  }
  // mkstemp makes it 0600: a file others may read, as an ofstream would make it
  bool ok = ::fchmod(fd, 0644) == 0 && ::fsync(fd) == 0;
  const std::string why = ok ? "" : std::strerror(errno);
  if (::close(fd) != 0 && ok) ok = false;
  if (!ok) {
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot write " + path + ": " + (why.empty() ? std::string(std::strerror(errno)) : why));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot rename " + tmp + " to " + path + ": " + why);
  }
}

}  // namespace tbnpb
