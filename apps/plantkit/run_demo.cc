// plantkit demo: the main job on the bundled real digitized apple tree
// (agraf.mtg, OpenAlea). MTG -> PlantGraph -> skeleton files -> measured
// internodes -> fitted internode law + report -> species file -> pipe-model
// branch mesh -> GLB and OBJ; then the bundled young apple (a coarse digitizer
// sketch) segmented into internodes by the fitted law read back from the
// species file, and meshed the same way.
#include <sys/stat.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "cli_util.h"
#include "commands.h"
#include "demo_canopy.h"
#include "demo_cloud.h"
#include "demo_sketch.h"
#include "plantkit/data_formats/csv_table.h"
#include "plantkit/data_formats/mtg.h"
#include "plantkit/data_formats/output_staging.h"
#include "plantkit/data_formats/plant_graph_json.h"
#include "plantkit/data_formats/ply_skeleton.h"
#include "plantkit/data_formats/scene_io.h"
#include "plantkit/data_formats/species.h"
#include "plantkit/fitting/plant_law_fit.h"
#include "plantkit/pipeline/plant_model.h"
#include "plantkit/reconstruct/read_plant.h"

namespace plantkit {
namespace cli {
namespace {

bool FileExists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

// A bundled file: $PLANTKIT_DATA_DIR, then the source tree, then the install
// prefix.
std::string FindBundled(const std::string& name) {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("PLANTKIT_DATA_DIR")) dirs.push_back(env);
  dirs.push_back(PLANTKIT_SOURCE_DATA_DIR);
  dirs.push_back(PLANTKIT_INSTALL_DATA_DIR);
  for (const std::string& dir : dirs) {
    const std::string path = dir + "/" + name;
    if (FileExists(path)) return path;
  }
  return "";
}

Status MakeDirectories(const std::string& dir) {
  std::string partial;
  std::istringstream parts(dir);
  std::string part;
  if (!dir.empty() && dir[0] == '/') partial = "/";
  while (std::getline(parts, part, '/')) {
    if (part.empty()) continue;
    partial += part + "/";
    if (::mkdir(partial.c_str(), 0755) != 0 && errno != EEXIST) {
      return Status::IoError(dir + ": cannot create directory");
    }
  }
  return Status::Ok();
}

// Reads the species file the demo wrote, segments the bundled young apple
// with its internode law and meshes it; prints one line.
// `path` gives where to write an output now (its staging place), `out` where
// it ends up (for the list of outputs).
Status SegmentYoungApple(
    const std::string& species_path,
    bool textures,
    const std::function<std::string(const std::string&)>& path,
    const std::function<std::string(const std::string&)>& out,
    std::vector<std::pair<std::string, std::string>>* written) {
  const std::string input = FindBundled("young_apple.txt");
  if (input.empty())
    return Status::NotFound(
        "young_apple.txt not found (set PLANTKIT_DATA_DIR to the folder "
        "holding it)");
  Species species;
  Status s = ReadSpecies(species_path, &species);
  if (!s.ok()) return s;
  PlantModelOptions options;
  if (!(s = PlantModelOptionsFromSpecies(species, species_path, &options)).ok())
    return s;
  options.textures = textures;
  options.segment = true;
  options.segmentation.mode = SegmentationMode::kAllometric;
  if (!(s = SetInternodeLawFromSpecies(species, species_path, &options)).ok())
    return s;
  PlantGraph plant;
  if (!(s = ReadPlant(input, ReadPlantOptions(), &plant)).ok()) return s;
  PlantModel model;
  PlantModelSummary summary;
  if (!(s = BuildPlantModel(plant, species, options, &model, &summary)).ok())
    return s;
  model.scene.metadata["source"] = "young_apple.txt";
  if (!(s = WritePlantGraphJson(path("young_apple_internodes.json"),
                                model.plant))
           .ok())
    return s;
  if (!(s = WriteScene(path("young_apple.glb"), model.scene,
                       SceneWriteOptions()))
           .ok())
    return s;
  written->push_back({out("young_apple_internodes.json"),
                      "young apple segmented by the fitted law"});
  written->push_back({out("young_apple.glb"), "young apple branch mesh"});
  int internodes = 0;
  for (const AxisSegmentation& a : summary.segmentation.axes)
    internodes += a.internodes;
  std::cout << "  young apple (" << input.substr(input.rfind('/') + 1)
            << "): " << summary.segmentation.original_nodes
            << " digitized nodes -> " << internodes
            << " internodes by the fitted law, " << summary.mesh.num_triangles
            << " triangles\n";
  return Status::Ok();
}

}  // namespace

int RunDemo(int argc, char** argv) {
  CLI::App app{
      "Run the main job on the bundled digitized apple tree ('Braeburn', "
      "agraf.mtg): reconstruct the skeleton, measure its internodes, fit the "
      "internode-length law, and mesh its branches.",
      "demo"};
  std::string out_dir = "plantkit_demo";
  std::string input;
  bool no_textures = false;
  app.add_option("-o,--output", out_dir, "output directory (created)");
  app.add_flag("--no-textures", no_textures,
               "plain coloured materials instead of bark, leaf, petal and "
               "fruit images");
  app.add_option("--input", input,
                 "plant file to use instead of the bundled apple tree");
  int code = 0;
  if (!ParseArgs(app, argc, argv, &code)) return code;

  if (input.empty()) {
    input = FindBundled("agraf.mtg");
    if (input.empty()) {
      return Fail("demo", Status::NotFound(
                              "agraf.mtg not found (set PLANTKIT_DATA_DIR to "
                              "the folder holding it)"));
    }
  }
  // An empty -o used to mean "/" (every output written into the root).
  if (out_dir.find_first_not_of('/') == std::string::npos) {
    return Fail("demo", Status::InvalidInput(
                            "-o '" + out_dir +
                            "': give a directory for the outputs (not empty, "
                            "not /)"));
  }
  Status s = MakeDirectories(out_dir);
  if (!s.ok()) return Fail("demo", s);
  std::vector<std::pair<std::string, std::string>> written;
  const std::function<std::string(const std::string&)> out =
      [&](const std::string& name) { return out_dir + "/" + name; };
  // All outputs or none: each is written into a staging directory and moved
  // into out_dir only when every step succeeded.
  OutputStaging staging;
  std::map<std::string, std::string> staged_paths;
  for (const char* name :
       {"skeleton.json", "skeleton.ply", "skeleton.mtg", "internode_fit.json",
        "internode_fit_report.html", "internode_lengths.csv", "species.json",
        "branches.glb", "branches.obj", "young_apple_internodes.json",
        "young_apple.glb", "cloud_skeleton.json", "cloud_cylinders.txt",
        "cloud_branches.glb", "sketch_tree.json", "sketch_tree.glb",
        kDemoSketchCanopyOutput, kDemoCanopyOutputs[0],
        kDemoCanopyOutputs[1]}) {
    std::string staged_path;
    s = staging.Stage(out(name), &staged_path, {{}, {input}});
    if (!s.ok()) return Fail("demo", s);
    staged_paths[name] = staged_path;
  }
  const std::function<std::string(const std::string&)> staged =
      [&](const std::string& name) { return staged_paths.at(name); };

  // 1. Skeleton.
  PlantGraph plant;
  ReadPlantSummary read_summary;
  s = ReadPlant(input, ReadPlantOptions(), &plant, &read_summary);
  if (!s.ok()) return Fail("demo", s);
  std::cout << "plantkit demo: " << input << "\n"
            << "  skeleton: " << plant.size() << " nodes, "
            << plant.Axes().size() << " axes, max branch order "
            << plant.MaxBranchOrder() << ", total length " << std::fixed
            << std::setprecision(2) << plant.TotalLength() << " m\n";
  if ((s = WritePlantGraphJson(staged("skeleton.json"), plant)).ok())
    written.push_back({out("skeleton.json"), "skeleton (PlantGraph JSON)"});
  if (s.ok() && (s = WritePlySkeleton(staged("skeleton.ply"), plant)).ok())
    written.push_back({out("skeleton.ply"), "skeleton (PLY vertices + edges)"});
  if (s.ok() && (s = WriteMtg(staged("skeleton.mtg"), plant)).ok())
    written.push_back({out("skeleton.mtg"), "skeleton (MTG, XX YY ZZ in mm)"});
  if (!s.ok()) return Fail("demo", s);

  // 2. Internode lengths by rank from the axis top, and the seed's law fitted
  // to them.
  PlantLawFitOptions fit_options;
  fit_options.what = "internode-length";
  fit_options.report_path = staged("internode_fit_report.html");
  fit_options.fit_json_path = staged("internode_fit.json");
  PlantLawFitSummary fitted;
  if (!(s = FitPlantLaw(plant, fit_options, &fitted)).ok())
    return Fail("demo", s);
  const FitSummary& fit = fitted.fit;
  if (!fit.converged) {
    return Fail("demo", Status::Internal("internode law did not converge: " +
                                         fit.message));
  }
  if (!(s = WriteCsvTable(staged("internode_lengths.csv"), fitted.table)).ok())
    return Fail("demo", s);
  written.push_back({out("internode_lengths.csv"), "internode length by rank"});
  written.push_back({out("internode_fit.json"), "fitted internode law"});
  written.push_back({out("internode_fit_report.html"), "fit report"});
  std::cout << "  internode law (" << fit.n << " internodes): y["
            << fitted.law.file_y_unit << "] = " << std::defaultfloat
            << std::setprecision(4) << fit.parameters[0] << " x^2 + "
            << fit.parameters[1] << " x + " << fit.parameters[2]
            << ", R^2 = " << std::setprecision(3) << fit.r2 << "\n";

  Species species = DefaultAppleSpecies();
  species.name = "Malus domestica 'Braeburn' (fitted on agraf.mtg)";
  species.laws[fitted.role] = fitted.law;
  if (!(s = WriteSpecies(staged("species.json"), species)).ok())
    return Fail("demo", s);
  written.push_back({out("species.json"), "species file with the fitted law"});

  // 3. Branch geometry through the pipeline: pipe-model radii where the file
  // has no diameter, B-spline axes.
  PlantModelOptions model_options;
  if (!(s = PlantModelOptionsFromSpecies(species, out("species.json"),
                                         &model_options))
           .ok())
    return Fail("demo", s);
  model_options.textures = !no_textures;
  PlantModel model;
  PlantModelSummary model_summary;
  if (!(s = BuildPlantModel(plant, species, model_options, &model,
                            &model_summary))
           .ok())
    return Fail("demo", s);
  const BranchMeshSummary& mesh_summary = model_summary.mesh;
  Scene& scene = model.scene;
  // The file name only: outputs must not reveal the user's directories.
  scene.metadata["source"] = std::filesystem::path(input).filename().string();
  SceneWriteOptions write_options;
  for (const char* name : {"branches.glb", "branches.obj"}) {
    if (!(s = WriteScene(staged(name), scene, write_options)).ok())
      return Fail("demo", s);
  }
  written.push_back(
      {out("branches.glb"), "branch mesh (open in Blender or a browser)"});
  written.push_back({out("branches.obj"), "branch mesh (OBJ)"});
  written.push_back({out("branches.mtl"), "materials of the OBJ"});
  std::cout << "  branch mesh: " << mesh_summary.num_meshed_axes << " axes, "
            << scene.num_vertices() << " vertices, " << scene.num_triangles()
            << " triangles";
  if (model_summary.textures.materials > 0)
    std::cout << ", " << model_summary.textures.BriefReport();
  std::cout << "\n";

  // 3b. The canopy: the same tree with the bundled apple's organs, in flower
  // and in summer.
  if (!(s = DemoCanopyStep(plant, model_options, staged, out, std::cout,
                           &written))
           .ok())
    return Fail("demo", s);

  // 4. The fitted law drives another plant: the young apple's coarse axes
  // are segmented into internodes by the law read back from species.json.
  if (!(s = SegmentYoungApple(staged("species.json"), !no_textures, staged, out,
                              &written))
           .ok())
    return Fail("demo", s);

  // 5. The point-cloud path: a laser-scanned tree to the same skeleton type.
  if (!(s = DemoCloudStep(staged, out, std::cout, &written)).ok())
    return Fail("demo", s);
  // 6. The sketch path: strokes drawn in Inkscape to the same skeleton type.
  if (!(s = DemoSketchStep(!no_textures, staged, out, std::cout, &written))
           .ok())
    return Fail("demo", s);
  if (!(s = staging.Commit()).ok()) return Fail("demo", s);
  std::cout << "\nWrote:\n";
  for (const auto& [path, what] : written) {
    std::cout << "  " << path << "  (" << what << ")\n";
  }
  return kExitOk;
}

}  // namespace cli
}  // namespace plantkit
