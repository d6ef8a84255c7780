#include "tbnpb_core/model_io.h"

#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "tbnpb_core/dataset.h"

namespace tbnpb {
namespace {

constexpr char kMagic[8] = {'T', 'B', 'N', 'P', 'B', 'M', 'D', 'L'};
constexpr uint32_t kMaxCount = 1u << 26;  // sanity bound on any size field

static_assert(sizeof(float) == 4 && sizeof(double) == 8, "IEEE 754 float and double expected");

class Writer {
 public:
  template <class T>
  void pod(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    out_.append(b, sizeof(T));  // little-endian hosts only (x86_64, aarch64)
  }
  void u32(uint32_t v) { pod(v); }
  void str(const std::string& s) {
    u32(static_cast<uint32_t>(s.size()));
    out_.append(s);
  }
  template <class T>
  void array(const T* data, size_t n) {
    out_.append(reinterpret_cast<const char*>(data), n * sizeof(T));
  }
  std::string& bytes() { return out_; }

 private:
  std::string out_;
};

class Reader {
 public:
  Reader(const std::string& bytes, size_t end, const std::string& name) : b_(bytes), end_(end), name_(name) {}

  [[noreturn]] void fail(const std::string& why) const {
    throw ModelFileError(name_ + ": " + why + " (at byte " + std::to_string(pos_) + ")");
  }
  void need(size_t n, const char* what) const {
    if (end_ - pos_ < n) {
      fail(std::string("file is truncated: ") + what + " needs " + std::to_string(n) + " bytes, " +
           std::to_string(end_ - pos_) + " left");
    }
  }
  template <class T>
  T pod(const char* what) {
    need(sizeof(T), what);
    T v;
    std::memcpy(&v, b_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  uint32_t count(const char* what, uint32_t max = kMaxCount) {
    const uint32_t v = pod<uint32_t>(what);
    if (v > max) fail(std::string(what) + " is " + std::to_string(v) + ", more than the limit " + std::to_string(max));
    return v;
  }
  std::string str(const char* what) {
    const uint32_t n = count(what, 1u << 20);
    need(n, what);
    std::string s = b_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  template <class T>
  void array(T* data, size_t n, const char* what) {
    need(n * sizeof(T), what);
    std::memcpy(data, b_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
  }
  VectorD vec(size_t n, const char* what) {
    VectorD v(static_cast<Eigen::Index>(n));
    array(v.data(), n, what);
    return v;
  }
  size_t pos() const { return pos_; }

 private:
  const std::string& b_;
  size_t end_;
  const std::string& name_;
  size_t pos_ = 0;
};

}  // namespace

uint32_t crc32(const void* data, size_t size) {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  uint32_t c = 0xFFFFFFFFu;
  const auto* p = static_cast<const uint8_t*>(data);
  for (size_t i = 0; i < size; ++i) c = table[(c ^ p[i]) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::string serializeModel(const TbnpbModel& model) {
  const std::string why = model.validate();
  if (!why.empty()) throw ModelFileError("refusing to save an inconsistent model: " + why);
  Writer w;
  w.array(kMagic, sizeof(kMagic));
  w.u32(kModelFormatVersion);
  w.u32(sizeof(Scalar));
  w.u32(static_cast<uint32_t>(model.dimU()));
  w.u32(static_cast<uint32_t>(model.dimP()));
  const Mlp& net = model.network();
  w.str(activationName(net.activation()));
  w.u32(static_cast<uint32_t>(net.layerSizes().size()));
  for (int s : net.layerSizes()) w.u32(static_cast<uint32_t>(s));
  w.str(model.frame_id);
  w.u32(static_cast<uint32_t>(model.joint_names.size()));
  for (const auto& j : model.joint_names) w.str(j);
  const Normalization& n = model.normalization();
  w.array(n.input_mean.data(), static_cast<size_t>(n.input_mean.size()));
  w.array(n.input_std.data(), static_cast<size_t>(n.input_std.size()));
  w.array(n.output_mean.data(), 3);
  w.array(n.output_std.data(), 3);
  for (int l = 0; l < net.numLayers(); ++l) {
    w.array(net.weights()[l].data(), static_cast<size_t>(net.weights()[l].size()));
    w.array(net.biases()[l].data(), static_cast<size_t>(net.biases()[l].size()));
  }
  const PbTable& pb = model.pbTable();
  w.u32(static_cast<uint32_t>(pb.size()));
  for (int k = 0; k < pb.size(); ++k) {
    w.str(pb.labels[static_cast<size_t>(k)]);
    w.array(pb.values.col(k).data(), static_cast<size_t>(model.dimP()));
  }
  w.u32(static_cast<uint32_t>(model.metadata.size()));
  for (const auto& kv : model.metadata) {
    w.str(kv.first);
    w.str(kv.second);
  }
  w.u32(crc32(w.bytes().data(), w.bytes().size()));
  return std::move(w.bytes());
}

TbnpbModel parseModel(const std::string& bytes, const std::string& name) {
  if (bytes.size() < sizeof(kMagic) + 4 || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) {
    throw ModelFileError(name + ": not a tbnpb model file (no TBNPBMDL magic at the start)");
  }
  const size_t body = bytes.size() - 4;
  Reader r(bytes, body, name);
  char magic[8];
  r.array(magic, 8, "magic");
  const uint32_t version = r.pod<uint32_t>("format version");
  if (version != kModelFormatVersion) {
    r.fail("format version " + std::to_string(version) + " is not supported (this build reads version " +
           std::to_string(kModelFormatVersion) + ")");
  }
  const uint32_t scalar = r.pod<uint32_t>("scalar size");
  if (scalar != sizeof(Scalar)) {
    r.fail("weights are stored with " + std::to_string(scalar) + "-byte scalars, this build uses " +
           std::to_string(sizeof(Scalar)));
  }
  const int dim_u = static_cast<int>(r.count("dim(u)", 4096));
  const int dim_p = static_cast<int>(r.count("dim(p)", 4096));
  const Activation act = [&] {
    const std::string a = r.str("activation");
    try {
      return activationFromName(a);
    } catch (const std::invalid_argument& e) {
      r.fail(e.what());
    }
  }();
  const uint32_t n_sizes = r.count("number of layers", 64);
  std::vector<int> sizes;
  for (uint32_t i = 0; i < n_sizes; ++i) sizes.push_back(static_cast<int>(r.count("layer size", 1u << 16)));
  if (n_sizes < 2 || sizes.front() != dim_u + dim_p || sizes.back() != 3) {
    r.fail("layer sizes do not fit dim(u) = " + std::to_string(dim_u) + ", dim(p) = " + std::to_string(dim_p) +
           " and a 3-D output");
  }
  for (int s : sizes) {
    if (s == 0) r.fail("a layer has 0 units");
  }
  TbnpbModel model(dim_u, dim_p, sizes);
  (void)act;
  model.frame_id = r.str("frame_id");
  const uint32_t n_joints = r.count("number of joint names", 4096);
  for (uint32_t i = 0; i < n_joints; ++i) model.joint_names.push_back(r.str("joint name"));
  Normalization& n = model.normalization();
  n.input_mean = r.vec(static_cast<size_t>(dim_u + dim_p), "input mean");
  n.input_std = r.vec(static_cast<size_t>(dim_u + dim_p), "input std");
  n.output_mean = r.vec(3, "output mean");
  n.output_std = r.vec(3, "output std");
  Mlp& net = model.network();
  for (int l = 0; l < net.numLayers(); ++l) {
    const std::string what = "weights of layer " + std::to_string(l);
    r.array(net.weights()[l].data(), static_cast<size_t>(net.weights()[l].size()), what.c_str());
    r.array(net.biases()[l].data(), static_cast<size_t>(net.biases()[l].size()), what.c_str());
  }
  PbTable& pb = model.pbTable();
  const uint32_t k = r.count("number of grasping states", 1u << 20);
  pb.values = MatrixD::Zero(dim_p, k);
  for (uint32_t i = 0; i < k; ++i) {
    pb.labels.push_back(r.str("PB label"));
    r.array(pb.values.col(i).data(), static_cast<size_t>(dim_p), "PB vector");
  }
  const uint32_t n_meta = r.count("number of metadata entries", 4096);
  for (uint32_t i = 0; i < n_meta; ++i) {
    std::string key = r.str("metadata key");
    model.metadata[key] = r.str("metadata value");
  }
  if (r.pos() != body) {
    r.fail(std::to_string(body - r.pos()) + " unexpected bytes after the metadata (inconsistent sizes?)");
  }
  uint32_t stored = 0;
  std::memcpy(&stored, bytes.data() + body, 4);
  if (stored != crc32(bytes.data(), body)) {
    throw ModelFileError(name + ": checksum mismatch: the file is corrupt (or was changed after it was written)");
  }
  const std::string why = model.validate();
  if (!why.empty()) throw ModelFileError(name + ": inconsistent model: " + why);
  return model;
}

void saveModel(const TbnpbModel& model, const std::string& path) { writeFileAtomically(path, serializeModel(model)); }

TbnpbModel loadModel(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelFileError("cannot open model " + path + ": " + std::strerror(errno));
  std::ostringstream s;
  s << in.rdbuf();
  return parseModel(s.str(), path);
}

}  // namespace tbnpb
