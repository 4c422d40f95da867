// libFuzzer target: the SVG and JSON sketch readers, the stroke joining and the
// 3D lift over arbitrary bytes must return a Status, never crash or hang, and
// a sketch they accept must give one valid tree.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "plantkit/reconstruct/sketch_skeleton.h"
#include "plantkit/reconstruct/sketch_strokes.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  plantkit::SketchReadOptions options;
  options.scale = 0.01;
  options.max_points =
      100000;  // keeps each run fast; the bound itself is tested
  for (bool svg : {true, false}) {
    std::vector<plantkit::SketchStroke> strokes;
    const plantkit::Status read =
        svg ? plantkit::ParseSvgSketch(text, "fuzz.svg", options, &strokes)
            : plantkit::ParseJsonSketch(text, "fuzz.sketch.json", options,
                                        &strokes);
    if (!read.ok()) continue;
    plantkit::PlantGraph graph;
    if (!plantkit::SkeletonFromStrokes(
             strokes, "fuzz", plantkit::SketchSkeletonOptions(), &graph)
             .ok())
      continue;
    if (!plantkit::LiftSketchSkeleton(plantkit::LiftOptions(), &graph).ok())
      __builtin_trap();
    std::string error;
    if (!graph.IsValid(&error)) __builtin_trap();
  }
  return 0;
}
