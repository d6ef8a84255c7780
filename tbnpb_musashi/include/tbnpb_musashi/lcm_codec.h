// The MusashiLarm's LCM low level without ROS: decoding its messages from raw bytes without
// trusting the counts in them, checking a state against the model, and the joint trajectory that
// musashi_bridge samples into muscle-length commands. Unit-tested without a master
// (test/musashi_lcm_test.cpp).
#pragma once

#include <tbnpb_lcm/muscle_command_t.hpp>
#include <tbnpb_lcm/muscle_state_t.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace tbnpb_musashi {

// Decode an LCM message's bytes (fingerprint first, as LCM delivers them). The generated decode()
// sizes its arrays from the counts in the bytes before it checks that the bytes hold them: a count
// of -1 throws std::length_error, one of 2^31 - 1 allocates tens of GB. These walk the bytes and
// check every count against what is left first, so any bytes give either the message or false and
// a sentence in `why` (wrong fingerprint, truncated, a count that does not fit, trailing bytes);
// `out` is then unspecified. Never throws.
bool decodeMuscleState(const void* data, size_t size, tbnpb_lcm::muscle_state_t& out, std::string& why);
bool decodeMuscleCommand(const void* data, size_t size, tbnpb_lcm::muscle_command_t& out, std::string& why);

// What a decoded state must agree with.
struct StateExpectation {
  size_t muscles = 0;               // the model's muscle count; 0 while unknown (not checked)
  std::vector<std::string> joints;  // the model's movable joints: the state names each once; empty = not checked
};

// false and a sentence for a state whose muscle count differs from the model's, whose joints are
// not the model's movable joints each once, or with a NaN or Inf anywhere.
bool checkMuscleState(const tbnpb_lcm::muscle_state_t& state, const StateExpectation& expected, std::string& why);

// Joint limits [rad].
struct JointRange {
  double lower = 0, upper = 0;
};

// A path of the commanded joints over absolute time [s], linear between its points: from the
// posture commanded when it was received, through the trajectory's points. Before its start it
// holds the start posture, after its end the last point.
class LinearTrajectory {
 public:
  LinearTrajectory() = default;  // empty

  // joints/limits: the commanded joints and their ranges (same size); start: their posture at
  // start_time (clamped into the limits, since a measured posture may lie just beyond them).
  // names/times/positions: the trajectory message's joint names (a non-empty subset of `joints`,
  // each once; the others keep their start angle), each point's time from start_time [s] (>= 0,
  // strictly increasing; a first point at 0 replaces the start posture: a jump) and positions
  // (one per name, finite, within the limits). false and a sentence in `why` otherwise, `out`
  // untouched.
  static bool make(const std::vector<std::string>& joints, const std::vector<JointRange>& limits, double start_time,
                   const std::vector<double>& start, const std::vector<std::string>& names,
                   const std::vector<double>& times, const std::vector<std::vector<double>>& positions,
                   LinearTrajectory& out, std::string& why);

  bool empty() const { return times_.empty(); }
  double startTime() const { return times_.front(); }
  double endTime() const { return times_.back(); }
  // The posture at absolute time t (indexed like `joints`); an empty trajectory has none.
  std::vector<double> at(double t) const;
  const std::vector<double>& finalPosture() const { return postures_.back(); }

 private:
  std::vector<double> times_;                  // absolute [s], strictly increasing
  std::vector<std::vector<double>> postures_;  // one per time
};

// Every angle of q clamped into its range (sizes must agree).
std::vector<double> clampToLimits(const std::vector<double>& q, const std::vector<JointRange>& limits);

}  // namespace tbnpb_musashi
