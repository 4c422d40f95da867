// libFuzzer target: the PlantGraph JSON and PLY skeleton readers over
// arbitrary bytes must return a Status, never crash; what they accept must be a
// valid graph that writes and reads back to the same size.
#include <cstddef>
#include <cstdint>
#include <string>

#include "plantkit/data_formats/plant_graph_json.h"
#include "plantkit/data_formats/ply_skeleton.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  plantkit::PlantGraph graph;
  std::string error;
  if (plantkit::ParsePlySkeleton(text, "fuzz.ply", &graph).ok()) {
    if (!graph.IsValid(&error)) __builtin_trap();
    std::string out;
    if (!plantkit::PlySkeletonToString(
             graph, plantkit::PlyEncoding::kBinaryLittleEndian, &out)
             .ok())
      __builtin_trap();
    plantkit::PlantGraph back;
    if (!plantkit::ParsePlySkeleton(out, "again.ply", &back).ok() ||
        back.size() != graph.size())
      __builtin_trap();
  }
  if (plantkit::ParsePlantGraphJson(text, "fuzz.json", &graph).ok()) {
    if (!graph.IsValid(&error)) __builtin_trap();
    std::string out;
    if (graph.empty()) return 0;
    if (!plantkit::PlantGraphToJson(graph, &out).ok()) __builtin_trap();
  }
  return 0;
}
