// plantkit canopy SKELETON --species apple|S.json -o OUT: the plant dressed
// with leaves, buds, flowers and fruits by the species' organ templates,
// placement rules and season (pipeline/canopy_model.h), written as GLB,
// glTF, OBJ or PLY with each organ template stored once.
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_util.h"
#include "commands.h"
#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/data_formats/scene_io.h"
#include "plantkit/data_formats/species.h"
#include "plantkit/fitting/curve_fit.h"
#include "plantkit/fitting/plant_law_fit.h"
#include "plantkit/pipeline/canopy_model.h"
#include "plantkit/reconstruct/read_plant.h"
#include "texture_flags.h"

namespace plantkit {
namespace cli {
namespace {

constexpr char kCommand[] = "canopy";

Status About(const std::string& path, const Status& s) {
  if (s.ok() || s.message().rfind(path, 0) == 0) return s;
  return Status(s.code(), path + ": " + s.message());
}

nlohmann::json Summary(const std::string& input,
                       const std::string& output,
                       const Species& species,
                       const CanopyOptions& o,
                       const CanopyResult& r) {
  nlohmann::json j;
  j["input"] = input;
  j["output"] = output;
  j["species"] = species.name;
  j["season"] = r.season;
  j["seed"] = o.seed;
  j["organs"] = r.counts;
  long total = 0;
  for (const auto& [k, v] : r.counts) total += v;
  j["organs_total"] = total;
  j["textures"] = r.plant.textures.procedural + r.plant.textures.from_files +
                  r.textures.procedural + r.textures.from_files;
  j["texture_bytes"] = r.plant.textures.bytes + r.textures.bytes;
  j["leaves_by_law"] = r.placement.leaves_by_law;
  j["leaves_on_flat_axes"] = r.placement.leaves_to_optimize;
  j["axes"] = r.plant.mesh.num_axes;
  j["axes_carrying_organs"] = r.placement.axes_carrying;
  j["optimize"] = o.optimize;
  j["visibility_run"] = r.visibility_run;
  if (r.visibility_run) {
    j["visibility_before"] = r.visibility_before;
    j["visibility_after"] = r.visibility_after;
  } else {
    j["visibility_note"] = r.visibility_note;
  }
  j["organ_meshes"] = r.scene.pool_meshes;
  j["organ_triangles_stored"] = r.scene.stored_triangles;
  j["organ_triangles_drawn"] = r.scene.expanded_triangles;
  j["triangles"] = r.model.scene.num_triangles();
  j["instanced_triangles"] = r.model.scene.num_stored_triangles();
  j["placement_seconds"] = r.placement_seconds;
  j["visibility_seconds"] = r.visibility_seconds;
  return j;
}

// The leaf-inclination law of a FIT.json (`plantkit fit ... --model
// exp-decay`), y in the unit its y column ends in (_deg, _rad; else deg).
Status LawFromFitFile(const std::string& path, Law* law) {
  std::string text;
  Status s = ReadFileToString(path, &text);
  if (!s.ok()) return s;
  FitSummary fit;
  if (!(s = FitSummaryFromJson(text, path, &fit)).ok()) return s;
  if (!fit.converged)
    return Status::InvalidInput(path +
                                ": converged: false (the fit did not "
                                "converge; its law is not used)");
  std::string unit = "deg";
  const std::string& y = fit.y_name;
  if (y.size() > 4 && y.compare(y.size() - 4, 4, "_rad") == 0) unit = "rad";
  s = LawFromFit(fit.model, fit, "rank", unit, law);
  if (!s.ok()) return Status(s.code(), path + ": " + s.message());
  return Status::Ok();
}

}  // namespace

int RunCanopy(int argc, char** argv) {
  CLI::App app(
      "Dress a skeleton with organs: leaves, buds, flowers and fruits from "
      "the species' template library, placed on the branch types and "
      "internodes its rules name (all, top, a rank range; n per node; "
      "phyllotaxis), sized by its laws, leaves inclined by the "
      "leaf-inclination law on axes steeper than 45 deg and turned toward "
      "open sky on flatter ones, for the season asked. Each organ template "
      "is stored once and referenced by every organ node (docs/canopy.md).",
      kCommand);
  std::string input, output, species_name = "apple", season;
  uint64_t seed = 1;
  bool no_optimize = false, gpu_instancing = false, json_output = false;
  long max_organs = CanopyOptions().max_organs;
  int subdivisions = CanopyOptions().hemisphere_subdivisions;
  app.add_option("SKELETON", input, "plant file: " + ReadPlantExtensions())
      ->required();
  app.add_option("-o,--output", output, "scene file: .glb, .gltf, .obj or .ply")
      ->required();
  app.add_option("--species", species_name,
                 "bundled species name (apple) or a species JSON with "
                 "\"organs\" and \"seasons\" (docs/species_format.md)")
      ->capture_default_str();
  app.add_option("--season", season,
                 "season to dress (apple: spring, flowering, summer, "
                 "winter) [default: the species' default_season]");
  app.add_option("--seed", seed, "seed of template choice and size variation")
      ->capture_default_str();
  std::string inclination_fit;
  app.add_option("--leaf-inclination-fit", inclination_fit,
                 "FIT.json of 'plantkit fit' (leaf inclination by rank, e.g. "
                 "exp-decay) used instead of the species' leaf_inclination "
                 "law; y in the unit its y column ends in (_deg, _rad), "
                 "else degrees");
  app.add_flag("--no-optimize", no_optimize,
               "skip the maximum-visibility orientation of leaves on axes at "
               "45 deg or less");
  app.add_option("--hemisphere-subdivisions", subdivisions,
                 "visibility hemisphere subdivisions, in [0, 6]")
      ->capture_default_str();
  app.add_option("--max-organs", max_organs,
                 "output budget: most organs the rules may place")
      ->capture_default_str();
  app.add_flag("--gpu-instancing", gpu_instancing,
               "glTF/GLB: EXT_mesh_gpu_instancing for organs sharing a "
               "template (per-organ extras are then not kept)");
  app.add_flag("--json", json_output, "print a JSON summary to stdout");
  TextureFlags texture_flags;
  AddTextureFlags(app, &texture_flags);
  ReadPlantOptions read_options;
  SketchFlags sketch_flags;
  AddSketchOptions(app, &read_options, &sketch_flags);
  int exit_code = kExitOk;
  SceneWriteOptions write_options;
  AddObjUpOption(app, &write_options);
  if (!ParseArgs(app, argc, argv, &exit_code)) return exit_code;

  const std::string ext = FileExtension(output);
  if (ext != "glb" && ext != "gltf" && ext != "obj" && ext != "ply")
    return Fail(kCommand, Status::InvalidInput(
                              output + ": unknown output extension (expected "
                                       ".glb, .gltf, .obj or .ply)"));
  Species species;
  std::string species_source;
  Status status = LoadSpecies(species_name, &species, &species_source);
  if (!status.ok()) return Fail(kCommand, status);
  if (species.canopy.rules.empty())
    return Fail(kCommand,
                Status::InvalidInput(species_source +
                                     ": /organs/rules: none (the species "
                                     "defines no organ to place)"));
  if (!inclination_fit.empty()) {
    Law law;
    status = LawFromFitFile(inclination_fit, &law);
    if (!status.ok()) return Fail(kCommand, status);
    species.laws[kLeafInclinationLaw] = law;
  }
  CanopyOptions options;
  options.species_source = species_source;
  status =
      PlantModelOptionsFromSpecies(species, species_source, &options.plant);
  if (!status.ok()) return Fail(kCommand, status);
  ApplyTextureFlags(texture_flags, output, &options.plant);
  options.season = season;
  options.seed = seed;
  options.optimize = !no_optimize;
  options.max_organs = max_organs;
  options.hemisphere_subdivisions = subdivisions;

  PlantGraph plant;
  ReadPlantSummary read_summary;
  status = FinishSketchOptions(sketch_flags, &read_options, &species);
  if (!status.ok()) return Fail(kCommand, status);
  status = ReadPlant(input, read_options, &plant, &read_summary);
  if (!status.ok()) return Fail(kCommand, About(input, status));

  CanopyResult result;
  status = BuildCanopy(plant, species, options, &result);
  // Species errors already name the species file; others are the plant's.
  if (!status.ok())
    return Fail(kCommand, status.message().rfind(species_source, 0) == 0
                              ? status
                              : About(input, status));

  Scene& scene = result.model.scene;
  scene.metadata["generator"] = "plantkit canopy";
  scene.metadata["source"] = std::filesystem::path(input).filename().string();
  scene.metadata["species"] = species.name;
  write_options.generator = "plantkit canopy";
  write_options.gpu_instancing = gpu_instancing;
  status = WriteScene(output, scene, write_options);
  if (!status.ok()) return Fail(kCommand, About(output, status));
  std::cerr << input << ": " << read_summary.format << ", " << plant.size()
            << " nodes -> " << output << ": " << result.BriefReport() << "\n";
  if (json_output)
    std::cout << Summary(input, output, species, options, result).dump()
              << "\n";
  return kExitOk;
}

}  // namespace cli
}  // namespace plantkit
