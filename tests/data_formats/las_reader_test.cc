#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "plantkit/data_formats/point_cloud_io.h"

namespace plantkit {
namespace {

// A LAS file written from the ASPRS specification (LAS 1.4 R15 tables 3, 7-17),
// independently of the reader.
template <typename T>
void Put(std::string* b, size_t at, T v) {
  if (b->size() < at + sizeof(T)) b->resize(at + sizeof(T), '\0');
  std::memcpy(&(*b)[at], &v, sizeof(T));
}

struct LasPoint {
  int32_t x, y, z;
  uint16_t intensity, r, g, b;
  uint8_t cls;
};

std::string MakeLas(int minor,
                    int format,
                    const std::vector<LasPoint>& pts,
                    double scale,
                    double offset_x,
                    int extra_bytes = 0,
                    int vlr_bytes = 0) {
  static const int kLen[11] = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};
  const int header = minor <= 2 ? 227 : minor == 3 ? 235 : 375;
  const int record = kLen[format] + extra_bytes;
  const int offset = header + vlr_bytes;
  std::string b(offset, '\0');
  std::memcpy(&b[0], "LASF", 4);
  Put<uint8_t>(&b, 24, 1);
  Put<uint8_t>(&b, 25, minor);
  Put<uint16_t>(&b, 94, header);
  Put<uint32_t>(&b, 96, offset);
  Put<uint8_t>(&b, 104, format);
  Put<uint16_t>(&b, 105, record);
  Put<uint32_t>(&b, 107, minor == 4 && format >= 6 ? 0 : pts.size());
  for (int a = 0; a < 3; ++a) {
    Put<double>(&b, 131 + 8 * a, scale);
    Put<double>(&b, 155 + 8 * a, a == 0 ? offset_x : 0.0);
  }
  if (minor == 4) Put<uint64_t>(&b, 247, pts.size());
  b.resize(offset + record * pts.size(), '\0');
  static const int kRgb[11] = {-1, -1, 20, 28, -1, 28, -1, 30, 30, -1, 30};
  for (size_t i = 0; i < pts.size(); ++i) {
    const size_t at = offset + record * i;
    Put<int32_t>(&b, at, pts[i].x);
    Put<int32_t>(&b, at + 4, pts[i].y);
    Put<int32_t>(&b, at + 8, pts[i].z);
    Put<uint16_t>(&b, at + 12, pts[i].intensity);
    if (format < 6) {
      Put<uint8_t>(&b, at + 15, pts[i].cls | 0x20);  // synthetic flag bit set
    } else {
      Put<uint8_t>(&b, at + 16, pts[i].cls);
    }
    if (kRgb[format] >= 0) {
      Put<uint16_t>(&b, at + kRgb[format], pts[i].r);
      Put<uint16_t>(&b, at + kRgb[format] + 2, pts[i].g);
      Put<uint16_t>(&b, at + kRgb[format] + 4, pts[i].b);
    }
  }
  return b;
}

const std::vector<LasPoint> kPoints = {
    {1000, -2000, 30000, 7, 65535, 0, 32768, 2},
    {-5, 7, 12, 9, 0, 65535, 0, 5},
    {123456, 0, -1, 1, 100, 200, 300, 31}};

TEST(LasReaderTest, EveryPointFormatOfEveryVersion) {
  for (int minor = 0; minor <= 4; ++minor) {
    const int max_format = minor < 3 ? 3 : minor == 3 ? 5 : 10;
    for (int format = 0; format <= max_format; ++format) {
      SCOPED_TRACE("1." + std::to_string(minor) + " format " +
                   std::to_string(format));
      const std::string las =
          MakeLas(minor, format, kPoints, 0.001, 500000.0, format % 3, 54);
      PointCloud c;
      Status s = ParseLasCloud(las, "t.las", PointCloudReadOptions(), &c);
      ASSERT_TRUE(s.ok()) << s.message();
      ASSERT_EQ(c.size(), 3);
      EXPECT_DOUBLE_EQ(c.positions[0].x(), 500001.0);
      EXPECT_DOUBLE_EQ(c.positions[0].y(), -2.0);
      EXPECT_DOUBLE_EQ(c.positions[0].z(), 30.0);
      EXPECT_DOUBLE_EQ(c.positions[2].x(), 500123.456);
      EXPECT_DOUBLE_EQ(c.positions[2].z(), -0.001);
      EXPECT_EQ(c.scalars.at("intensity")[1], 9);
      EXPECT_EQ(c.scalars.at("classification")[0], 2);
      EXPECT_EQ(c.scalars.at("classification")[2], 31);
      const bool rgb = format == 2 || format == 3 || format == 5 ||
                       format == 7 || format == 8 || format == 10;
      ASSERT_EQ(c.colors.size(), rgb ? 3u : 0u);
      if (rgb) {
        EXPECT_FLOAT_EQ(c.colors[0].x(), 1.0f);
        EXPECT_FLOAT_EQ(c.colors[1].y(), 1.0f);
      }
      std::string error;
      EXPECT_TRUE(c.IsValid(&error)) << error;
    }
  }
}

TEST(LasReaderTest, UnitsScaleTheCoordinates) {
  PointCloudReadOptions o;
  o.unit = LengthUnit::kMillimetre;
  PointCloud c;
  ASSERT_TRUE(
      ParseLasCloud(MakeLas(2, 0, kPoints, 1.0, 0.0), "t.las", o, &c).ok());
  EXPECT_DOUBLE_EQ(c.positions[0].z(), 30.0);  // 30000 mm
}

TEST(LasReaderTest, BadFilesNameTheProblem) {
  PointCloud c;
  const PointCloudReadOptions o;
  const auto message = [&](const std::string& bytes) {
    Status s = ParseLasCloud(bytes, "t.las", o, &c);
    EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
    return s.message();
  };
  std::string las = MakeLas(2, 1, kPoints, 0.01, 0);
  EXPECT_NE(message("LASF").find("header truncated"), std::string::npos);
  EXPECT_NE(message("PK\x03\x04 not a las").find("LASF"), std::string::npos);
  std::string laz = las;
  laz[104] = static_cast<char>(0x80 | 3);
  EXPECT_NE(
      message(laz).find("compressed LAS (LAZ) is not supported; decompress "
                        "it with laszip"),
      std::string::npos);
  std::string truncated = las.substr(0, las.size() - 5);
  EXPECT_NE(message(truncated).find("announces 3 points"), std::string::npos);
  std::string v15 = las;
  v15[25] = 5;
  EXPECT_NE(message(v15).find("version 1.5"), std::string::npos);
  std::string f7in12 = MakeLas(2, 3, kPoints, 0.01, 0);
  f7in12[104] = 7;
  EXPECT_NE(message(f7in12).find("format 7 is not defined for LAS 1.2"),
            std::string::npos);
  std::string short_record = las;
  Put<uint16_t>(&short_record, 105, 20);
  EXPECT_NE(message(short_record).find("record length 20"), std::string::npos);
  std::string zero_scale = las;
  Put<double>(&zero_scale, 139, 0.0);
  EXPECT_NE(message(zero_scale).find("scale or offset of y"),
            std::string::npos);
  std::string huge = las;
  Put<uint32_t>(&huge, 107, 4000000000u);
  EXPECT_NE(message(huge).find("more than"), std::string::npos);
  Status s = ReadPointCloud("/nonexistent/tree.laz", o, &c);
  EXPECT_NE(s.message().find("laszip"), std::string::npos);
}

}  // namespace
}  // namespace plantkit
