// libFuzzer target for the dressing-file (.drf) reader.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "plantkit/data_formats/dressing_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  plantkit::DressingFile dressing;
  if (!plantkit::ParseDressingFile(text, "fuzz.drf", &dressing).ok()) return 0;
  const double ratio = dressing.DiameterPerLengthUnit();
  if (!(ratio > 0.0) || !std::isfinite(ratio)) __builtin_trap();
  return 0;
}
