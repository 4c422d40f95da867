#include "demo_canopy.h"

#include "cli_util.h"
#include "plantkit/data_formats/scene_io.h"
#include "plantkit/data_formats/species.h"
#include "plantkit/pipeline/canopy_model.h"

// Light figures (STAR over the turtle sky) when the light analysis is built.
#if __has_include("plantkit/pipeline/light_analysis.h")
#include "plantkit/pipeline/light_analysis.h"
#define PLANTKIT_DEMO_LIGHT 1
#else
#define PLANTKIT_DEMO_LIGHT 0
#endif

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
    log << "  canopy " << result.BriefReport();
    if (result.textures.materials > 0)
      log << "; organ " << result.textures.BriefReport();
    log << "\n";
#if PLANTKIT_DEMO_LIGHT
    {
      // STAR of the dressed tree as written (its leaves already oriented).
      std::vector<SceneLeaf> leaves;
      std::vector<Eigen::Vector3d> points;
      LightAnalysisOptions light;
      light.optimize = false;
      LightAnalysis a;
      // The skeleton the canopy pass used places the hemisphere (a GLB
      // read back has only its branch mesh for that).
      for (const PlantNode& n : result.model.plant.nodes())
        points.push_back(n.position);
      if (LeavesFromScene(result.model.scene, kDemoCanopyOutputs[k], &leaves,
                          nullptr)
              .ok() &&
          AnalyzeLight(std::move(leaves), points, light, &a).ok()) {
        log << "    light: " << a.visibility.total_before
            << " leaf-sky visibilities, STAR " << a.before.mean_star
            << " (turtle sky, " << a.before.total_leaf_area
            << " m2 of leaves)\n";
      }
    }
#endif
    written->push_back({out(kDemoCanopyOutputs[k]),
                        std::string("apple tree with organs, ") + seasons[k] +
                            " (branches, leaves, " +
                            (k == 0 ? "flowers" : "fruits") + ")"});
  }
  return Status::Ok();
}

}  // namespace cli
}  // namespace plantkit
