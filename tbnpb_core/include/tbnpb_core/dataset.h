// Datasets of (u, x_tool) samples grouped by grasping-state label, and their CSV form:
// a header "grasp,u0,...,u{n-1},x,y,z" then one sample per line, SI units (rad, m).
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "tbnpb_core/types.h"

namespace tbnpb {

struct Dataset {
  std::vector<std::string> labels;       // distinct grasp labels in order of first appearance
  std::vector<int> state;                // per sample: index into labels
  MatrixD U;                             // dim_u x N commands [rad]
  MatrixD X;                             // 3 x N tips [m]
  std::vector<std::string> joint_names;  // optional, dim_u names
  std::string frame_id;                  // optional, frame of the tips

  int size() const { return static_cast<int>(U.cols()); }
  int dimU() const { return static_cast<int>(U.rows()); }
  // Appends one sample; throws std::invalid_argument on wrong size or non-finite values.
  void add(const std::string& label, const Eigen::Ref<const VectorD>& u, const Eigen::Ref<const VectorD>& x);
  // Appends every sample of another dataset (same dim_u).
  void append(const Dataset& other);
  // Number of samples per label.
  std::vector<int> counts() const;
};

// Thrown when a file cannot be read as a dataset; what() lists the bad lines.
class DatasetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Collects what is wrong with the entries of a file (rows, messages) and raises one
// DatasetError listing the first 20 with where they are, and how many more there were.
class BadEntries {
 public:
  explicit BadEntries(std::string noun) : noun_(std::move(noun)) {}
  void add(const std::string& where, const std::string& why);
  // Throws DatasetError("<path>: N bad <noun>s\n  <where>: <why>...") if anything was added.
  void raiseIfAny(const std::string& path) const;

 private:
  std::string noun_;
  std::string listed_;
  int count_ = 0;
};

// Reads a CSV dataset. Every bad row (wrong field count, not a number, NaN/Inf, empty label)
// is reported with its line number; nothing is guessed. Throws DatasetError.
Dataset readCsv(const std::string& path);
// Writes a CSV dataset atomically (temporary file, then rename). Throws std::runtime_error.
void writeCsv(const Dataset& data, const std::string& path);

// Writes `content` to `path` through a temporary file in the same directory and a rename, so
// a reader never sees half a file. Throws std::runtime_error with the reason.
void writeFileAtomically(const std::string& path, const std::string& content);

}  // namespace tbnpb
