// musashi_bridge's options without a master: the defaults run, each bad value is named.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tbnpb_musashi/bridge_options.h"

namespace {

using tbnpb_musashi::BridgeOptions;

bool names(const BridgeOptions& o, const std::string& parameter) {
  return o.validate().find(parameter) != std::string::npos;
}

TEST(BridgeOptions, DefaultsAreValid) {
  const BridgeOptions o;
  EXPECT_EQ(o.validate(), "");
  EXPECT_EQ(o.joints.size(), 5u);
  EXPECT_EQ(o.command_rate, 100.0);
}

TEST(BridgeOptions, EachBadValueIsNamed) {
  BridgeOptions o;
  o.joints.clear();
  EXPECT_TRUE(names(o, "~joints")) << o.validate();
  o = BridgeOptions();
  o.joints.push_back(o.joints.front());
  EXPECT_TRUE(names(o, "twice")) << o.validate();
  for (double bad : {0.0, -1.0, static_cast<double>(NAN), static_cast<double>(INFINITY)}) {
    o = BridgeOptions();
    o.command_rate = bad;
    EXPECT_TRUE(names(o, "~command_rate")) << bad;
    o = BridgeOptions();
    o.resend_rate = bad;
    EXPECT_TRUE(names(o, "~resend_rate")) << bad;
    o = BridgeOptions();
    o.stale_after = bad;
    EXPECT_TRUE(names(o, "~stale_after")) << bad;
  }
  o = BridgeOptions();
  o.lcm_url.clear();
  EXPECT_TRUE(names(o, "~lcm_url"));
  o = BridgeOptions();
  o.conversion_service.clear();
  EXPECT_TRUE(names(o, "~conversion_service"));
  o = BridgeOptions();
  o.state_channel = o.command_channel;
  EXPECT_TRUE(names(o, "must differ"));
}

}  // namespace
