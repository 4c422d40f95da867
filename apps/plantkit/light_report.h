#ifndef PLANTKIT_APPS_PLANTKIT_LIGHT_REPORT_H_
#define PLANTKIT_APPS_PLANTKIT_LIGHT_REPORT_H_

// The input and the report of `plantkit light` (run_light.cc): a model read
// from glTF, or a skeleton dressed by a species; the JSON and the HTML page.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_util.h"
#include "plantkit/data_formats/scene.h"
#include "plantkit/pipeline/light_analysis.h"
#include "plantkit/reconstruct/read_plant.h"

namespace plantkit {
namespace cli {

/// Flags of the SKELETON form: --species, --season, --seed and the sketch
/// options.
struct SkeletonInput {
  std::string species = "apple";
  std::string season;
  std::uint64_t seed = 1;
  ReadPlantOptions read;
  SketchFlags sketch;
};
void AddSkeletonInputOptions(CLI::App& app, SkeletonInput* input);

struct LightInput {
  std::string kind;  ///< "model" or "skeleton"
  Scene scene;
  /// [m] skeleton nodes (skeleton inputs); empty for a model, whose branch
  /// geometry stands in.
  std::vector<Eigen::Vector3d> skeleton_points;
  std::string species;  ///< skeleton inputs: the species and season dressed
  std::string season;
};

/// Reads a .glb/.gltf model, or reads a plant file and dresses it with the
/// species (BuildCanopy, its visibility pass off). Errors name the file.
Status LoadLightInput(const std::string& path,
                      const SkeletonInput& flags,
                      LightInput* input);

nlohmann::json LightReportJson(const std::string& path,
                               const LightInput& input,
                               const LightAnalysis& analysis,
                               const LightAnalysisOptions& options);

/// A self-contained page (inline SVG, no script): totals, STAR by direction
/// before/after against elevation, per-leaf visibility before/after.
std::string LightReportHtml(const std::string& path,
                            const LightAnalysis& analysis);

}  // namespace cli
}  // namespace plantkit

#endif  // PLANTKIT_APPS_PLANTKIT_LIGHT_REPORT_H_
