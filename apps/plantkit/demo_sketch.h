#ifndef PLANTKIT_APPS_PLANTKIT_DEMO_SKETCH_H_
#define PLANTKIT_APPS_PLANTKIT_DEMO_SKETCH_H_

// The sketch step of `plantkit demo`: the bundled Inkscape-style sketch of a
// young apple tree -> 3D skeleton (the seed's lift) -> branch mesh, and the
// same skeleton dressed by the canopy (summer leaves and fruits).

#include <functional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "plantkit/data_formats/status.h"

namespace plantkit {
namespace cli {

/// The dressed sketch's file name in the demo's output directory.
inline constexpr const char* kDemoSketchCanopyOutput =
    "sketch_apple_summer.glb";

/// Writes sketch_tree.json, sketch_tree.glb and kDemoSketchCanopyOutput
/// through `staged` (their final places are `out`), appends them to *written
/// and prints a summary to `log`; `textures` as the demo's --no-textures
/// says. The sketch is looked up like the demo's other bundled data; when
/// absent the step is skipped with a note (Ok).
Status DemoSketchStep(
    bool textures,
    const std::function<std::string(const std::string&)>& staged,
    const std::function<std::string(const std::string&)>& out,
    std::ostream& log,
    std::vector<std::pair<std::string, std::string>>* written);

}  // namespace cli
}  // namespace plantkit

#endif  // PLANTKIT_APPS_PLANTKIT_DEMO_SKETCH_H_
