// ASPRS LAS 1.0-1.4 reader, uncompressed point data formats 0-10 (see
// point_cloud_io.h for what is read).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "plantkit/data_formats/point_cloud_io.h"

namespace plantkit {
namespace {

template <typename T>
T Get(const std::string& b, size_t at) {
  T v;
  std::memcpy(&v, b.data() + at, sizeof(T));  // LAS is little-endian, as we are
  return v;
}

// Minimum record length of each point data format (LAS 1.4 R15, table 7-17).
constexpr int kRecordLength[11] = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};
// Byte offset of the RGB triple in the record, or -1.
constexpr int kRgbOffset[11] = {-1, -1, 20, 28, -1, 28, -1, 30, 30, -1, 30};

}  // namespace

Status ParseLasCloud(const std::string& bytes,
                     const std::string& source,
                     const PointCloudReadOptions& options,
                     PointCloud* cloud) {
  const auto bad = [&](const std::string& m) {
    return Status::InvalidInput(source + ": LAS: " + m);
  };
  if (bytes.size() < 4 || bytes.compare(0, 4, "LASF") != 0) {
    return bad("not a LAS file (no 'LASF' signature)");
  }
  if (bytes.size() < 227)
    return bad("header truncated (" + std::to_string(bytes.size()) + " bytes)");
  const int major = Get<uint8_t>(bytes, 24), minor = Get<uint8_t>(bytes, 25);
  if (major != 1 || minor > 4) {
    return bad("version " + std::to_string(major) + "." +
               std::to_string(minor) + " is not supported (1.0 to 1.4)");
  }
  const uint16_t header_size = Get<uint16_t>(bytes, 94);
  const uint32_t point_offset = Get<uint32_t>(bytes, 96);
  const uint8_t format_byte = Get<uint8_t>(bytes, 104);
  const uint16_t record_length = Get<uint16_t>(bytes, 105);
  if (format_byte & 0xC0) {
    return bad(
        "compressed LAS (LAZ) is not supported; decompress it with laszip "
        "(laszip -i cloud.laz -o cloud.las)");
  }
  const int format = format_byte;
  const size_t min_header = minor <= 2 ? 227 : minor == 3 ? 235 : 375;
  if (header_size < min_header) {
    return bad("header size " + std::to_string(header_size) + " is below the " +
               std::to_string(min_header) + " bytes of LAS 1." +
               std::to_string(minor));
  }
  if (bytes.size() < min_header) return bad("header truncated");
  if (format > 10 || (minor < 4 && format > 5) || (minor < 3 && format > 3)) {
    return bad("point data format " + std::to_string(format) +
               " is not defined for LAS 1." + std::to_string(minor));
  }
  if (record_length < kRecordLength[format]) {
    return bad("point record length " + std::to_string(record_length) +
               " is below the " + std::to_string(kRecordLength[format]) +
               " bytes of point format " + std::to_string(format));
  }
  uint64_t count = Get<uint32_t>(bytes, 107);
  if (minor == 4) {
    const uint64_t count64 = Get<uint64_t>(bytes, 247);
    if (count == 0 || count64 != 0) count = count64;
  }
  if (point_offset < header_size) {
    return bad("offset to point data " + std::to_string(point_offset) +
               " lies inside the header");
  }
  if (count > static_cast<uint64_t>(options.max_points)) {
    return bad(std::to_string(count) + " points announced, more than the " +
               std::to_string(options.max_points) + " allowed");
  }
  if (point_offset > bytes.size() ||
      count > (bytes.size() - point_offset) / record_length) {
    return bad("the header announces " + std::to_string(count) + " points of " +
               std::to_string(record_length) + " bytes at offset " +
               std::to_string(point_offset) + ", but the file has " +
               std::to_string(bytes.size()) + " bytes");
  }
  double scale[3], offset[3];
  for (int a = 0; a < 3; ++a) {
    scale[a] = Get<double>(bytes, 131 + 8 * a);
    offset[a] = Get<double>(bytes, 155 + 8 * a);
    if (!std::isfinite(scale[a]) || scale[a] == 0 ||
        !std::isfinite(offset[a])) {
      return bad(std::string("scale or offset of ") + "xyz"[a] +
                 " is zero or not finite");
    }
  }
  const double unit = MetresPerUnit(options.unit);
  PointCloud out;
  out.positions.resize(count);
  std::vector<double> intensity(count), classification(count);
  const int rgb = kRgbOffset[format];
  std::vector<Eigen::Vector3f> colors;
  uint16_t max_color = 0;
  if (rgb >= 0) colors.resize(count);
  for (uint64_t i = 0; i < count; ++i) {
    const size_t at = point_offset + i * record_length;
    Eigen::Vector3d p;
    for (int a = 0; a < 3; ++a) {
      p[a] = (Get<int32_t>(bytes, at + 4 * a) * scale[a] + offset[a]) * unit;
    }
    if (!p.allFinite())
      return bad("point " + std::to_string(i) + " is not finite");
    out.positions[i] = p;
    intensity[i] = Get<uint16_t>(bytes, at + 12);
    classification[i] = format < 6 ? (Get<uint8_t>(bytes, at + 15) & 0x1F)
                                   : Get<uint8_t>(bytes, at + 16);
    if (rgb >= 0) {
      uint16_t c[3];
      for (int k = 0; k < 3; ++k) {
        c[k] = Get<uint16_t>(bytes, at + rgb + 2 * k);
        max_color = std::max(max_color, c[k]);
      }
      colors[i] = Eigen::Vector3f(c[0], c[1], c[2]);
    }
  }
  // Some writers store 8-bit colours in the 16-bit fields.
  const float color_scale = max_color <= 255 ? 255.f : 65535.f;
  for (Eigen::Vector3f& c : colors) c /= color_scale;
  out.colors = std::move(colors);
  out.scalars["intensity"] = std::move(intensity);
  out.scalars["classification"] = std::move(classification);
  *cloud = std::move(out);
  return Status::Ok();
}

}  // namespace plantkit
