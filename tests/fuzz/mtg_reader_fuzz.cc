// libFuzzer target for the MTG reader and the PlantFrame reconstruction:
// any byte string must give Ok or InvalidInput, never a crash, a hang or a
// sanitizer report. Ok documents are also written back and re-read.
#include <cstddef>
#include <cstdint>
#include <string>

#include "plantkit/data_formats/mtg.h"
#include "plantkit/reconstruct/plant_from_mtg.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  plantkit::MtgDocument doc;
  const plantkit::Status status = plantkit::ParseMtg(text, "fuzz.mtg", &doc);
  if (!status.ok()) {
    if (status.code() != plantkit::StatusCode::kInvalidInput) __builtin_trap();
    return 0;
  }
  plantkit::PlantGraph graph;
  plantkit::PlantFromMtgSummary summary;
  plantkit::PlantFromMtgOptions options;
  options.keep_unplaced_axes = (size % 2) == 0;
  if (!plantkit::PlantGraphFromMtg(doc, options, &graph, &summary).ok()) {
    return 0;
  }
  std::string why;
  if (!graph.IsValid(&why)) __builtin_trap();
  // What we write must read back.
  const std::string written = plantkit::MtgToString(graph);
  plantkit::MtgDocument again;
  if (!plantkit::ParseMtg(written, "written.mtg", &again).ok()) {
    __builtin_trap();
  }
  return 0;
}
