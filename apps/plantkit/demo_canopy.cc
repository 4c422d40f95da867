#include "demo_canopy.h"

#include "cli_util.h"
#include "plantkit/data_formats/scene_io.h"
#include "plantkit/data_formats/species.h"
#include "plantkit/pipeline/canopy_model.h"

namespace plantkit {
namespace cli {

const char* const kDemoCanopyOutputs[2] = {"apple_flowering.glb",
                                           "apple_summer.glb"};

Status DemoCanopyStep(
    const PlantGraph& plant,
    const PlantModelOptions& plant_options,
    const std::function<std::string(const std::string&)>& staged,
    const std::function<std::string(const std::string&)>& out,
    std::ostream& log,
    std::vector<std::pair<std::string, std::string>>* written) {
  const std::string species_path = FindBundledData("species/apple.json");
  if (species_path.empty()) {
    log << "  canopy: species/apple.json not found, step skipped\n";
    return Status::Ok();
  }
  Species species;
  Status s = ReadSpecies(species_path, &species);
  if (!s.ok()) return s;
  const char* seasons[2] = {"flowering", "summer"};
  for (int k = 0; k < 2; ++k) {
    CanopyOptions options;
    options.plant = plant_options;
    options.plant.progress = nullptr;
    options.season = seasons[k];
    options.species_source = "species/apple.json";
    CanopyResult result;
    if (!(s = BuildCanopy(plant, species, options, &result)).ok()) return s;
    result.model.scene.metadata["species"] = species.name;
    if (!(s = WriteScene(staged(kDemoCanopyOutputs[k]), result.model.scene))
             .ok())
      return s;
    log << "  canopy " << result.BriefReport() << "\n";
    written->push_back({out(kDemoCanopyOutputs[k]),
                        std::string("apple tree with organs, ") + seasons[k] +
                            " (branches, leaves, " +
                            (k == 0 ? "flowers" : "fruits") + ")"});
  }
  return Status::Ok();
}

}  // namespace cli
}  // namespace plantkit
