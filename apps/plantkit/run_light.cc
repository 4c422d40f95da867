// plantkit light MODEL.glb|SKELETON [--species apple|S.json]: the light
// figures of a leafy plant. Per leaf and in total, the visibility count (the
// seed's hemisphere segment test) before and after the maximum-visibility
// orientation, and STAR (silhouette to total leaf area ratio) over den Dulk's
// 46-direction turtle sky before and after, as JSON (-o, else stdout) and as
// a small HTML page with plots (--html). A skeleton is first dressed by the
// species (BuildCanopy, without its own visibility pass: this command runs
// it, to report both states).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_util.h"
#include "commands.h"
#include "light_report.h"
#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/data_formats/output_staging.h"
#include "plantkit/data_formats/scene_io.h"
#include "plantkit/pipeline/light_analysis.h"

namespace plantkit {
namespace cli {
namespace {

constexpr char kCommand[] = "light";

}  // namespace

int RunLight(int argc, char** argv) {
  CLI::App app(
      "Light figures of a leafy plant: each leaf's visibility count (segments "
      "from its centre to a subdivided hemisphere meeting no other leaf) "
      "before and after the maximum-visibility orientation of leaves on axes "
      "at 45 deg or less, and STAR over the 46-direction turtle sky, by ray "
      "casting. MODEL: a .glb/.gltf whose leaf nodes carry extras organ = "
      "leaf (plantkit canopy writes them); SKELETON: a plant file, dressed "
      "by --species first.",
      kCommand);
  std::string input, output, html, model_out, engine_name = "embree",
                                              weighting_name = "uoc";
  bool no_optimize = false;
  int subdivisions = LeafVisibilityOptions().hemisphere_subdivisions;
  int cells = LightFiguresOptions().cells_across_smallest_leaf;
  int max_passes = LeafVisibilityOptions().max_passes;
  app.add_option(
         "INPUT", input,
         "a model (.glb, .gltf) or a plant file: " + ReadPlantExtensions())
      ->required();
  app.add_option("-o,--output", output,
                 "report JSON (default: printed to stdout)");
  app.add_option("--html", html, "report page with plots (.html)");
  app.add_option("--model-out", model_out,
                 "the model with the optimized leaf orientations (.glb, "
                 ".gltf)");
  app.add_flag("--no-optimize", no_optimize,
               "count and compute STAR only; turn no leaf");
  app.add_option("--hemisphere-subdivisions", subdivisions,
                 "visibility hemisphere subdivisions (4 * 4^s triangles), in "
                 "[0, 6]")
      ->capture_default_str();
  app.add_option("--passes", max_passes, "greedy passes at most")
      ->capture_default_str();
  app.add_option("--engine", engine_name, "ray engine: embree or cgal_aabb")
      ->capture_default_str();
  app.add_option("--sky", weighting_name,
                 "turtle sky weights: uoc (uniform overcast), soc (standard "
                 "overcast) or solid_angle")
      ->capture_default_str();
  app.add_option("--cells", cells, "STAR grid: cells across the smallest leaf")
      ->capture_default_str();
  SkeletonInput skeleton_input;
  AddSkeletonInputOptions(app, &skeleton_input);
  int exit_code = kExitOk;
  if (!ParseArgs(app, argc, argv, &exit_code)) return exit_code;

  LightAnalysisOptions options;
  options.optimize = !no_optimize;
  options.visibility.hemisphere_subdivisions = subdivisions;
  options.visibility.max_passes = max_passes;
  if (!FromString(engine_name, &options.visibility.engine)) {
    return Fail(kCommand, Status::InvalidInput("--engine: '" + engine_name +
                                               "' (embree or cgal_aabb)"));
  }
  options.figures.engine = options.visibility.engine;
  if (!FromString(weighting_name, &options.figures.weighting)) {
    return Fail(kCommand, Status::InvalidInput("--sky: '" + weighting_name +
                                               "' (uoc, soc or solid_angle)"));
  }
  options.figures.cells_across_smallest_leaf = cells;
  std::string error;
  if (!options.IsValid(&error)) {
    return Fail(kCommand, Status::InvalidInput("option " + error));
  }

  // All outputs or none, checked before any work.
  OutputStaging staging;
  std::string staged_json, staged_html, staged_model;
  Status status;
  if (!output.empty()) {
    status = staging.Stage(output, &staged_json, {{"json"}, {input}});
  }
  if (status.ok() && !html.empty()) {
    status = staging.Stage(html, &staged_html, {{"html", "htm"}, {input}});
  }
  if (status.ok() && !model_out.empty()) {
    status =
        staging.Stage(model_out, &staged_model, {{"glb", "gltf"}, {input}});
  }
  if (!status.ok()) return Fail(kCommand, status);

  LightInput light_input;
  status = LoadLightInput(input, skeleton_input, &light_input);
  if (!status.ok()) return Fail(kCommand, status);
  std::vector<SceneLeaf> leaves;
  std::vector<Eigen::Vector3d> branch_points;
  status = LeavesFromScene(light_input.scene, input, &leaves, &branch_points);
  if (!status.ok()) return Fail(kCommand, status);
  const std::vector<Eigen::Vector3d>& skeleton =
      light_input.skeleton_points.empty() ? branch_points
                                          : light_input.skeleton_points;
  LightAnalysis analysis;
  status = AnalyzeLight(std::move(leaves), skeleton, options, &analysis);
  if (!status.ok()) return Fail(kCommand, status);

  const nlohmann::json report =
      LightReportJson(input, light_input, analysis, options);
  if (!staged_json.empty()) {
    status = WriteFileAtomically(staged_json, [&](std::ostream& out) {
      out << report.dump(1) << "\n";
      return Status::Ok();
    });
    if (!status.ok()) return Fail(kCommand, status);
  }
  if (!staged_html.empty()) {
    status = WriteFileAtomically(staged_html, [&](std::ostream& out) {
      out << LightReportHtml(input, analysis);
      return Status::Ok();
    });
    if (!status.ok()) return Fail(kCommand, status);
  }
  if (!staged_model.empty()) {
    Scene scene = light_input.scene;
    ApplyLeafOrientations(analysis.leaves, &scene);
    scene.metadata["generator"] = "plantkit light";
    SceneWriteOptions write_options;
    write_options.generator = "plantkit light";
    status = WriteScene(staged_model, scene, write_options);
    if (!status.ok()) return Fail(kCommand, status);
  }
  status = staging.Commit();
  if (!status.ok()) return Fail(kCommand, status);
  std::cerr << input << ": " << analysis.visibility.BriefReport() << "\n"
            << "  before: " << analysis.before.BriefReport() << "\n"
            << "  after:  " << analysis.after.BriefReport() << "\n";
  if (output.empty()) std::cout << report.dump(1) << "\n";
  return kExitOk;
}

}  // namespace cli
}  // namespace plantkit
