// The MusashiLarm LCM types: encode/decode round trip, the shared byte vector (the Python
// side checks the same bytes), and a real publish/subscribe over LCM's UDP multicast.
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>
#include <tbnpb_lcm/muscle_command_t.hpp>
#include <tbnpb_lcm/muscle_state_t.hpp>

#include <unistd.h>
#include <chrono>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

tbnpb_lcm::muscle_command_t makeCommand() {
  tbnpb_lcm::muscle_command_t c;
  c.utime = 1234567890123;
  c.n = 2;
  c.names = {"biceps", "triceps"};
  c.lengths = {0.25, -1.0 / 3.0};
  return c;
}

tbnpb_lcm::muscle_state_t makeState() {
  tbnpb_lcm::muscle_state_t s;
  s.utime = -5;
  s.n = 3;
  s.lengths = {0.1, 0.2, 0.3};
  s.tensions = {10.0, 20.5, 1e-9};
  s.n_joints = 1;
  s.joint_names = {"elbow"};
  s.joint_angles = {-0.75};
  return s;
}

template <class T>
std::vector<uint8_t> encode(const T& m) {
  std::vector<uint8_t> buf(static_cast<size_t>(m.getEncodedSize()));
  EXPECT_EQ(m.encode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  return buf;
}

std::string hex(const std::vector<uint8_t>& b) {
  std::ostringstream s;
  for (uint8_t v : b) {
    static const char* digits = "0123456789abcdef";
    s << digits[v >> 4] << digits[v & 15];
  }
  return s.str();
}

std::string readVector(const std::string& name) {
  std::ifstream in(std::string(TBNPB_MSGS_TEST_DIR) + "/" + name);
  std::string line;
  std::getline(in, line);
  return line;
}

}  // namespace

TEST(LcmTypes, CommandRoundTrip) {
  const auto c = makeCommand();
  const auto buf = encode(c);
  tbnpb_lcm::muscle_command_t d;
  ASSERT_EQ(d.decode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  EXPECT_EQ(d.utime, c.utime);
  EXPECT_EQ(d.names, c.names);
  EXPECT_EQ(d.lengths, c.lengths);
}

TEST(LcmTypes, StateRoundTrip) {
  const auto s = makeState();
  const auto buf = encode(s);
  tbnpb_lcm::muscle_state_t d;
  ASSERT_EQ(d.decode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  EXPECT_EQ(d.utime, s.utime);
  EXPECT_EQ(d.tensions, s.tensions);
  EXPECT_EQ(d.joint_names, s.joint_names);
  EXPECT_EQ(d.joint_angles, s.joint_angles);
}

TEST(LcmTypes, TruncatedBufferIsRefused) {
  const auto buf = encode(makeCommand());
  tbnpb_lcm::muscle_command_t d;
  EXPECT_LT(d.decode(buf.data(), 0, static_cast<int>(buf.size()) - 1), 0);
}

// The same bytes are produced by the generated Python module (test_lcm_types.py).
TEST(LcmTypes, SharedByteVectors) {
  EXPECT_EQ(hex(encode(makeCommand())), readVector("muscle_command_t.hex"));
  EXPECT_EQ(hex(encode(makeState())), readVector("muscle_state_t.hex"));
}

TEST(LcmTransport, PublishSubscribeOverUdpm) {
  lcm::LCM lcm("udpm://239.255.76.67:7667?ttl=0");
  ASSERT_TRUE(lcm.good());
  const std::string channel = "TBNPB_TEST_" + std::to_string(getpid());
  struct Handler {
    int received = 0;
    tbnpb_lcm::muscle_command_t last;
    void onMessage(const lcm::ReceiveBuffer*, const std::string&, const tbnpb_lcm::muscle_command_t* m) {
      ++received;
      last = *m;
    }
  } handler;
  lcm.subscribe(channel, &Handler::onMessage, &handler);
  const auto sent = makeCommand();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (handler.received == 0 && std::chrono::steady_clock::now() < deadline) {
    ASSERT_EQ(lcm.publish(channel, &sent), 0);
    lcm.handleTimeout(100);
  }
  ASSERT_GT(handler.received, 0) << "no message back over " << channel << " within 5 s";
  EXPECT_EQ(handler.last.names, sent.names);
  EXPECT_EQ(handler.last.lengths, sent.lengths);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
