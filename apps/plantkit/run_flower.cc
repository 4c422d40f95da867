// plantkit flower DESCRIPTION.json | --formula "..." -o
// FLOWER.glb|.gltf|.obj|.ply A 3D flower from a floral diagram: a description
// file (JSON, see flower_description.h) or a floral formula with default organ
// shapes.
// --describe prints the full description (every whorl and shape) as JSON.
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_util.h"
#include "commands.h"
#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/data_formats/scene_io.h"
#include "plantkit/modeling/flower/flower_description.h"
#include "plantkit/modeling/flower/flower_model.h"

namespace plantkit {
namespace cli {
namespace {
constexpr char kCommand[] = "flower";
}  // namespace

int RunFlower(int argc, char** argv) {
  CLI::App app(
      "Build a 3D flower from a floral diagram: organs (sepals, petals or "
      "tepals, stamens, "
      "pistils, bracts) in their whorls and counts on a receptacle of "
      "revolution, petals as "
      "B-spline surfaces, stamens as swept filaments with anthers, pistils "
      "inflated from their "
      "outline. Input: a description file (JSON) or a floral formula such as "
      "\"* P3+3 A3+3 G(3)\" (lily), \"* K5 C5 A∞ G∞\" (buttercup), \"* K5 C5 "
      "A∞ ^G(5)\" "
      "(apple, inferior ovary), \"* K(5) [C(5) A5] G(5)\" (primrose, stamens "
      "on the corolla).",
      kCommand);
  std::string input, formula, output;
  bool describe = false, json_output = false, one_sided = false;
  flower::FlowerOptions options;
  app.add_option("DESCRIPTION", input, "flower description (.json)");
  app.add_option("--formula", formula,
                 "floral formula instead of a description: K sepals, C petals, "
                 "P tepals, A stamens, "
                 "G carpels, Br bracts; ( ) fused, [ ] or _ adnate, + whorls, "
                 "∞ indefinite, "
                 "^G / Ḡ inferior ovary, * radial, ↑ bilateral");
  app.add_option("-o,--output", output,
                 "flower mesh: .glb, .gltf, .obj or .ply");
  app.add_flag("--describe", describe,
               "print the full description as JSON to stdout (with -o, also "
               "write the mesh)");
  app.add_option(
      "--across", options.resolution.lamina_across,
      "surface samples across each petal or sepal, in [2, 200] [default: 7]");
  app.add_option(
      "--along", options.resolution.lamina_along,
      "surface samples along each petal or sepal, in [2, 400] [default: 12]");
  app.add_option(
      "--stamen-sides", options.resolution.stamen_sides,
      "points around filaments and anthers, in [3, 64] [default: 6]");
  app.add_flag("--one-sided", one_sided,
               "petals and sepals without a back side");
  app.add_flag("--json", json_output, "print a JSON summary to stdout");
  int exit_code = kExitOk;
  SceneWriteOptions write;
  AddObjUpOption(app, &write);
  if (!ParseArgs(app, argc, argv, &exit_code)) return exit_code;
  if (input.empty() == formula.empty()) {
    return Fail(kCommand,
                Status::InvalidInput(
                    "give a DESCRIPTION.json or --formula (one of them)"));
  }
  if (output.empty() && !describe) {
    return Fail(kCommand, Status::InvalidInput(
                              "-o/--output is required (or --describe)"));
  }
  if (!output.empty()) {
    const std::string ext = FileExtension(output);
    if (ext != "glb" && ext != "gltf" && ext != "obj" && ext != "ply") {
      return Fail(kCommand, Status::InvalidInput(
                                output + ": unknown output extension (expected "
                                         ".glb, .gltf, .obj or .ply)"));
    }
  }
  options.resolution.two_sided = !one_sided;
  std::string error;
  if (!options.IsValid(&error))
    return Fail(kCommand, Status::InvalidInput("invalid option: " + error));

  flower::FlowerDescription description;
  const Status read =
      input.empty()
          ? flower::FlowerDescriptionFromFormula(formula, &description)
          : flower::ReadFlowerDescription(input, &description);
  if (!read.ok()) return Fail(kCommand, read);
  if (describe) std::cout << flower::FlowerDescriptionToJson(description);
  if (output.empty()) return kExitOk;

  Scene scene;
  flower::FlowerSummary summary;
  Status s = flower::BuildFlower(description, options, &scene, &summary);
  if (!s.ok())
    return Fail(kCommand, Status(s.code(), (input.empty() ? "formula" : input) +
                                               ": " + s.message()));
  scene.metadata["generator"] = "plantkit flower";
  write.generator = "plantkit flower";
  s = WriteScene(output, scene, write);
  if (!s.ok()) return Fail(kCommand, s);
  std::cerr << description.name << ": " << summary.BriefReport() << " -> "
            << output << "\n";
  if (json_output && !describe) {
    nlohmann::json j;
    j["output"] = output;
    j["name"] = description.name;
    j["organs"] = summary.organs;
    j["sepals"] = summary.sepals;
    j["petals"] = summary.petals;
    j["stamens"] = summary.stamens;
    j["pistils"] = summary.pistils;
    j["bracts"] = summary.bracts;
    j["scene_nodes"] = summary.scene_nodes;
    j["vertices"] = summary.vertices;
    j["triangles"] = summary.triangles;
    j["seconds"] = summary.seconds;
    std::cout << j.dump() << "\n";
  }
  return kExitOk;
}

}  // namespace cli
}  // namespace plantkit
