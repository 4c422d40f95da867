// QSM cylinder tables (TreeQSM text, SimpleForest CSV) on arbitrary bytes: a
// Status, never a crash; accepted tables convert to a valid skeleton or a
// Status.
#include <cstddef>
#include <cstdint>
#include <string>

#include "plantkit/data_formats/qsm_cylinders.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace plantkit;
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<QsmCylinder> cylinders;
  if (!ParseQsmCylinders(text, "f.txt", &cylinders).ok()) return 0;
  PlantGraph g;
  std::string error;
  if (PlantGraphFromCylinders(cylinders, &g).ok() && !g.IsValid(&error))
    __builtin_trap();
  ComputeQsmFigures(cylinders);
  return 0;
}
