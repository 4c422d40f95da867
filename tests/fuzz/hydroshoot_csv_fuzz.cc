// libFuzzer target: the HydroShoot digitizing CSV reader over arbitrary bytes
// must return a Status, never crash or hang, and a file it accepts must give
// one valid tree whose leaves sit on live nodes.
#include <cstddef>
#include <cstdint>
#include <string>

#include "plantkit/reconstruct/plant_from_hydroshoot.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  (void)plantkit::LooksLikeHydroShootCsv(text);
  plantkit::PlantGraph graph;
  const plantkit::Status status = plantkit::ParseHydroShootCsv(
      text, "fuzz.csv", plantkit::PlantFromHydroShootOptions(), &graph);
  if (!status.ok()) return 0;
  std::string error;
  if (!graph.IsValid(&error)) __builtin_trap();
  return 0;
}
