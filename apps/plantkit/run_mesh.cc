// plantkit mesh INPUT -o OUT: branch geometry (optional internode
// segmentation by the species' law, pipe-model radii, B-spline axes,
// rotation-minimizing cross-sections, node bulges, tip postures) from a
// skeleton, written as GLB, glTF, OBJ or PLY.
//
// Every parameter is a flag and a key of the species file (key = flag name
// with underscores); the pipeline reads the file, the flags given override it.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_util.h"
#include "commands.h"
#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/data_formats/scene_io.h"
#include "plantkit/data_formats/species.h"
#include "plantkit/pipeline/plant_model.h"
#include "plantkit/reconstruct/read_plant.h"
#include "texture_flags.h"

namespace plantkit {
namespace cli {
namespace {

constexpr char kCommand[] = "mesh";

// Prefixes a status message with the file it is about.
Status About(const std::string& path, const Status& s) {
  if (s.ok() || s.message().rfind(path, 0) == 0) return s;
  return Status(s.code(), path + ": " + s.message());
}

// The flags of the command; an option pointer's count() says whether the
// user gave it (only given flags override the species file).
struct MeshFlags {
  std::string input, output, species_path, posture, tip, radii, segment;
  int vertical_division = 0, horizon_division = 0;
  double convex_ratio = 0.0, tip_cut_angle_deg = 0.0, taper = 0.0;
  bool merged = false, cap_trunk_base = true, texture_coordinates = true;
  bool cap_branch_bases = true;
  bool json_output = false;
  long long max_triangles = BranchMeshOptions().max_triangles;
  long max_nodes = InternodeSegmentationOptions().max_nodes;
  CLI::Option *o_posture, *o_vd, *o_hd, *o_cr, *o_tip, *o_cut, *o_merged,
      *o_cap, *o_uv, *o_radii, *o_taper, *o_segment, *o_cap_branches;
};

void AddFlags(CLI::App& app, MeshFlags* f) {
  const BranchMeshOptions defaults;
  app.add_option("INPUT", f->input, "plant file: " + ReadPlantExtensions())
      ->required();
  app.add_option("-o,--output", f->output,
                 "mesh file: .glb, .gltf, .obj or .ply")
      ->required();
  app.add_option("--species", f->species_path,
                 "species JSON (laws, branch-type colours, tip radii, "
                 "textures, the \"segmentation\" and \"meshing\" sections; "
                 "docs/species_format.md); default: the built-in apple");
  f->o_segment =
      app.add_option("--segment", f->segment,
                     "segment the axes into internodes first: none, equal, or "
                     "allometric (the species' internode_length law) "
                     "[default: the species' segmentation/mode, else none]")
          ->check(CLI::IsMember({"none", "equal", "allometric"}));
  f->o_posture =
      app.add_option("--posture", f->posture,
                     "bend (cubic B-spline through the nodes) or straight "
                     "(polyline) [default: bend]")
          ->check(CLI::IsMember({"bend", "straight"}));
  f->o_vd =
      app.add_option("--vertical-division", f->vertical_division,
                     "cross-sections per internode, >= 1 [default: " +
                         std::to_string(defaults.vertical_division) + "]");
  f->o_hd = app.add_option("--horizon-division", f->horizon_division,
                           "points per cross-section circle, >= 3 [default: " +
                               std::to_string(defaults.horizon_division) + "]");
  f->o_cr = app.add_option(
      "--convex-ratio", f->convex_ratio,
      "node bulge in [0, 1]: radius x (1 + ratio) at each node, raised-cosine "
      "profile over a quarter internode each side [default: 0.1]");
  f->o_tip = app.add_option("--tip", f->tip,
                            "tip posture: oblique (closed, obliquely cut cap) "
                            "or cuspidal (cone to a point) [default: oblique]")
                 ->check(CLI::IsMember({"oblique", "cuspidal"}));
  f->o_cut = app.add_option(
      "--tip-cut-angle-deg", f->tip_cut_angle_deg,
      "[deg] angle of the oblique tip cut, in [0, 80) [default: 30]");
  f->o_merged = app.add_flag(
      "--merged,!--no-merged", f->merged,
      "one mesh for the whole plant instead of one scene node per axis");
  f->o_cap =
      app.add_flag("--cap-trunk-base,!--no-cap-trunk-base", f->cap_trunk_base,
                   "close the base of the trunk [default: on]");
  f->o_cap_branches = app.add_flag(
      "--cap-branch-bases,!--no-cap-branch-bases", f->cap_branch_bases,
      "close each branch base with a cap inside its bearer (closed axes) "
      "[default: on]");
  f->o_uv = app.add_flag(
      "--texture-coordinates,!--no-texture-coordinates", f->texture_coordinates,
      "write UVs (u around, v along by the branch type's tiling or repeat) "
      "[default: on]");
  f->o_radii =
      app.add_option("--radii", f->radii,
                     "keep: keep the input radii, pipe model where missing; "
                     "pipe: recompute every radius with the pipe model from "
                     "the species' tip radii [default: keep]")
          ->check(CLI::IsMember({"keep", "pipe"}));
  f->o_taper = app.add_option(
      "--taper", f->taper,
      "[m per m] pipe model: radius growth toward the base along unbranched "
      "stretches, >= 0 [default: 0]");
  app.add_option("--max-triangles", f->max_triangles,
                 "output budget: most triangles the mesh may have")
      ->capture_default_str();
  app.add_option("--max-nodes", f->max_nodes,
                 "output budget: most nodes a segmentation may make")
      ->capture_default_str();
  app.add_flag("--json", f->json_output, "print a JSON summary to stdout");
}

// The given flags over the options the species file made.
Status ApplyFlags(const MeshFlags& f,
                  const Species& species,
                  const std::string& species_source,
                  PlantModelOptions* o) {
  BranchMeshOptions& m = o->mesh;
  if (f.o_posture->count()) FromString(f.posture, &m.posture);
  if (f.o_tip->count()) FromString(f.tip, &m.tip);
  if (f.o_vd->count()) m.vertical_division = f.vertical_division;
  if (f.o_hd->count()) m.horizon_division = f.horizon_division;
  if (f.o_cr->count()) m.convex_ratio = f.convex_ratio;
  if (f.o_cut->count()) m.tip_cut_angle_deg = f.tip_cut_angle_deg;
  if (f.o_merged->count()) m.merged = f.merged;
  if (f.o_cap->count()) m.cap_trunk_base = f.cap_trunk_base;
  if (f.o_cap_branches->count()) m.cap_branch_bases = f.cap_branch_bases;
  if (f.o_uv->count()) m.texture_coordinates = f.texture_coordinates;
  if (f.o_radii->count()) FromString(f.radii, &o->radii);
  if (f.o_taper->count()) o->pipe.taper = f.taper;
  m.max_triangles = f.max_triangles;
  o->segmentation.max_nodes = f.max_nodes;
  if (f.o_segment->count()) {
    o->segment = f.segment != "none";
    if (o->segment) FromString(f.segment, &o->segmentation.mode);
    if (o->segment && o->segmentation.mode == SegmentationMode::kAllometric &&
        !o->segmentation.law) {
      const Status s = SetInternodeLawFromSpecies(species, species_source, o);
      if (!s.ok()) return s;
    }
  }
  std::string error;
  if (!o->IsValid(&error))
    return Status::InvalidInput("invalid parameter: " + error);
  return Status::Ok();
}

int InternodeCount(const InternodeSegmentationSummary& s) {
  int n = 0;
  for (const AxisSegmentation& a : s.axes) n += a.internodes;
  return n;
}

void Report(const MeshFlags& f,
            const ReadPlantSummary& read,
            const PlantGraph& input,
            const Species& species,
            const PlantModelOptions& o,
            const PlantModelSummary& sum) {
  const BranchMeshSummary& mesh = sum.mesh;
  std::cerr << "plantkit mesh: " << sum.plant_radii.BriefReport() << "\n";
  for (const std::string& w : sum.plant_radii.warnings) {
    std::cerr << "plantkit mesh: warning: " << w << "\n";
  }
  std::cerr << f.input << ": " << read.format << ", " << input.size()
            << " nodes";
  if (sum.segmented) {
    std::cerr << " -> " << sum.segmentation.nodes << " ("
              << ToString(o.segmentation.mode) << " segmentation, "
              << InternodeCount(sum.segmentation) << " internodes)";
  }
  std::cerr << ", " << mesh.num_axes << " axes (" << sum.radii.num_assigned
            << " radii from the pipe model) -> " << f.output << ": "
            << mesh.num_scene_nodes << " scene node"
            << (mesh.num_scene_nodes == 1 ? "" : "s") << ", "
            << mesh.num_vertices << " vertices, " << mesh.num_triangles
            << " triangles (" << ToString(o.mesh.posture) << ", "
            << o.mesh.vertical_division << "x" << o.mesh.horizon_division
            << " divisions, " << ToString(o.mesh.tip) << " tips)\n";
  if (!f.json_output) return;
  nlohmann::json j;
  j["input"] = f.input;
  j["input_format"] = read.format;
  j["output"] = f.output;
  j["species"] = species.name;
  j["nodes"] = input.size();
  j["segment"] = sum.segmented ? ToString(o.segmentation.mode) : "none";
  if (sum.segmented) {
    j["segmented_nodes"] = sum.segmentation.nodes;
    j["internodes"] = InternodeCount(sum.segmentation);
  }
  j["axes"] = mesh.num_axes;
  j["meshed_axes"] = mesh.num_meshed_axes;
  j["radii_from_pipe_model"] = sum.radii.num_assigned;
  j["radii_measured"] = sum.plant_radii.measured;
  j["laterals_limited"] = sum.plant_radii.laterals_limited;
  j["units"] = read.units;
  j["units_assumed"] = !read.assumed_units.empty();
  j["scene_nodes"] = mesh.num_scene_nodes;
  j["vertices"] = mesh.num_vertices;
  j["triangles"] = mesh.num_triangles;
  j["posture"] = ToString(o.mesh.posture);
  j["vertical_division"] = o.mesh.vertical_division;
  j["horizon_division"] = o.mesh.horizon_division;
  j["convex_ratio"] = o.mesh.convex_ratio;
  j["tip"] = ToString(o.mesh.tip);
  j["tip_cut_angle_deg"] = o.mesh.tip_cut_angle_deg;
  j["merged"] = o.mesh.merged;
  j["cap_trunk_base"] = o.mesh.cap_trunk_base;
  j["cap_branch_bases"] = o.mesh.cap_branch_bases;
  j["texture_coordinates"] = o.mesh.texture_coordinates;
  j["radii"] = ToString(o.radii);
  j["taper"] = o.pipe.taper;
  j["mesh_seconds"] = mesh.seconds;
  j["textures"] = sum.textures.procedural + sum.textures.from_files;
  j["texture_bytes"] = sum.textures.bytes;
  std::cout << j.dump() << "\n";
}

}  // namespace

int RunMesh(int argc, char** argv) {
  CLI::App app(
      "Turn a skeleton into branch geometry: optional internode segmentation "
      "by the species' law, pipe-model radii where the input has none, one "
      "tube per axis along an interpolating cubic B-spline (bend) or the "
      "polyline (straight), cross-sections on rotation-minimizing frames, "
      "node bulges and oblique or cuspidal tips. Writes .glb, .gltf, .obj or "
      ".ply. Every option below can also be set in the species file "
      "(\"meshing\" and \"segmentation\" sections, key = flag name with "
      "underscores, e.g. \"vertical_division\": 6); flags override the file.",
      kCommand);
  MeshFlags f;
  AddFlags(app, &f);
  TextureFlags texture_flags;
  AddTextureFlags(app, &texture_flags);
  int exit_code = kExitOk;
  ReadPlantOptions read_options;
  SketchFlags sketch_flags;
  AddSketchOptions(app, &read_options, &sketch_flags);
  AddUnitOptions(app, &read_options);
  SceneWriteOptions write_options;
  AddObjUpOption(app, &write_options);
  if (!ParseArgs(app, argc, argv, &exit_code)) return exit_code;

  const std::string ext = FileExtension(f.output);
  if (ext != "glb" && ext != "gltf" && ext != "obj" && ext != "ply") {
    return Fail(kCommand,
                Status::InvalidInput(
                    f.output + ": unknown output extension (expected .glb, "
                               ".gltf, .obj or .ply)"));
  }

  // 1. Options: the species file, then the flags that were given.
  Species species = DefaultAppleSpecies();
  if (!f.species_path.empty()) {
    const Status s = ReadSpecies(f.species_path, &species);
    if (!s.ok()) return Fail(kCommand, About(f.species_path, s));
  }
  const std::string species_source =
      f.species_path.empty() ? std::string("built-in species") : f.species_path;
  PlantModelOptions options;
  Status status =
      PlantModelOptionsFromSpecies(species, species_source, &options);
  ApplyTextureFlags(texture_flags, f.output, &options);
  if (status.ok()) status = ApplyFlags(f, species, species_source, &options);
  if (!status.ok()) return Fail(kCommand, status);

  // 2. The plant.
  PlantGraph plant;
  ReadPlantSummary read_summary;
  status = FinishSketchOptions(sketch_flags, &read_options, &species);
  if (!status.ok()) return Fail(kCommand, status);
  status = ReadPlant(f.input, read_options, &plant, &read_summary);
  if (!status.ok()) return Fail(kCommand, About(f.input, status));
  ReportUnits(read_summary);

  // 3. The pipeline, with a progress bar on a terminal.
  int last_percent = -1;
  const bool progress_bar = ::isatty(STDERR_FILENO) != 0;
  if (progress_bar) {
    options.progress = [&last_percent](PlantModelStage, double fraction) {
      const int percent = static_cast<int>(fraction * 100.0);
      if (percent != last_percent) {
        last_percent = percent;
        std::fprintf(stderr, "\rmeshing %3d%%", percent);
      }
      return true;
    };
  }
  PlantModel model;
  PlantModelSummary summary;
  status = BuildPlantModel(plant, species, options, &model, &summary);
  if (progress_bar) std::fprintf(stderr, "\r");
  if (!status.ok()) return Fail(kCommand, About(f.input, status));

  // 4. The file, then what was done.
  model.scene.metadata["generator"] = "plantkit mesh";
  // The file name only: outputs must not reveal the user's directories.
  model.scene.metadata["source"] =
      std::filesystem::path(f.input).filename().string();
  model.scene.metadata["species"] = species.name;
  model.scene.metadata["source_units"] = read_summary.units;
  // OBJ and PLY keep no scene metadata: the generator line records the units.
  write_options.generator = "plantkit mesh; input " + read_summary.units;
  status = WriteScene(f.output, model.scene, write_options);
  if (!status.ok()) return Fail(kCommand, About(f.output, status));
  Report(f, read_summary, plant, species, options, summary);
  return kExitOk;
}

}  // namespace cli
}  // namespace plantkit
