// The learning node's state file (`~state_path`): the grasping state p kept across restarts
// (no ROS).
//
//   # tbnpb learning node state (written atomically; read at start-up)
//   model_path: /home/me/sim.tbnpb
//   p: [0.125, -0.5]
//
// Written through a temporary file and a rename, so a reader never sees half a file. A file that
// is not one (a p line missing, cut short or repeated, an entry that is not a number, NaN or Inf,
// a p of another size than the model's) is refused with the reason and never half-used.
#pragma once

#include <string>

#include "tbnpb_core/types.h"

namespace tbnpb {

struct GraspingStateRecord {
  std::string model_path;  // the model p was estimated with (informative; empty if not recorded)
  VectorD p;
};

class StateFile {
 public:
  enum class Status { kLoaded, kAbsent, kRefused };
  struct Loaded {
    Status status = Status::kAbsent;
    GraspingStateRecord record;  // when kLoaded
    std::string why;             // when kRefused (or kAbsent: the path that does not exist)
  };

  explicit StateFile(std::string path) : path_(std::move(path)) {}
  const std::string& path() const { return path_; }

  // The file's text for `record`; throws std::invalid_argument for a p with NaN or Inf (or
  // empty), or a model path spanning lines.
  static std::string serialize(const GraspingStateRecord& record);
  // Parses a file's text; throws std::invalid_argument with the reason. dim_p >= 0 also
  // refuses a p of another size.
  static GraspingStateRecord parse(const std::string& text, int dim_p = -1);

  // Writes atomically; throws std::invalid_argument (see serialize) or std::runtime_error (I/O).
  void save(const GraspingStateRecord& record) const;
  // Reads the file: kAbsent when there is none, kRefused with why when it is not a valid state
  // for a p of dim_p values (any size when dim_p < 0).
  Loaded load(int dim_p = -1) const;

 private:
  std::string path_;
};

}  // namespace tbnpb
