#include "demo_sketch.h"

#include <iomanip>

#include "cli_util.h"
#include "plantkit/data_formats/plant_graph_json.h"
#include "plantkit/data_formats/scene_io.h"
#include "plantkit/data_formats/species.h"
#include "plantkit/pipeline/canopy_model.h"
#include "plantkit/pipeline/plant_model.h"
#include "plantkit/reconstruct/read_plant.h"

namespace plantkit {
namespace cli {

Status DemoSketchStep(
    bool textures,
    const std::function<std::string(const std::string&)>& staged,
    const std::function<std::string(const std::string&)>& out,
    std::ostream& log,
    std::vector<std::pair<std::string, std::string>>* written) {
  const std::string sketch_path = FindBundledData("young_apple_sketch.svg");
  if (sketch_path.empty()) {
    log << "  sketch: young_apple_sketch.svg not found, step skipped\n";
    return Status::Ok();
  }
  PlantGraph tree;
  ReadPlantSummary read;
  Status s = ReadPlant(sketch_path, ReadPlantOptions(), &tree, &read);
  if (!s.ok()) return s;
  const Species species = DefaultAppleSpecies();
  PlantModelOptions options;
  if (!(s = PlantModelOptionsFromSpecies(species, "default species", &options))
           .ok())
    return s;
  options.segment = false;
  PlantModel model;
  PlantModelSummary summary;
  if (!(s = BuildPlantModel(tree, species, options, &model, &summary)).ok())
    return s;
  log << "  sketch young_apple_sketch.svg: " << read.sketch.strokes
      << " strokes -> " << tree.Axes().size() << " axes, "
      << read.lift.rotated_branches << " branches spread around their bearers, "
      << std::fixed << std::setprecision(2) << tree.TotalLength()
      << " m of skeleton, " << model.scene.num_triangles() << " triangles\n"
      << std::defaultfloat;
  if (!(s = WritePlantGraphJson(staged("sketch_tree.json"), tree)).ok())
    return s;
  written->push_back(
      {out("sketch_tree.json"), "3D skeleton lifted from the sketch"});
  model.scene.metadata["source"] = "young_apple_sketch.svg";
  if (!(s = WriteScene(staged("sketch_tree.glb"), model.scene,
                       SceneWriteOptions()))
           .ok())
    return s;
  written->push_back(
      {out("sketch_tree.glb"), "branch mesh of the sketched tree"});

  // The sketched skeleton dressed as a measured one is: the bundled apple's
  // summer leaves and fruits on the sketch's own nodes (the branch mesh is
  // the one of sketch_tree.glb).
  const std::string species_path = FindBundledData("species/apple.json");
  if (species_path.empty()) {
    log << "  sketch canopy: species/apple.json not found, skipped\n";
    return Status::Ok();
  }
  Species apple;
  if (!(s = ReadSpecies(species_path, &apple)).ok()) return s;
  CanopyOptions canopy;
  if (!(s = PlantModelOptionsFromSpecies(apple, "species/apple.json",
                                         &canopy.plant))
           .ok())
    return s;
  canopy.plant.segment = false;
  canopy.plant.textures = textures;
  canopy.plant.progress = nullptr;
  canopy.season = "summer";
  canopy.species_source = "species/apple.json";
  CanopyResult result;
  if (!(s = BuildCanopy(tree, apple, canopy, &result)).ok()) return s;
  result.model.scene.metadata["source"] = "young_apple_sketch.svg";
  result.model.scene.metadata["species"] = apple.name;
  if (!(s = WriteScene(staged(kDemoSketchCanopyOutput), result.model.scene))
           .ok())
    return s;
  log << "  sketch canopy " << result.BriefReport() << "\n";
  written->push_back({out(kDemoSketchCanopyOutput),
                      "sketched tree with the apple's summer leaves and "
                      "fruits"});
  return Status::Ok();
}

}  // namespace cli
}  // namespace plantkit
