// plantkit mesh INPUT -o OUT: branch geometry (pipe-model radii, B-spline
// axes, rotation-minimizing cross-sections, node bulges, tip postures) from a
// skeleton, written as GLB, glTF, OBJ or PLY.
//
// Every meshing parameter is a flag and a key of the species file's `meshing`
// section (key = flag name with underscores); flags override the file.
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_util.h"
#include "commands.h"
#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/data_formats/scene_io.h"
#include "plantkit/data_formats/species_parameters.h"
#include "plantkit/modeling/branch_mesh.h"
#include "plantkit/modeling/pipe_model_radii.h"
#include "plantkit/reconstruct/read_plant.h"

namespace plantkit {
namespace cli {
namespace {

constexpr char kCommand[] = "mesh";

// Prefixes a status message with the file it is about.
Status About(const std::string& path, const Status& s) {
  if (s.ok() || s.message().rfind(path, 0) == 0) return s;
  return Status(s.code(), path + ": " + s.message());
}

}  // namespace

int RunMesh(int argc, char** argv) {
  CLI::App app(
      "Turn a skeleton into branch geometry: pipe-model radii where the input "
      "has none, one tube per axis along an interpolating cubic B-spline "
      "(bend) or the polyline (straight), cross-sections on rotation-"
      "minimizing frames, node bulges and oblique or cuspidal tips. Writes "
      ".glb, .gltf, .obj or .ply. Every option below can also be set in the "
      "species file's \"meshing\" section (key = flag name with underscores, "
      "e.g. \"vertical_division\": 6); flags override the file.",
      kCommand);
  std::string input;
  std::string output;
  std::string species_path;
  std::string posture;
  std::string tip;
  std::string radii = "keep";
  int vertical_division = 0;
  int horizon_division = 0;
  double convex_ratio = 0.0;
  double tip_cut_angle_deg = 0.0;
  double taper = 0.0;
  bool merged = false;
  bool cap_trunk_base = true;
  bool texture_coordinates = true;
  bool json_output = false;
  const BranchMeshOptions defaults;

  app.add_option("INPUT", input, "plant file: " + ReadPlantExtensions())
      ->required();
  app.add_option("-o,--output", output, "mesh file: .glb, .gltf, .obj or .ply")
      ->required();
  app.add_option("--species", species_path,
                 "species JSON (branch-type colours, tip radii, textures and "
                 "the \"meshing\" section); default: the built-in apple");
  CLI::Option* o_posture =
      app.add_option("--posture", posture,
                     "bend (cubic B-spline through the nodes) or straight "
                     "(polyline) [default: bend]")
          ->check(CLI::IsMember({"bend", "straight"}));
  CLI::Option* o_vd =
      app.add_option("--vertical-division", vertical_division,
                     "cross-sections per internode, >= 1 [default: " +
                         std::to_string(defaults.vertical_division) + "]");
  CLI::Option* o_hd =
      app.add_option("--horizon-division", horizon_division,
                     "points per cross-section circle, >= 3 [default: " +
                         std::to_string(defaults.horizon_division) + "]");
  CLI::Option* o_cr = app.add_option(
      "--convex-ratio", convex_ratio,
      "node bulge in [0, 1]: radius x (1 + ratio) at each node, raised-cosine "
      "profile over a quarter internode each side [default: 0.1]");
  CLI::Option* o_tip =
      app.add_option("--tip", tip,
                     "tip posture: oblique (closed, obliquely cut cap) or "
                     "cuspidal (cone to a point) [default: oblique]")
          ->check(CLI::IsMember({"oblique", "cuspidal"}));
  CLI::Option* o_cut = app.add_option(
      "--tip-cut-angle-deg", tip_cut_angle_deg,
      "[deg] angle of the oblique tip cut, in [0, 80) [default: 30]");
  CLI::Option* o_merged = app.add_flag(
      "--merged,!--no-merged", merged,
      "one mesh for the whole plant instead of one scene node per axis");
  CLI::Option* o_cap =
      app.add_flag("--cap-trunk-base,!--no-cap-trunk-base", cap_trunk_base,
                   "close the base of the trunk [default: on]");
  CLI::Option* o_uv = app.add_flag(
      "--texture-coordinates,!--no-texture-coordinates", texture_coordinates,
      "write UVs (u around, v along by the branch type's tiling or repeat) "
      "[default: on]");
  CLI::Option* o_radii =
      app.add_option("--radii", radii,
                     "keep: keep the input radii, pipe model where missing; "
                     "pipe: recompute every radius with the pipe model from "
                     "the species' tip radii [default: keep]")
          ->check(CLI::IsMember({"keep", "pipe"}));
  CLI::Option* o_taper = app.add_option(
      "--taper", taper,
      "[m per m] pipe model: radius growth toward the base along unbranched "
      "stretches, >= 0 [default: 0]");
  app.add_flag("--json", json_output, "print a JSON summary to stdout");

  int exit_code = kExitOk;
  if (!ParseArgs(app, argc, argv, &exit_code)) return exit_code;

  const std::string ext = FileExtension(output);
  if (ext != "glb" && ext != "gltf" && ext != "obj" && ext != "ply") {
    return Fail(kCommand,
                Status::InvalidInput(
                    output + ": unknown output extension (expected .glb, "
                             ".gltf, .obj or .ply)"));
  }

  SpeciesParameters species = DefaultAppleSpecies();
  if (!species_path.empty()) {
    const Status s = ReadSpeciesParameters(species_path, &species);
    if (!s.ok()) return Fail(kCommand, About(species_path, s));
  }
  const std::string species_source =
      species_path.empty() ? std::string("built-in species") : species_path;

  // Options: defaults, then the species file, then the flags that were given.
  BranchMeshOptions options;
  Status status = BranchMeshOptionsFromSpecies(species, &options);
  if (!status.ok()) {
    return Fail(kCommand, Status(status.code(),
                                 species_source + ": " + status.message()));
  }
  PipeModelOptions pipe = PipeModelOptions::FromSpecies(species);
  auto it = species.meshing_strings.find("radii");
  if (it != species.meshing_strings.end()) {
    if (it->second != "keep" && it->second != "pipe") {
      return Fail(kCommand, Status::InvalidInput(
                                species_source + ": field 'meshing/radii': '" +
                                it->second + "' (must be keep or pipe)"));
    }
    if (o_radii->count() == 0) radii = it->second;
  }
  auto taper_it = species.meshing.find("taper");
  if (taper_it != species.meshing.end()) pipe.taper = taper_it->second;
  if (o_posture->count()) FromString(posture, &options.posture);
  if (o_tip->count()) FromString(tip, &options.tip);
  if (o_vd->count()) options.vertical_division = vertical_division;
  if (o_hd->count()) options.horizon_division = horizon_division;
  if (o_cr->count()) options.convex_ratio = convex_ratio;
  if (o_cut->count()) options.tip_cut_angle_deg = tip_cut_angle_deg;
  if (o_merged->count()) options.merged = merged;
  if (o_cap->count()) options.cap_trunk_base = cap_trunk_base;
  if (o_uv->count()) options.texture_coordinates = texture_coordinates;
  if (o_taper->count()) pipe.taper = taper;
  std::string error;
  if (!options.IsValid(&error)) {
    return Fail(kCommand,
                Status::InvalidInput("invalid meshing parameter: " + error));
  }
  pipe.keep_measured_radii = radii == "keep";
  if (!pipe.IsValid(&error)) {
    return Fail(kCommand,
                Status::InvalidInput("invalid pipe-model parameter: " + error));
  }

  PlantGraph plant;
  ReadPlantSummary read_summary;
  status = ReadPlant(input, ReadPlantOptions(), &plant, &read_summary);
  if (!status.ok()) return Fail(kCommand, About(input, status));
  if (plant.empty()) {
    return Fail(kCommand,
                Status::InvalidInput(input + ": the plant has no node"));
  }
  // Radii: the pipe model wherever a radius is missing (or everywhere with
  // --radii pipe), with the species' tip radii and the taper.
  const PipeModelSummary pipe_summary = AssignPipeModelRadii(pipe, &plant);

  const bool progress_bar = ::isatty(STDERR_FILENO) != 0;
  int last_percent = -1;
  if (progress_bar) {
    options.progress = [&last_percent](double fraction) {
      const int percent = static_cast<int>(fraction * 100.0);
      if (percent != last_percent) {
        last_percent = percent;
        std::fprintf(stderr, "\rmeshing %3d%%", percent);
      }
      return true;
    };
  }
  Scene scene;
  BranchMeshSummary summary;
  status = BuildBranchMesh(plant, species, options, &scene, &summary);
  if (progress_bar) std::fprintf(stderr, "\r");
  if (!status.ok()) return Fail(kCommand, About(input, status));
  if (summary.num_triangles == 0) {
    return Fail(kCommand,
                Status::InvalidInput(input + ": no internode to mesh (" +
                                     std::to_string(plant.size()) +
                                     " node(s), all axes without length)"));
  }
  scene.metadata["generator"] = "plantkit mesh";
  scene.metadata["source"] = input;
  scene.metadata["species"] = species.name;

  SceneWriteOptions write_options;
  write_options.generator = "plantkit mesh";
  status = WriteScene(output, scene, write_options);
  if (!status.ok()) return Fail(kCommand, About(output, status));

  std::cerr << input << ": " << read_summary.format << ", " << plant.size()
            << " nodes, " << summary.num_axes << " axes ("
            << pipe_summary.num_assigned << " radii from the pipe model) -> "
            << output << ": " << summary.num_scene_nodes << " scene node"
            << (summary.num_scene_nodes == 1 ? "" : "s") << ", "
            << summary.num_vertices << " vertices, " << summary.num_triangles
            << " triangles (" << ToString(options.posture) << ", "
            << options.vertical_division << "x" << options.horizon_division
            << " divisions, " << ToString(options.tip) << " tips)\n";
  if (json_output) {
    nlohmann::json j;
    j["input"] = input;
    j["input_format"] = read_summary.format;
    j["output"] = output;
    j["species"] = species.name;
    j["nodes"] = plant.size();
    j["axes"] = summary.num_axes;
    j["meshed_axes"] = summary.num_meshed_axes;
    j["radii_from_pipe_model"] = pipe_summary.num_assigned;
    j["scene_nodes"] = summary.num_scene_nodes;
    j["vertices"] = summary.num_vertices;
    j["triangles"] = summary.num_triangles;
    j["posture"] = ToString(options.posture);
    j["vertical_division"] = options.vertical_division;
    j["horizon_division"] = options.horizon_division;
    j["convex_ratio"] = options.convex_ratio;
    j["tip"] = ToString(options.tip);
    j["tip_cut_angle_deg"] = options.tip_cut_angle_deg;
    j["merged"] = options.merged;
    j["cap_trunk_base"] = options.cap_trunk_base;
    j["texture_coordinates"] = options.texture_coordinates;
    j["radii"] = radii;
    j["taper"] = pipe.taper;
    j["mesh_seconds"] = summary.seconds;
    std::cout << j.dump() << "\n";
  }
  return kExitOk;
}

}  // namespace cli
}  // namespace plantkit
