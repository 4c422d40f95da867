#include "cli_util.h"

#include <sys/stat.h>

#include <cstdlib>
#include <iostream>

#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/data_formats/mtg.h"
#include "plantkit/data_formats/plant_graph_json.h"
#include "plantkit/data_formats/ply_skeleton.h"

namespace plantkit {
namespace cli {

bool ParseArgs(CLI::App& app, int argc, char** argv, int* exit_code) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    *exit_code = app.exit(e);
    return false;
  } catch (const CLI::CallForAllHelp& e) {
    *exit_code = app.exit(e);
    return false;
  } catch (const CLI::ParseError& e) {
    std::cerr << "plantkit " << app.get_name() << ": " << e.what() << "\n"
              << "Run 'plantkit " << app.get_name() << " --help' for usage.\n";
    *exit_code = kExitBadInput;
    return false;
  }
  return true;
}

int Fail(const std::string& command, const Status& status) {
  if (status.ok()) return kExitOk;
  std::cerr << "plantkit " << command << ": " << status.message() << "\n";
  switch (status.code()) {
    case StatusCode::kInvalidInput:
    case StatusCode::kNotFound:
      return kExitBadInput;
    default:
      return kExitFailure;
  }
}

Status WritePlantFile(const std::string& path,
                      const PlantGraph& graph,
                      bool ply_binary) {
  const std::string ext = FileExtension(path);
  if (ext == "json") return WritePlantGraphJson(path, graph);
  if (ext == "mtg") return WriteMtg(path, graph);
  if (ext == "ply") {
    return WritePlySkeleton(
        path, graph,
        ply_binary ? PlyEncoding::kBinaryLittleEndian : PlyEncoding::kAscii);
  }
  return Status::InvalidInput(path +
                              ": unknown output extension (expected "
                              ".json, .mtg or .ply)");
}

std::string FindBundledData(const std::string& name) {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("PLANTKIT_DATA_DIR")) dirs.push_back(env);
  dirs.push_back(PLANTKIT_SOURCE_DATA_DIR);
  dirs.push_back(PLANTKIT_INSTALL_DATA_DIR);
  for (const std::string& dir : dirs) {
    struct stat st;
    if (::stat((dir + "/" + name).c_str(), &st) == 0) return dir + "/" + name;
  }
  return "";
}

void AddSketchOptions(CLI::App& app, ReadPlantOptions* o, SketchFlags* flags) {
  app.add_option(
         "--scale", o->sketch.scale,
         "sketch: metres per SVG user unit (or per JSON unit); default: the "
         "file's data-scale / scale")
      ->check(CLI::NonNegativeNumber);
  app.add_flag(
      "--flat", [o](int64_t) { o->lift_sketch = false; },
      "sketch: keep the flat skeleton in the x-z plane (no 3D lift)");
  app.add_option("--sketch-seed", o->lift.seed,
                 "sketch: seed of the random turns")
      ->capture_default_str();
  app.add_option(
         "--random-share", o->lift.random_share,
         "sketch: share of branches turned at random after even spacing")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--random-bound-deg", o->lift.random_bound_deg,
                 "sketch: bound of the random turn [deg]")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 180.0));
  app.add_option("--attach-tolerance", o->sketch_skeleton.attach_tolerance,
                 "sketch: [m] how far a stroke may start from its bearer (0 = "
                 "3% of the sketch)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--colour-type", flags->colour_types,
                 "sketch: stroke colour to branch type, e.g. '#8b4513=trunk' "
                 "(repeatable)");
}

Status FinishSketchOptions(const SketchFlags& flags,
                           ReadPlantOptions* o,
                           const Species* species) {
  if (species) {
    for (const BranchTypeProperties& p : species->branch_types)
      for (const std::string& colour : p.sketch_colours)
        o->sketch.colour_types[colour] = p.type;
  }
  for (const std::string& item : flags.colour_types) {
    const size_t eq = item.find('=');
    std::string colour;
    BranchType type;
    std::string name = eq == std::string::npos ? "" : item.substr(eq + 1);
    for (char& c : name) c = c == '-' ? '_' : c;
    if (eq == std::string::npos ||
        !NormalizeSketchColour(item.substr(0, eq), &colour) ||
        !FromString(name, &type)) {
      return Status::InvalidInput(
          "--colour-type '" + item +
          "': expected COLOUR=BRANCH_TYPE, e.g. '#8b4513=trunk'");
    }
    o->sketch.colour_types[colour] = type;
  }
  return Status::Ok();
}

Status LoadSpecies(const std::string& name_or_path,
                   Species* species,
                   std::string* source) {
  std::string path = name_or_path;
  const bool is_name =
      name_or_path.find('/') == std::string::npos &&
      (name_or_path.size() < 5 ||
       name_or_path.compare(name_or_path.size() - 5, 5, ".json") != 0);
  if (is_name) {
    path = FindBundledData("species/" + name_or_path + ".json");
    if (path.empty())
      return Status::InvalidInput(
          "--species " + name_or_path +
          ": no bundled species of that name (bundled: apple; or give a "
          "species JSON path)");
  }
  *source = path;
  Status s = ReadSpecies(path, species);
  if (!s.ok() && s.message().rfind(path, 0) != 0)
    s = Status(s.code(), path + ": " + s.message());
  return s;
}

void AddUnitOptions(CLI::App& app, ReadPlantOptions* options) {
  app.add_option("--units", options->length_unit,
                 "unit of the plant file's coordinates when the file does not "
                 "declare one (digitizer '# units:', an MTG units comment): "
                 "mm, cm, m or in [default: mm for MTG, m for digitizer text "
                 "and point clouds, printed when assumed]")
      ->check(CLI::IsMember({"auto", "mm", "cm", "m", "in"}));
  app.add_option("--diameter-units", options->diameter_unit,
                 "unit of MTG diameters when neither the file nor its .drf "
                 "dressing file (DiameterUnit) says: 0.1mm, mm, cm, m or in "
                 "[default: the length unit, a tenth of it for INT "
                 "diameters]")
      ->check(CLI::IsMember({"auto", "0.1mm", "mm", "cm", "m", "in"}));
  app.add_option_function<std::string>(
         "--mtg-interpolation",
         [options](const std::string& name) {
           FromString(name, &options->mtg.interpolation);
         },
         "MTG vertices without XX YY ZZ between two digitized ones: "
         "homogeneous (even steps per vertex, OpenAlea's PlantFrame) or "
         "axis_indexes (by index gaps, AMAPmod UseAxisIndexes) [default: "
         "homogeneous]")
      ->check(CLI::IsMember({"homogeneous", "axis_indexes"}));
}

void ReportUnits(const ReadPlantSummary& summary) {
  if (!summary.assumed_units.empty()) {
    std::cerr << "plantkit: " << summary.assumed_units << "\n";
  }
  if (!summary.option_overridden.empty()) {
    std::cerr << "plantkit: " << summary.option_overridden << "\n";
  }
}

void AddObjUpOption(CLI::App& app, SceneWriteOptions* options) {
  app.add_option_function<std::string>(
         "--up",
         [options](const std::string& axis) {
           FromString(axis, &options->obj_up);
         },
         "up axis of an .obj output: y (file x, y, z = plantkit x, z, -y; "
         "what Blender and three.js import upright) or z (plantkit's frame) "
         "[default: y]")
      ->check(CLI::IsMember({"y", "z"}));
}

}  // namespace cli
}  // namespace plantkit
