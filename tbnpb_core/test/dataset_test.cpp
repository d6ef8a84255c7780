// CSV datasets: round trip, and bad rows reported with their line numbers.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>

#include "tbnpb_core/dataset.h"

using namespace tbnpb;

namespace {

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = "/tmp/" + name + "_" + std::to_string(getpid()) + ".csv";
  std::ofstream(path) << text;
  return path;
}

std::string errorOf(const std::string& text) {
  const std::string path = writeTemp("bad", text);
  try {
    readCsv(path);
  } catch (const DatasetError& e) {
    std::remove(path.c_str());
    return e.what();
  }
  std::remove(path.c_str());
  ADD_FAILURE() << "a bad dataset was accepted:\n" << text;
  return "";
}

}  // namespace

TEST(Dataset, CsvRoundTrip) {
  Dataset d;
  VectorD u(2), x(3);
  u << 0.1, -1.0 / 3.0;
  x << 0.8, -0.1, 1.6;
  d.add("l500_phi30", u, x);
  u[0] = 2.0;
  d.add("l300_phi0", u, x * 2);
  d.add("l500_phi30", u * 3, x);
  const std::string path = writeTemp("roundtrip", "");
  writeCsv(d, path);
  const Dataset r = readCsv(path);
  std::remove(path.c_str());
  EXPECT_EQ(r.labels, d.labels);
  EXPECT_EQ(r.state, d.state);
  EXPECT_EQ(r.U, d.U);  // 17 significant digits: exact
  EXPECT_EQ(r.X, d.X);
  EXPECT_EQ(r.counts(), (std::vector<int>{2, 1}));
}

TEST(Dataset, BadRowsAreReportedByLine) {
  const std::string why = errorOf(
      "grasp,u0,u1,x,y,z\n"
      "a,0,0,1,2,3\n"
      "a,0,0,1,2\n"        // line 3: too few fields
      "a,0,zero,1,2,3\n"   // line 4: not a number
      ",0,0,1,2,3\n"       // line 5: no label
      "a,0,nan,1,2,3\n"    // line 6: NaN
      "a,0,0,1,2,3,4\n");  // line 7: too many
  EXPECT_NE(why.find("5 bad rows"), std::string::npos) << why;
  for (const char* line : {"line 3:", "line 4:", "line 5:", "line 6:", "line 7:"}) {
    EXPECT_NE(why.find(line), std::string::npos) << line << " missing in: " << why;
  }
  EXPECT_EQ(why.find("line 2:"), std::string::npos) << why;
  EXPECT_NE(why.find("u1 = 'zero'"), std::string::npos) << why;
}

TEST(Dataset, BadFilesAreRefused) {
  EXPECT_NE(errorOf("").find("empty"), std::string::npos);
  EXPECT_NE(errorOf("label,u0,x,y,z\n").find("header"), std::string::npos);
  EXPECT_NE(errorOf("grasp,u1,x,y,z\n").find("header"), std::string::npos);
  EXPECT_NE(errorOf("grasp,u0,x,y,z\n").find("no samples"), std::string::npos);
  EXPECT_THROW(readCsv("/nonexistent/d.csv"), DatasetError);
  Dataset d;
  EXPECT_THROW(d.add("a", VectorD::Constant(2, NAN), VectorD::Zero(3)), std::invalid_argument);
  d.add("a", VectorD::Zero(2), VectorD::Zero(3));
  EXPECT_THROW(d.add("a", VectorD::Zero(3), VectorD::Zero(3)), std::invalid_argument);
}
