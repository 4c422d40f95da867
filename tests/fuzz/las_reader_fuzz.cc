// LAS parser on arbitrary bytes: a Status, never a crash; a cloud it accepts
// is valid. Seeds: any small .las (the unit tests write formats 0-10).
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
  if (ParseLasCloud(bytes, "f.las", o, &c).ok() && !c.IsValid(&error))
    __builtin_trap();
  return 0;
}
