// XYZ, PLY and PCD parsers on arbitrary bytes: a Status, never a crash.
#include <cstddef>
#include <cstdint>
#include <string>

#include "plantkit/data_formats/point_cloud_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace plantkit;
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  PointCloudReadOptions o;
  o.max_points = 100000;
  PointCloud c;
  std::string error;
  if (ParseXyzCloud(bytes, "f.xyz", o, &c).ok() && !c.IsValid(&error))
    __builtin_trap();
  if (ParsePlyCloud(bytes, "f.ply", o, &c).ok() && !c.IsValid(&error))
    __builtin_trap();
  if (ParsePcdCloud(bytes, "f.pcd", o, &c).ok() && !c.IsValid(&error))
    __builtin_trap();
  return 0;
}
