// The model file: one self-describing binary file.
//
//   magic "TBNPBMDL", u32 format version (1), u32 scalar bytes (4 = float32)
//   u32 dim_u, u32 dim_p, string activation, u32 n_sizes, u32 sizes[n_sizes]
//   string frame_id, u32 n_joints, string joint_names[n_joints]
//   f64 input_mean[dim_u+dim_p], input_std[..], output_mean[3], output_std[3]
//   per layer l: Scalar W_l[out*in] (column-major), Scalar b_l[out]
//   u32 K, then K x (string label, f64 p[dim_p])
//   u32 n_meta, then n_meta x (string key, string value)
//   u32 CRC-32 of every byte before it
// Integers and floats little-endian; a string is a u32 length and that many bytes.
#pragma once

#include <stdexcept>
#include <string>

#include "tbnpb_core/model.h"

namespace tbnpb {

constexpr uint32_t kModelFormatVersion = 1;

class ModelFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Serialises / parses the format above. parseModel checks every size and the checksum and
// throws ModelFileError with a sentence naming the file and what is wrong.
std::string serializeModel(const TbnpbModel& model);
TbnpbModel parseModel(const std::string& bytes, const std::string& name = "model");

// Saves atomically (temporary file + rename): a crash never leaves half a model.
void saveModel(const TbnpbModel& model, const std::string& path);
TbnpbModel loadModel(const std::string& path);

uint32_t crc32(const void* data, size_t size);

}  // namespace tbnpb
