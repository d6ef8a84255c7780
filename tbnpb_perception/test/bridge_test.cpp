// The PointCloud2 bridge, without a master: views on messages give the same tip as on pcl clouds, clouds without
// colour or with inconsistent sizes are refused, and point selection keeps the layout.
#include <gtest/gtest.h>

#include <cmath>

#include <pcl_conversions/pcl_conversions.h>
#include <sensor_msgs/point_cloud2_iterator.h>

#include "tbnpb_perception/ros/cloud_bridge.h"
#include "tbnpb_perception/ros/tip_output.h"
#include "tbnpb_perception/synthetic_scene.h"
#include "tbnpb_perception/tool_tip.h"

using namespace tbnpb_perception;

namespace {

DetectorParams redParams() {
  DetectorParams p;
  p.filter.hsv.h_min = 340.f;
  p.filter.hsv.h_max = 20.f;
  p.filter.hsv.s_min = 0.5f;
  p.filter.hsv.v_min = 0.4f;
  return p;
}

}  // namespace

TEST(Bridge, MessageViewGivesTheSameTipAsThePclCloud) {
  SceneParams sp;
  sp.width = 320;
  sp.height = 240;
  sp.fx = sp.fy = 262.5;
  sp.cx = 159.5;
  sp.cy = 119.5;
  const Scene scene = makeScene(sp);
  sensor_msgs::PointCloud2 msg;
  pcl::toROSMsg(*scene.cloud, msg);
  CloudView view;
  std::string why;
  ASSERT_TRUE(makeView(msg, &view, &why)) << why;
  EXPECT_EQ(view.width, 320u);
  EXPECT_EQ(view.height, 240u);
  ToolTipDetector d(redParams());
  const TipResult a = d.detect(view);
  const TipResult b = d.detect(viewOf(*scene.cloud));
  ASSERT_TRUE(a.found() && b.found());
  EXPECT_EQ(a.cluster_size, b.cluster_size);
  EXPECT_LT((a.centroid - b.centroid).norm(), 1e-9);
  EXPECT_LT((a.centroid - scene.tip_centroid).norm(), 0.002);
}

TEST(Bridge, RefusesCloudsItCannotRead) {
  sensor_msgs::PointCloud2 xyz;
  sensor_msgs::PointCloud2Modifier(xyz).setPointCloud2FieldsByString(1, "xyz");
  sensor_msgs::PointCloud2Modifier(xyz).resize(10);
  CloudView view;
  std::string why;
  EXPECT_FALSE(makeView(xyz, &view, &why));
  EXPECT_NE(why.find("rgb"), std::string::npos) << why;
  EXPECT_TRUE(makeXyzView(xyz, &view, &why)) << why;

  sensor_msgs::PointCloud2 rgb;
  sensor_msgs::PointCloud2Modifier(rgb).setPointCloud2FieldsByString(2, "xyz", "rgb");
  sensor_msgs::PointCloud2Modifier(rgb).resize(10);
  EXPECT_TRUE(makeView(rgb, &view, &why)) << why;
  sensor_msgs::PointCloud2 big = rgb;
  big.is_bigendian = true;
  EXPECT_FALSE(makeView(big, &view, &why));
  sensor_msgs::PointCloud2 short_data = rgb;
  short_data.data.resize(short_data.data.size() / 2);
  EXPECT_FALSE(makeView(short_data, &view, &why));
  sensor_msgs::PointCloud2 no_fields;
  EXPECT_FALSE(makeView(no_fields, &view, &why));

  sensor_msgs::PointCloud2 empty;
  sensor_msgs::PointCloud2Modifier(empty).setPointCloud2FieldsByString(2, "xyz", "rgb");
  ASSERT_TRUE(makeView(empty, &view, &why)) << why;
  EXPECT_EQ(view.size(), 0u);
  ToolTipDetector d(redParams());
  EXPECT_EQ(d.detect(view).status, TipStatus::kEmptyCloud);
}

TEST(Bridge, SelectAndMaskKeepTheLayout) {
  pcl::PointCloud<pcl::PointXYZRGB> cloud(4, 3);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    cloud[i].x = static_cast<float>(i);
    cloud[i].y = 1.f;
    cloud[i].z = 2.f;
    cloud[i].r = static_cast<std::uint8_t>(10 * i);
  }
  sensor_msgs::PointCloud2 msg, out;
  pcl::toROSMsg(cloud, msg);
  selectPoints(msg, {2, 7, 11}, &out);
  EXPECT_EQ(out.width, 3u);
  EXPECT_EQ(out.height, 1u);
  EXPECT_EQ(out.point_step, msg.point_step);
  pcl::PointCloud<pcl::PointXYZRGB> back;
  pcl::fromROSMsg(out, back);
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[1].x, 7.f);
  EXPECT_EQ(back[1].r, 70);
  maskPoints(msg, {5}, &out);
  pcl::fromROSMsg(out, back);
  ASSERT_EQ(back.size(), 12u);
  EXPECT_EQ(back.width, 4u);
  EXPECT_EQ(back[5].x, 5.f);
  EXPECT_TRUE(std::isnan(back[4].x));
  EXPECT_EQ(back[4].r, 40);  // colour kept, depth removed
  EXPECT_FALSE(out.is_dense);
}

TEST(TipOutput, SurfaceOffsetMovesAlongTheViewingRay) {
  TipResult r;
  r.status = TipStatus::kFound;
  r.centroid = Eigen::Vector3d(0.3, 0.0, 0.4);  // 0.5 m from the camera
  std_msgs::Header h;
  h.frame_id = "head_mount_kinect_rgb_optical_frame";
  geometry_msgs::PointStamped out;
  std::string why;
  TipOutput plain("", 0.0);  // no target frame: the cloud's frame, no tf needed
  ASSERT_TRUE(plain.toTarget(h, r, &out, &why)) << why;
  EXPECT_EQ(out.header.frame_id, h.frame_id);
  EXPECT_DOUBLE_EQ(out.point.x, 0.3);
  EXPECT_DOUBLE_EQ(out.point.z, 0.4);
  TipOutput behind("", 0.0, 0.05);
  ASSERT_TRUE(behind.toTarget(h, r, &out, &why)) << why;
  EXPECT_NEAR(out.point.x, 0.33, 1e-12);  // 0.55 m along the same ray
  EXPECT_NEAR(out.point.y, 0.0, 1e-12);
  EXPECT_NEAR(out.point.z, 0.44, 1e-12);
  r.status = TipStatus::kNoCluster;
  EXPECT_FALSE(plain.toTarget(h, r, &out, &why));
  EXPECT_EQ(why, toString(TipStatus::kNoCluster));
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
