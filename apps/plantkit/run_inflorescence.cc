// plantkit inflorescence SPEC.json | --preset NAME | --list-presets -o OUT.glb
// Many flowers on a branch in a botanical pattern (raceme, umbel, cyme, ...),
// flowers chosen by age from several flower models.
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_util.h"
#include "commands.h"
#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/data_formats/scene_io.h"
#include "plantkit/modeling/inflorescence/inflorescence_model.h"
#include "plantkit/modeling/inflorescence/inflorescence_spec.h"

namespace plantkit {
namespace cli {
namespace {
constexpr char kCommand[] = "inflorescence";
}  // namespace

int RunInflorescence(int argc, char** argv) {
  CLI::App app(
      "Build an inflorescence: flowers on an axis in a botanical pattern, from "
      "a spec file (JSON) "
      "or a preset (raceme, spike, umbel, corymb, dichasium, drepanium, "
      "compound-raceme, "
      "compound-umbel and every type of Bell's list; --list-presets). Flower "
      "models (files of "
      "'plantkit flower') are assigned by blooming order: the oldest at the "
      "bottom or outside of "
      "indeterminate patterns, at the top or centre of determinate ones.",
      kCommand);
  std::string spec_path, preset, output;
  std::vector<std::string> flowers;
  double time = -1.0;
  bool list = false, json_output = false, gpu_instancing = false;
  inflorescence::InflorescenceOptions options;
  app.add_option("SPEC", spec_path, "inflorescence spec (.json)");
  app.add_option("--preset", preset, "a named pattern instead of a spec");
  app.add_flag("--list-presets", list, "print the presets and exit");
  app.add_option(
      "--flower", flowers,
      "flower description files in ascending age (bud, open, old); repeatable; "
      "overrides the spec's \"flowers\"");
  app.add_option("--time", time,
                 "developmental time in [0, 1] (0 all buds, 1 all old)");
  app.add_option("-o,--output", output, "mesh: .glb, .gltf, .obj or .ply");
  app.add_option("--max-flowers", options.max_flowers,
                 "refuse patterns with more flowers [default: 100000]");
  app.add_flag("--gpu-instancing", gpu_instancing,
               "glTF/GLB: flowers of one template as one node with "
               "EXT_mesh_gpu_instancing (their per-flower extras are not "
               "kept)");
  app.add_flag("--json", json_output, "print a JSON summary to stdout");
  int exit_code = kExitOk;
  SceneWriteOptions write;
  AddObjUpOption(app, &write);
  if (!ParseArgs(app, argc, argv, &exit_code)) return exit_code;
  if (list) {
    for (const std::string& name : inflorescence::InflorescencePresetNames()) {
      std::cout << name
                << std::string(name.size() < 20 ? 20 - name.size() : 1, ' ')
                << inflorescence::InflorescencePresetSummary(name) << "\n";
    }
    return kExitOk;
  }
  if (spec_path.empty() == preset.empty()) {
    return Fail(kCommand,
                Status::InvalidInput(
                    "give a SPEC.json or --preset NAME (one of them)"));
  }
  if (output.empty())
    return Fail(kCommand, Status::InvalidInput("-o/--output is required"));
  const std::string ext = FileExtension(output);
  if (ext != "glb" && ext != "gltf" && ext != "obj" && ext != "ply") {
    return Fail(
        kCommand,
        Status::InvalidInput(
            output +
            ": unknown output extension (expected .glb, .gltf, .obj or .ply)"));
  }
  std::string error;
  if (!options.IsValid(&error))
    return Fail(kCommand, Status::InvalidInput("invalid option: " + error));
  inflorescence::InflorescenceSpec spec;
  if (!preset.empty()) {
    if (!inflorescence::InflorescencePreset(preset, &spec.pattern)) {
      return Fail(kCommand, Status::InvalidInput("unknown preset '" + preset +
                                                 "' (see --list-presets)"));
    }
  } else {
    const Status s = inflorescence::ReadInflorescenceSpec(spec_path, &spec);
    if (!s.ok()) return Fail(kCommand, s);
  }
  if (time >= 0.0) {
    if (time > 1.0)
      return Fail(kCommand, Status::InvalidInput("--time: must be in [0, 1]"));
    spec.pattern.time = time;
  }
  if (!flowers.empty()) {
    spec.flowers.clear();
    for (const std::string& f : flowers) spec.flowers.push_back({f, ""});
  }
  std::vector<inflorescence::FlowerModel> models;
  Status s = inflorescence::LoadFlowerModels(spec.flowers, &models);
  if (!s.ok()) return Fail(kCommand, s);
  Scene scene;
  inflorescence::InflorescenceSummary summary;
  s = inflorescence::BuildInflorescence(spec.pattern, models, options, &scene,
                                        &summary);
  if (!s.ok())
    return Fail(kCommand,
                Status(s.code(), (preset.empty() ? spec_path : preset) + ": " +
                                     s.message()));
  scene.metadata["generator"] = "plantkit inflorescence";
  write.generator = "plantkit inflorescence";
  write.gpu_instancing = gpu_instancing;
  s = WriteScene(output, scene, write);
  if (!s.ok()) return Fail(kCommand, s);
  std::cerr << spec.pattern.name << ": " << summary.BriefReport() << " -> "
            << output << "\n";
  if (json_output) {
    nlohmann::json j;
    j["output"] = output;
    j["pattern"] = spec.pattern.name;
    j["flowers"] = summary.flowers;
    j["flowers_per_model"] = summary.flowers_per_model;
    j["axes"] = summary.axes;
    j["vertices"] = summary.vertices;
    j["triangles"] = summary.triangles;
    j["stored_vertices"] = summary.stored_vertices;
    j["stored_triangles"] = summary.stored_triangles;
    j["templates"] = summary.templates;
    j["instanced_pedicels"] = summary.instanced_pedicels;
    j["pedicel_templates"] = summary.pedicel_templates;
    j["meshes"] = scene.meshes.size();
    j["seconds"] = summary.seconds;
    std::cout << j.dump() << "\n";
  }
  return kExitOk;
}

}  // namespace cli
}  // namespace plantkit
