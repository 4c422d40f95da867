// Readers facing hostile bytes: binary noise, huge headers, blank lines, NaN
// and absurd numbers. Each was a defect of the hostile-input review.
#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "common/test_util.h"
#include "plantkit/data_formats/coordinate_bounds.h"
#include "plantkit/data_formats/csv_table.h"
#include "plantkit/data_formats/scene_io.h"

namespace plantkit {
namespace {

TEST(HostileReadersTest, CsvLineNumbersCountBlankLines) {
  MeasurementTable t;
  ASSERT_TRUE(
      ParseCsvTable("rank,y\n1,2\n\n\n2,oops\n3,4\n", "t.csv", &t).ok());
  std::vector<double> y;
  Status s = t.NumericColumn("y", &y);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_EQ(s.message().rfind("t.csv:5: ", 0), 0u) << s.message();
}

TEST(HostileReadersTest, CsvHugeCellIsNotEchoedWhole) {
  MeasurementTable t;
  const std::string cell(1 << 20, '7');
  ASSERT_TRUE(ParseCsvTable("y\n" + cell + "x\n", "t.csv", &t).ok());
  std::vector<double> y;
  Status s = t.NumericColumn("y", &y);
  EXPECT_FALSE(s.ok());
  EXPECT_LT(s.message().size(), 200u) << s.message().substr(0, 300);
  s = t.RequireColumn("nope");
  EXPECT_LT(s.message().size(), 200u);
}

TEST(HostileReadersTest, CsvWithManyColumnsAndDuplicates) {
  std::string header;
  const int n = 100000;
  for (int c = 0; c < n; ++c)
    header += (c ? "," : "") + ("c" + std::to_string(c));
  MeasurementTable t;
  ASSERT_TRUE(ParseCsvTable(header + "\n", "wide.csv", &t).ok());
  EXPECT_EQ(t.columns.size(), static_cast<size_t>(n));
  Status s = ParseCsvTable(header + ",c7\n", "wide.csv", &t);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("'c7' (columns 8 and 100001)"), std::string::npos)
      << s.message();
  s = t.RequireColumn("missing");
  EXPECT_LT(s.message().size(), 1000u);
}

TEST(HostileReadersTest, RandomBytesAreNotAnEmptyObjMesh) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    std::string bytes(4096, '\0');
    for (char& c : bytes) c = static_cast<char>(rng());
    Scene scene;
    Status s = ParseObj(bytes, "noise.obj", &scene);
    EXPECT_EQ(s.code(), StatusCode::kInvalidInput) << trial;
    EXPECT_EQ(s.message().rfind("noise.obj:", 0), 0u) << s.message();
  }
  // Printable text that is not OBJ.
  Scene scene;
  Status s = ParseObj("hello world\nthis is a letter\n", "letter.obj", &scene);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("not an OBJ file"), std::string::npos);
  // A real OBJ with statements we ignore still reads.
  s = ParseObj("# x\ns off\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvp 0.5\nf 1 2 3\n",
               "ok.obj", &scene);
  EXPECT_TRUE(s.ok()) << s.ToString();
}

TEST(HostileReadersTest, NonFiniteAndAbsurdVerticesAreRefused) {
  const std::string dir = testing::TempDir("hostile_vertices");
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty "
      "float y\nproperty float z\nelement face 1\nproperty list uchar int "
      "vertex_indices\nend_header\n";
  for (const std::string& bad : {"nan", "inf", "3e38"}) {
    const std::string path = dir + "/v.ply";
    std::ofstream(path) << header << bad << " 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    Scene scene;
    Status s = ReadScene(path, &scene);
    EXPECT_EQ(s.code(), StatusCode::kInvalidInput) << bad;
    EXPECT_NE(s.message().find("v.ply"), std::string::npos) << s.message();
  }
  EXPECT_TRUE(IsAcceptedCoordinate({5e6, 6e5, 100.0}));  // UTM-like
  EXPECT_FALSE(IsAcceptedCoordinate({1e300, 0, 0}));
  EXPECT_FALSE(IsAcceptedCoordinate({0, std::nan(""), 0}));
}

}  // namespace
}  // namespace plantkit
