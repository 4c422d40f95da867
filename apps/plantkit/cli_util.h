#ifndef PLANTKIT_APPS_PLANTKIT_CLI_UTIL_H_
#define PLANTKIT_APPS_PLANTKIT_CLI_UTIL_H_

#include <CLI/CLI.hpp>
#include <string>

#include "plantkit/data_formats/scene_io.h"
#include "plantkit/data_formats/species.h"
#include "plantkit/data_formats/status.h"
#include "plantkit/reconstruct/read_plant.h"

namespace plantkit {
namespace cli {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitBadInput = 2;

/// Parses argv with CLI11; on --help prints and returns kExitOk through
/// *exit_code, on a usage error prints one line and sets kExitBadInput. Returns
/// true when the command should run.
bool ParseArgs(CLI::App& app, int argc, char** argv, int* exit_code);

/// Prints "plantkit <command>: <message>" to stderr and returns the exit code
/// for the status: 2 for bad input or a missing file, 1 otherwise, 0 when ok.
int Fail(const std::string& command, const Status& status);

/// Writes a skeleton as PlantGraph JSON, MTG or PLY by the path's extension
/// (the outputs of reconstruct, for plants and point clouds alike).
Status WritePlantFile(const std::string& path,
                      const PlantGraph& graph,
                      bool ply_binary);

/// Path of a file bundled with plantkit (examples/data): looked up in
/// $PLANTKIT_DATA_DIR, the source tree, then the install prefix; empty when
/// none has it.
std::string FindBundledData(const std::string& name);

/// A species by bundled name ("apple": examples/data/species/apple.json
/// through FindBundledData) or by path to a species JSON; `*source` names it
/// in messages. InvalidInput listing the bundled names for an unknown name.
Status LoadSpecies(const std::string& name_or_path,
                   Species* species,
                   std::string* source);

/// The options of sketch inputs (.svg, .sketch.json) shared by every command
/// that reads a plant: --scale, --flat, --sketch-seed, --random-share,
/// --random-bound-deg, --attach-tolerance, --colour-type. Call
/// FinishSketchOptions after parsing.
struct SketchFlags {
  std::vector<std::string> colour_types;  ///< "#rrggbb=branch_type"
};
void AddSketchOptions(CLI::App& app,
                      ReadPlantOptions* options,
                      SketchFlags* flags);
/// Applies what AddSketchOptions could not bind directly; a bad value is bad
/// input naming the flag.
/// A species' branch-type `sketch_colours` come first; the flags win.
Status FinishSketchOptions(const SketchFlags& flags,
                           ReadPlantOptions* options,
                           const Species* species = nullptr);

/// Adds --units and --diameter-units (the units of a plant file that does
/// not declare its own) bound to options->length_unit / diameter_unit, and
/// --mtg-interpolation (options->mtg.interpolation).
void AddUnitOptions(CLI::App& app, ReadPlantOptions* options);

/// Prints, once per plant read, the line naming the assumed unit(s) when the
/// file declared none, and the line saying a --units option was overridden
/// by the file's own declaration (stderr).
void ReportUnits(const ReadPlantSummary& summary);

/// --up y|z: the up axis of an OBJ output (Y by default, as Blender and
/// three.js import it; z keeps plantkit's frame).
void AddObjUpOption(CLI::App& app, SceneWriteOptions* options);

}  // namespace cli
}  // namespace plantkit

#endif  // PLANTKIT_APPS_PLANTKIT_CLI_UTIL_H_
