#include "tbnpb_musashi/lcm_codec.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <set>

namespace tbnpb_musashi {

namespace {

// LCM's wire integers (big-endian), read without going past the end.
class Reader {
 public:
  Reader(const void* data, size_t size) : p_(static_cast<const uint8_t*>(data)), size_(size) {}
  size_t left() const { return size_ - pos_; }
  bool skip(uint64_t n) {
    if (n > left()) return false;
    pos_ += static_cast<size_t>(n);
    return true;
  }
  bool int32(int32_t& v) {
    uint64_t u;
    if (!read(4, u)) return false;
    v = static_cast<int32_t>(static_cast<uint32_t>(u));
    return true;
  }
  bool int64(int64_t& v) {
    uint64_t u;
    if (!read(8, u)) return false;
    v = static_cast<int64_t>(u);
    return true;
  }

 private:
  bool read(size_t n, uint64_t& v) {
    if (n > left()) return false;
    v = 0;
    for (size_t k = 0; k < n; ++k) v = (v << 8) | p_[pos_ + k];
    pos_ += n;
    return true;
  }
  const uint8_t* p_;
  size_t size_, pos_ = 0;
};

// A count read from the bytes, and whether `per_item` bytes of each of them fit in what is left.
bool readCount(Reader& r, uint64_t per_item, const char* what, int32_t& n, std::string& why) {
  if (!r.int32(n)) {
    why = std::string("truncated before the count of ") + what;
    return false;
  }
  if (n < 0 || static_cast<uint64_t>(n) * per_item > r.left()) {
    why = "a count of " + std::to_string(n) + " " + what + " does not fit the " + std::to_string(r.left()) +
          " bytes left";
    return false;
  }
  return true;
}

// n strings: each an int32 length (with its NUL, so >= 1) and the bytes.
bool skipStrings(Reader& r, int32_t n, const char* what, std::string& why) {
  for (int32_t k = 0; k < n; ++k) {
    int32_t len;
    if (!r.int32(len) || len < 1 || !r.skip(static_cast<uint64_t>(len))) {
      why = std::string("the ") + what + " " + std::to_string(k) + " has a bad length or is truncated";
      return false;
    }
  }
  return true;
}

bool fingerprint(Reader& r, int64_t expected, const char* type, std::string& why) {
  int64_t hash;
  if (!r.int64(hash) || hash != expected) {
    why = std::string("not a ") + type + " (fingerprint)";
    return false;
  }
  return true;
}

// The generated decode once the counts are known to fit; a whole message, nothing left over.
template <class T>
bool decodeChecked(const void* data, size_t size, T& out, std::string& why) {
  int used;
  try {
    used = out.decode(data, 0, static_cast<int>(size));
  } catch (const std::exception& e) {  // not expected after the checks; never let bytes crash a node
    why = std::string("undecodable: ") + e.what();
    return false;
  }
  if (used < 0) {
    why = "undecodable";
    return false;
  }
  if (static_cast<size_t>(used) != size) {
    why = std::to_string(size - static_cast<size_t>(used)) + " bytes after the message";
    return false;
  }
  return true;
}

bool allFinite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

}  // namespace

bool decodeMuscleState(const void* data, size_t size, tbnpb_lcm::muscle_state_t& out, std::string& why) {
  if (size > static_cast<size_t>(INT32_MAX)) {
    why = "too large";
    return false;
  }
  Reader r(data, size);
  int32_t n, n_joints;
  if (!fingerprint(r, tbnpb_lcm::muscle_state_t::getHash(), "muscle_state_t", why)) return false;
  if (!r.skip(8)) {
    why = "truncated in utime";
    return false;
  }
  // lengths[n] and tensions[n]: 16 bytes a muscle
  if (!readCount(r, 16, "muscles", n, why) || !r.skip(16 * static_cast<uint64_t>(n))) return false;
  // each joint: at least a 4-byte length and its NUL, and an 8-byte angle
  if (!readCount(r, 13, "joints", n_joints, why) || !skipStrings(r, n_joints, "joint name", why)) return false;
  if (!r.skip(8 * static_cast<uint64_t>(n_joints))) {
    why = "truncated in joint_angles";
    return false;
  }
  return decodeChecked(data, size, out, why);
}

bool decodeMuscleCommand(const void* data, size_t size, tbnpb_lcm::muscle_command_t& out, std::string& why) {
  if (size > static_cast<size_t>(INT32_MAX)) {
    why = "too large";
    return false;
  }
  Reader r(data, size);
  int32_t n;
  if (!fingerprint(r, tbnpb_lcm::muscle_command_t::getHash(), "muscle_command_t", why)) return false;
  if (!r.skip(8)) {
    why = "truncated in utime";
    return false;
  }
  // each muscle: a name (4-byte length and its NUL at least) and an 8-byte length
  if (!readCount(r, 13, "muscles", n, why) || !skipStrings(r, n, "muscle name", why)) return false;
  if (!r.skip(8 * static_cast<uint64_t>(n))) {
    why = "truncated in lengths";
    return false;
  }
  return decodeChecked(data, size, out, why);
}

bool checkMuscleState(const tbnpb_lcm::muscle_state_t& s, const StateExpectation& e, std::string& why) {
  // decode() sized the arrays from the counts; a message built in memory may not have
  const size_t n = static_cast<size_t>(std::max(0, s.n)), nj = static_cast<size_t>(std::max(0, s.n_joints));
  if (s.n < 0 || s.lengths.size() != n || s.tensions.size() != n) {
    why = "n = " + std::to_string(s.n) + " disagrees with its arrays";
    return false;
  }
  if (s.n_joints < 0 || s.joint_names.size() != nj || s.joint_angles.size() != nj) {
    why = "n_joints = " + std::to_string(s.n_joints) + " disagrees with its arrays";
    return false;
  }
  if (e.muscles > 0 && n != e.muscles) {
    why = "n = " + std::to_string(n) + " muscles, the model has " + std::to_string(e.muscles);
    return false;
  }
  if (n == 0) {
    why = "no muscle";
    return false;
  }
  if (!e.joints.empty()) {
    if (nj != e.joints.size()) {
      why =
          "n_joints = " + std::to_string(nj) + ", the model has " + std::to_string(e.joints.size()) + " movable joints";
      return false;
    }
    std::set<std::string> seen;
    for (const std::string& j : s.joint_names) {
      if (std::find(e.joints.begin(), e.joints.end(), j) == e.joints.end()) {
        why = "unknown joint '" + j + "'";
        return false;
      }
      if (!seen.insert(j).second) {
        why = "joint '" + j + "' twice";
        return false;
      }
    }
  } else if (nj == 0) {
    why = "no joint";
    return false;
  }
  if (!allFinite(s.lengths) || !allFinite(s.tensions)) {
    why = "NaN or Inf in the muscle lengths or tensions";
    return false;
  }
  if (!allFinite(s.joint_angles)) {
    why = "NaN or Inf in the joint angles";
    return false;
  }
  return true;
}

std::vector<double> clampToLimits(const std::vector<double>& q, const std::vector<JointRange>& limits) {
  std::vector<double> c(q);
  for (size_t j = 0; j < c.size() && j < limits.size(); ++j) c[j] = std::clamp(c[j], limits[j].lower, limits[j].upper);
  return c;
}

bool LinearTrajectory::make(const std::vector<std::string>& joints, const std::vector<JointRange>& limits,
                            double start_time, const std::vector<double>& start, const std::vector<std::string>& names,
                            const std::vector<double>& times, const std::vector<std::vector<double>>& positions,
                            LinearTrajectory& out, std::string& why) {
  if (joints.size() != limits.size() || joints.size() != start.size()) {
    why = "internal: " + std::to_string(joints.size()) + " joints, " + std::to_string(limits.size()) + " limits, " +
          std::to_string(start.size()) + " start angles";
    return false;
  }
  if (!std::isfinite(start_time) || !allFinite(start)) {
    why = "the start time or posture is not finite";
    return false;
  }
  if (names.empty()) {
    why = "no joint names";
    return false;
  }
  std::vector<size_t> index;  // names[k] is joints[index[k]]
  for (const std::string& name : names) {
    const auto it = std::find(joints.begin(), joints.end(), name);
    if (it == joints.end()) {
      why = "unknown joint '" + name + "' (commanded:";
      for (const std::string& j : joints) why += " " + j;
      why += ")";
      return false;
    }
    const size_t j = static_cast<size_t>(it - joints.begin());
    if (std::find(index.begin(), index.end(), j) != index.end()) {
      why = "joint '" + name + "' named twice";
      return false;
    }
    index.push_back(j);
  }
  if (positions.empty()) {
    why = "no points";
    return false;
  }
  if (times.size() != positions.size()) {
    why = "internal: " + std::to_string(times.size()) + " times for " + std::to_string(positions.size()) + " points";
    return false;
  }
  LinearTrajectory t;
  t.times_.push_back(start_time);
  t.postures_.push_back(clampToLimits(start, limits));
  double last = 0;
  for (size_t p = 0; p < positions.size(); ++p) {
    const std::string at = "point " + std::to_string(p);
    if (positions[p].size() != names.size()) {
      why = at + " has " + std::to_string(positions[p].size()) + " positions for " + std::to_string(names.size()) +
            " joints";
      return false;
    }
    if (!std::isfinite(times[p]) || times[p] < 0 || (p > 0 && !(times[p] > last))) {
      why = at + ": time_from_start " + std::to_string(times[p]) + " s is not after the previous point's";
      return false;
    }
    last = times[p];
    std::vector<double> q = t.postures_.back();
    for (size_t k = 0; k < names.size(); ++k) {
      const double v = positions[p][k];
      const JointRange& r = limits[index[k]];
      if (!std::isfinite(v)) {
        why = at + ": " + names[k] + " is NaN or Inf";
        return false;
      }
      if (v < r.lower || v > r.upper) {
        why = at + ": " + names[k] + " = " + std::to_string(v) + " rad is outside its limits [" +
              std::to_string(r.lower) + ", " + std::to_string(r.upper) + "]";
        return false;
      }
      q[index[k]] = v;
    }
    if (times[p] == 0) {  // at the start: a jump, the point replaces the start posture
      t.postures_.back() = q;
    } else {
      t.times_.push_back(start_time + times[p]);
      t.postures_.push_back(q);
    }
  }
  out = std::move(t);
  return true;
}

std::vector<double> LinearTrajectory::at(double t) const {
  if (times_.empty()) return {};
  if (t <= times_.front()) return postures_.front();
  if (t >= times_.back()) return postures_.back();
  const size_t k = static_cast<size_t>(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin());
  // times_[k - 1] <= t < times_[k]
  const double s = (t - times_[k - 1]) / (times_[k] - times_[k - 1]);
  std::vector<double> q(postures_[k]);
  for (size_t j = 0; j < q.size(); ++j) q[j] = postures_[k - 1][j] + s * (postures_[k][j] - postures_[k - 1][j]);
  return q;
}

}  // namespace tbnpb_musashi
