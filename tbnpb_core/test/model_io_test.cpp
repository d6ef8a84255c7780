// The model file: bit-exact round trip; truncated, corrupt and inconsistent files refused.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>

#include "tbnpb_core/model_io.h"

using namespace tbnpb;

namespace {

TbnpbModel smallModel() {
  TbnpbModel m(7, 2, defaultLayerSizes(7, 2, 20, 3));
  m.network().initialize(3);
  m.normalization().input_mean.head(7).setConstant(0.25);
  m.normalization().output_std << 0.3, 0.2, 0.1;
  m.pbTable().labels = {"l300_phi0", "l500_phi30"};
  m.pbTable().values.resize(2, 2);
  m.pbTable().values << 0.1, -1.0 / 3.0, 2.5e-8, 7.0;
  m.joint_names = {"a", "b", "c", "d", "e", "f", "g"};
  m.metadata["epochs"] = "600";
  m.metadata["dataset"] = "sim.csv";
  return m;
}

std::string tempPath(const std::string& name) {
  return (testing::TempDir().empty() ? std::string("/tmp/") : testing::TempDir()) + name + "_" +
         std::to_string(getpid());
}

template <class F>
std::string refusal(const std::string& bytes, F&& check) {
  try {
    parseModel(bytes, "m.tbnpb");
  } catch (const ModelFileError& e) {
    check(std::string(e.what()));
    return e.what();
  }
  ADD_FAILURE() << "a bad file was accepted";
  return "";
}

// Rewrites the trailing checksum so that only the structural checks can refuse the file.
std::string withChecksum(std::string b) {
  const uint32_t c = crc32(b.data(), b.size() - 4);
  std::memcpy(&b[b.size() - 4], &c, 4);
  return b;
}

}  // namespace

TEST(ModelFile, RoundTripIsBitExact) {
  const TbnpbModel m = smallModel();
  const std::string bytes = serializeModel(m);
  const TbnpbModel r = parseModel(bytes);
  EXPECT_EQ(serializeModel(r), bytes);
  for (int l = 0; l < m.network().numLayers(); ++l) {
    EXPECT_EQ(r.network().weights()[l], m.network().weights()[l]);
    EXPECT_EQ(r.network().biases()[l], m.network().biases()[l]);
  }
  EXPECT_EQ(r.pbTable().labels, m.pbTable().labels);
  EXPECT_EQ(r.pbTable().values, m.pbTable().values);
  EXPECT_EQ(r.normalization().output_std, m.normalization().output_std);
  EXPECT_EQ(r.joint_names, m.joint_names);
  EXPECT_EQ(r.metadata, m.metadata);
  EXPECT_EQ(r.frame_id, "base_link");
}

TEST(ModelFile, SaveIsAtomicAndLoads) {
  const std::string path = tempPath("model_io_test.tbnpb");
  saveModel(smallModel(), path);
  const TbnpbModel r = loadModel(path);
  EXPECT_EQ(serializeModel(r), serializeModel(smallModel()));
  EXPECT_NE(access((path + ".tmp." + std::to_string(getpid())).c_str(), F_OK), 0) << "temporary file left behind";
  // A save that fails (directory missing) leaves nothing and says why.
  try {
    saveModel(smallModel(), "/nonexistent_dir/m.tbnpb");
    ADD_FAILURE() << "saving into a missing directory succeeded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dir/"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
  EXPECT_THROW(loadModel(path), ModelFileError);
}

TEST(ModelFile, TruncatedFilesAreRefused) {
  const std::string bytes = serializeModel(smallModel());
  // every cut through the header, and a sample of cuts through the weights
  for (size_t cut = 0; cut < bytes.size(); cut += (cut < 200 ? 1 : 97)) {
    SCOPED_TRACE("cut at " + std::to_string(cut));
    refusal(bytes.substr(0, cut), [](const std::string& why) { EXPECT_NE(why.find("m.tbnpb"), std::string::npos); });
  }
  // a cut with a valid checksum still fails on structure
  const std::string cut = withChecksum(bytes.substr(0, bytes.size() / 2) + "0000");
  refusal(cut, [](const std::string& why) { EXPECT_NE(why.find("truncated"), std::string::npos) << why; });
}

TEST(ModelFile, CorruptFilesAreRefused) {
  const std::string bytes = serializeModel(smallModel());
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x10;  // inside the weights
  refusal(flipped, [](const std::string& why) { EXPECT_NE(why.find("checksum"), std::string::npos) << why; });
  std::string magic = bytes;
  magic[0] = 'X';
  refusal(magic, [](const std::string& why) { EXPECT_NE(why.find("magic"), std::string::npos) << why; });
  std::string version = bytes;
  version[8] = 9;
  refusal(withChecksum(version), [](const std::string& why) { EXPECT_NE(why.find("version 9"), std::string::npos); });
  std::string extra = bytes.substr(0, bytes.size() - 4) + "xyz" + bytes.substr(bytes.size() - 4);
  refusal(withChecksum(extra), [](const std::string& why) { EXPECT_NE(why.find("unexpected"), std::string::npos); });
}

TEST(ModelFile, InconsistentFilesAreRefused) {
  const std::string bytes = serializeModel(smallModel());
  // dim(u) is the u32 at byte 16: 6 no longer matches the 9-unit input layer
  std::string dims = bytes;
  dims[16] = 6;
  refusal(withChecksum(dims), [](const std::string& why) { EXPECT_NE(why.find("layer sizes"), std::string::npos); });
  // models that are inconsistent in memory are never written
  TbnpbModel m = smallModel();
  m.pbTable().values(0, 0) = std::nan("");
  EXPECT_THROW(serializeModel(m), ModelFileError);
  TbnpbModel bad = smallModel();
  bad.joint_names.pop_back();
  EXPECT_THROW(serializeModel(bad), ModelFileError);
}
