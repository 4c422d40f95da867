#ifndef PLANTKIT_APPS_PLANTKIT_DEMO_CANOPY_H_
#define PLANTKIT_APPS_PLANTKIT_DEMO_CANOPY_H_

// The canopy step of `plantkit demo`: the digitized apple tree dressed with
// the bundled apple species' organs for the flowering and summer seasons.

#include <functional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "plantkit/data_formats/plant_graph.h"
#include "plantkit/data_formats/status.h"
#include "plantkit/pipeline/plant_model.h"

namespace plantkit {
namespace cli {

/// Output names the step writes (to stage beforehand).
extern const char* const kDemoCanopyOutputs[2];

/// Writes apple_flowering.glb and apple_summer.glb through `staged` (final
/// places `out`) from `plant` meshed with `plant_options`, appends them to
/// *written and prints organ counts and visibility figures to `log`. Skipped
/// with a note (Ok) when the bundled species is absent.
Status DemoCanopyStep(
    const PlantGraph& plant,
    const PlantModelOptions& plant_options,
    const std::function<std::string(const std::string&)>& staged,
    const std::function<std::string(const std::string&)>& out,
    std::ostream& log,
    std::vector<std::pair<std::string, std::string>>* written);

}  // namespace cli
}  // namespace plantkit

#endif  // PLANTKIT_APPS_PLANTKIT_DEMO_CANOPY_H_
