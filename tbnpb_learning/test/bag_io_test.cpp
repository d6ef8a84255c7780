// Datasets as bags of tbnpb_msgs/ToolTipSample: round trip, and bad messages reported.
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <tbnpb_msgs/ToolTipSample.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>

#include "tbnpb_core/kinematic_duster.h"
#include "tbnpb_core_test/pr2_duster_arm.h"
#include "tbnpb_learning/bag_io.h"

using namespace tbnpb;

namespace {
std::string tmp(const std::string& name) { return "/tmp/" + name + "_" + std::to_string(getpid()) + ".bag"; }
}  // namespace

TEST(BagIo, RoundTrip) {
  const Dataset d = kinematicDusterDataset(tbnpb_core_test::analyticPr2DusterArm(), {0.3, 0.5}, {0.0}, 5, 2);
  const std::string path = tmp("roundtrip");
  writeBag(d, path);
  const Dataset r = readDataset(path);
  std::remove(path.c_str());
  EXPECT_EQ(r.labels, d.labels);
  EXPECT_EQ(r.U, d.U);
  EXPECT_EQ(r.X, d.X);
  EXPECT_EQ(r.joint_names, d.joint_names);
  EXPECT_EQ(r.frame_id, "base_link");
}

TEST(BagIo, BadMessagesAreReported) {
  const std::string path = tmp("bad");
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    tbnpb_msgs::ToolTipSample s;
    s.header.frame_id = "base_link";
    s.u = {0.1, 0.2};
    s.grasp_label = "a";
    bag.write("/samples", ros::Time(1), s);  // message 1: fine
    s.u = {0.1, NAN};
    bag.write("/samples", ros::Time(2), s);  // 2: NaN
    s.u = {0.1, 0.2, 0.3};
    bag.write("/samples", ros::Time(3), s);  // 3: wrong size
    s.u = {0.1, 0.2};
    s.grasp_label = "";
    bag.write("/samples", ros::Time(4), s);  // 4: no label
    s.grasp_label = "a";
    s.header.frame_id = "odom";
    bag.write("/samples", ros::Time(5), s);  // 5: other frame
  }
  try {
    readBag(path);
    ADD_FAILURE() << "a bag with bad messages was accepted";
  } catch (const DatasetError& e) {
    const std::string why = e.what();
    EXPECT_NE(why.find("4 bad messages"), std::string::npos) << why;
    for (const char* m : {"message 2", "message 3", "message 4", "message 5"}) {
      EXPECT_NE(why.find(m), std::string::npos) << m << " missing: " << why;
    }
    EXPECT_EQ(why.find("message 1 "), std::string::npos) << why;
  }
  std::remove(path.c_str());
  EXPECT_THROW(readBag("/nonexistent.bag"), DatasetError);
  EXPECT_THROW(readDataset("/tmp/x.txt"), DatasetError);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
