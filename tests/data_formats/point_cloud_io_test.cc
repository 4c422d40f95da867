#include "plantkit/data_formats/point_cloud_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "common/test_util.h"

namespace plantkit {
namespace {

std::string F32(float f) {
  char b[4];
  std::memcpy(b, &f, 4);
  return std::string(b, 4);
}
std::string F64BigEndian(double d) {
  char b[8];
  std::memcpy(b, &d, 8);
  std::string s(b, 8);
  return std::string(s.rbegin(), s.rend());
}

TEST(PointCloudIoTest, AdTreeFixtureCountAndExtent) {
  PointCloud c;
  ASSERT_TRUE(ReadPointCloud(testing::DataPath("clouds/adtree_tree1.xyz"),
                             PointCloudReadOptions(), &c)
                  .ok());
  EXPECT_EQ(c.size(), 11855);  // the README's count (last line has no newline)
  Eigen::Vector3d lo, hi;
  c.Bounds(&lo, &hi);
  const Eigen::Vector3d extent = hi - lo;
  EXPECT_NEAR(extent.x(), 2.51, 0.01);
  EXPECT_NEAR(extent.y(), 3.66, 0.01);
  EXPECT_NEAR(extent.z(), 5.53, 0.01);
  EXPECT_DOUBLE_EQ(c.positions[0].y(),
                   18.645);  // first line "0.132 18.645 3.971"
}

TEST(PointCloudIoTest, XyzHeaderColumnsUnitsAndAutoAttributes) {
  PointCloud c;
  PointCloudReadOptions cm;
  cm.unit = LengthUnit::kCentimetre;
  ASSERT_TRUE(
      ParseXyzCloud("# scan\nX,Y,Z,Intensity,red,green,blue\n"
                    "100,200,300,0.5,255,0,51\r\n1,2,3,0.25,0,255,0 // tail\n",
                    "a.csv", cm, &c)
          .ok());
  ASSERT_EQ(c.size(), 2);
  EXPECT_DOUBLE_EQ(c.positions[0].z(), 3.0);
  EXPECT_DOUBLE_EQ(c.scalars.at("Intensity")[1], 0.25);
  EXPECT_FLOAT_EQ(c.colors[0].z(), 0.2f);
  // No header, 6 columns: RGB when integers in [0,255], else normals.
  ASSERT_TRUE(ParseXyzCloud("0 0 0 10 20 30\n1 1 1 0 0 255\n", "b.xyz",
                            PointCloudReadOptions(), &c)
                  .ok());
  EXPECT_EQ(c.colors.size(), 2u);
  EXPECT_TRUE(c.normals.empty());
  ASSERT_TRUE(ParseXyzCloud("0 0 0 0 0 1\n1 1 1 0.6 0.8 0\n", "c.xyz",
                            PointCloudReadOptions(), &c)
                  .ok());
  EXPECT_EQ(c.normals.size(), 2u);
  EXPECT_DOUBLE_EQ(c.normals[1].y(), 0.8);
  Status s =
      ParseXyzCloud("0 0 0\n1 1\n", "d.xyz", PointCloudReadOptions(), &c);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("d.xyz:2"), std::string::npos) << s.message();
  EXPECT_FALSE(
      ParseXyzCloud("0 0 nan\n", "e.xyz", PointCloudReadOptions(), &c).ok());
}

TEST(PointCloudIoTest, PlyAsciiWithFaces) {
  const std::string ply =
      "ply\nformat ascii 1.0\ncomment made by hand\nelement vertex 3\n"
      "property float x\nproperty float y\nproperty float z\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty "
      "float "
      "scalar_Intensity\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0 255 0 0 1.5\n1 0 0 0 255 0 2.5\n0 1 0 0 0 255 3.5\n3 0 1 2\n";
  PointCloud c;
  ASSERT_TRUE(ParsePlyCloud(ply, "a.ply", PointCloudReadOptions(), &c).ok());
  ASSERT_EQ(c.size(), 3);
  EXPECT_DOUBLE_EQ(c.positions[1].x(), 1.0);
  EXPECT_FLOAT_EQ(c.colors[2].z(), 1.0f);
  EXPECT_DOUBLE_EQ(c.scalars.at("scalar_Intensity")[2], 3.5);
}

TEST(PointCloudIoTest, PlyBinaryLittleAndBigEndian) {
  // A face element BEFORE the vertices exercises list skipping.
  std::string le =
      "ply\nformat binary_little_endian 1.0\nelement face 1\n"
      "property list uchar int vertex_indices\nelement vertex 2\n"
      "property float x\nproperty float y\nproperty float z\nend_header\n";
  le += std::string("\x03", 1) + std::string(12, '\0');  // 3 int32 indices
  le += F32(1.f) + F32(2.f) + F32(3.f) + F32(-4.f) + F32(5.5f) + F32(6.f);
  PointCloud c;
  PointCloudReadOptions mm;
  mm.unit = LengthUnit::kMillimetre;
  ASSERT_TRUE(ParsePlyCloud(le, "le.ply", mm, &c).ok());
  ASSERT_EQ(c.size(), 2);
  EXPECT_NEAR(c.positions[1].x(), -0.004, 1e-12);
  std::string be =
      "ply\nformat binary_big_endian 1.0\nelement vertex 1\n"
      "property double x\nproperty double y\nproperty double z\nend_header\n";
  be += F64BigEndian(0.125) + F64BigEndian(-2.0) + F64BigEndian(1e3);
  ASSERT_TRUE(ParsePlyCloud(be, "be.ply", PointCloudReadOptions(), &c).ok());
  ASSERT_EQ(c.size(), 1);
  EXPECT_DOUBLE_EQ(c.positions[0].z(), 1000.0);
  // Truncated data: a message, not a crash.
  Status s = ParsePlyCloud(be.substr(0, be.size() - 3), "be.ply",
                           PointCloudReadOptions(), &c);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("be.ply"), std::string::npos);
}

