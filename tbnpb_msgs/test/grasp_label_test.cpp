// The grasp label (include/tbnpb_msgs/grasp_label.h) on the vectors test/test_grasp_label.py reads too.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tbnpb_msgs/grasp_label.h"

namespace {

// The vector file's lines, split at white space, without comments and blank lines.
std::vector<std::vector<std::string>> readVectors() {
  std::ifstream in(std::string(TBNPB_MSGS_TEST_DIR) + "/grasp_labels.txt");
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    std::vector<std::string> row;
    for (std::string w; s >> w;) row.push_back(w);
    if (!row.empty()) rows.push_back(row);
  }
  return rows;
}

double number(const std::string& s) { return std::strtod(s.c_str(), nullptr); }

TEST(GraspLabel, SharedVectors) {
  const auto rows = readVectors();
  int labels = 0, parses = 0, rejects = 0;
  for (const auto& r : rows) {
    if (r[0] == "label") {
      ASSERT_EQ(r.size(), 5u) << r[0];
      EXPECT_EQ(tbnpb_msgs::graspLabel(number(r[1]), number(r[2]), number(r[3])), r[4]);
      ++labels;
    } else if (r[0] == "parse") {
      ASSERT_EQ(r.size(), 6u) << r[1];
      tbnpb_msgs::GraspLabelValues v;
      ASSERT_TRUE(tbnpb_msgs::parseGraspLabel(r[1], &v)) << r[1];
      EXPECT_EQ(v.l_tool, number(r[2])) << r[1];
      EXPECT_EQ(v.phi_tool, number(r[3])) << r[1];
      EXPECT_EQ(v.psi_tool, number(r[4])) << r[1];
      EXPECT_EQ(v.has_psi, r[5] == "1") << r[1];
      ++parses;
    } else if (r[0] == "reject") {
      ASSERT_EQ(r.size(), 2u);
      tbnpb_msgs::GraspLabelValues v;
      std::string why;
      EXPECT_FALSE(tbnpb_msgs::parseGraspLabel(r[1], &v, &why)) << r[1];
      EXPECT_NE(why.find("is not a grasp label"), std::string::npos) << why;
      ++rejects;
    } else {
      ADD_FAILURE() << "unknown kind of vector '" << r[0] << "'";
    }
  }
  // the file was found and read (an empty or missing file must not pass)
  EXPECT_GE(labels, 10);
  EXPECT_GE(parses, 5);
  EXPECT_GE(rejects, 10);
}

TEST(GraspLabel, RoundTripAndBadInput) {
  for (int mm : {100, 300, 500, 700}) {
    for (int phi : {-60, 0, 30, 60}) {
      for (int psi : {-30, 0, 30}) {
        const std::string s = tbnpb_msgs::graspLabel(mm / 1000.0, phi * M_PI / 180, psi * M_PI / 180);
        tbnpb_msgs::GraspLabelValues v;
        ASSERT_TRUE(tbnpb_msgs::parseGraspLabel(s, &v)) << s;
        EXPECT_EQ(tbnpb_msgs::graspLabel(v.l_tool, v.phi_tool, v.psi_tool), s);
        EXPECT_EQ(v.has_psi, psi != 0) << s;
      }
    }
  }
  tbnpb_msgs::GraspLabelValues v;
  EXPECT_TRUE(tbnpb_msgs::parseGraspLabel("  l500_phi30\n", &v));
  EXPECT_THROW(tbnpb_msgs::graspLabel(NAN, 0.0), std::invalid_argument);
  EXPECT_THROW(tbnpb_msgs::graspLabel(0.5, 0.0, INFINITY), std::invalid_argument);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