TEST(PointCloudIoTest, PcdAsciiPackedRgbAndNaN) {
  // rgb packed as a float: 0x00FF8000 = r 255, g 128, b 0.
  uint32_t packed = 0x00FF8000u;
  float f;
  std::memcpy(&f, &packed, 4);
  char rgb[64];
  std::snprintf(rgb, sizeof(rgb), "%.9g", f);
  const std::string pcd =
      std::string(
          "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\n"
          "TYPE F F F F\nCOUNT 1 1 1 1\nWIDTH 3\nHEIGHT 1\n"
          "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n") +
      "1 2 3 " + rgb + "\nnan nan nan 0\n4 5 6 " + rgb + "\n";
  PointCloud c;
  ASSERT_TRUE(ParsePcdCloud(pcd, "a.pcd", PointCloudReadOptions(), &c).ok());
  ASSERT_EQ(c.size(), 2);  // the NaN point of the organized cloud is dropped
  EXPECT_DOUBLE_EQ(c.positions[1].x(), 4.0);
  EXPECT_FLOAT_EQ(c.colors[0].x(), 1.0f);
  EXPECT_NEAR(c.colors[0].y(), 128.0f / 255.0f, 1e-6);
}

TEST(PointCloudIoTest, PcdBinary) {
  std::string pcd =
      "VERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT "
      "1 1 1 1\n"
      "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary\n";
  pcd += F32(0.5f) + F32(1.5f) + F32(2.5f) + F32(7.f) + F32(-1.f) + F32(-2.f) +
         F32(-3.f) + F32(8.f);
  PointCloud c;
  ASSERT_TRUE(ParsePcdCloud(pcd, "b.pcd", PointCloudReadOptions(), &c).ok());
  ASSERT_EQ(c.size(), 2);
  EXPECT_DOUBLE_EQ(c.positions[1].z(), -3.0);
  EXPECT_DOUBLE_EQ(c.scalars.at("intensity")[1], 8.0);
  EXPECT_FALSE(ParsePcdCloud(pcd.substr(0, pcd.size() - 1), "b.pcd",
                             PointCloudReadOptions(), &c)
                   .ok());
  std::string compressed = pcd;
  compressed.replace(compressed.find("DATA binary"), 11,
                     "DATA binary_compressed");
  Status s = ParsePcdCloud(compressed, "c.pcd", PointCloudReadOptions(), &c);
  EXPECT_NE(s.message().find("binary_compressed"), std::string::npos);
}

}  // namespace
}  // namespace plantkit
