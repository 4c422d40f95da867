// plantkit info FILE [--json]: what a plant file (skeleton) or a mesh file
// holds. Plants: nodes, axes, maximum branch order, total length; meshes:
// vertices, triangles. A .ply is a skeleton when its header has an `edge`
// element and no faces, a mesh when it has faces.
#include <algorithm>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "cli_util.h"
#include "commands.h"
#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/data_formats/plant_graph.h"
#include "plantkit/data_formats/scene.h"
#include "plantkit/data_formats/scene_io.h"
#include "plantkit/reconstruct/read_plant.h"
#include "plantkit/reconstruct/skeleton_metrics.h"

namespace plantkit {
namespace cli {
namespace {

constexpr char kCommand[] = "info";

enum class FileKind { kPlant, kMesh };

// Which reader a file needs. For .ply the header decides.
Status Classify(const std::string& path, FileKind* kind) {
  const std::string ext = FileExtension(path);
  if (ext == "glb" || ext == "gltf" || ext == "obj") {
    *kind = FileKind::kMesh;
    return Status::Ok();
  }
  if (ext == "txt" || ext == "mtg" || ext == "json" || ext == "svg" ||
      ext == "csv") {
    *kind = FileKind::kPlant;
    return Status::Ok();
  }
  if (ext != "ply") {
    return Status::InvalidInput(path + ": unknown file type '." + ext +
                                "' (plants: " + ReadPlantExtensions() +
                                "; meshes: .glb, .gltf, .obj, .ply)");
  }
  std::vector<PlyElementInfo> elements;
  Status status = ReadPlyHeader(path, &elements);
  if (!status.ok()) return status;
  std::int64_t faces = 0;
  bool has_edges = false;
  for (const PlyElementInfo& e : elements) {
    if (e.name == "face") faces += e.count;
    if (e.name == "edge") has_edges = true;
  }
  if (faces > 0) {
    *kind = FileKind::kMesh;
  } else if (has_edges) {
    *kind = FileKind::kPlant;
  } else {
    return Status::InvalidInput(
        path +
        ": PLY has neither faces (mesh) nor an edge element (skeleton); a "
        "point cloud?");
  }
  return Status::Ok();
}

// Aligned "key  value" lines.
void PrintTable(const std::vector<std::pair<std::string, std::string>>& rows) {
  size_t width = 0;
  for (const auto& row : rows) width = std::max(width, row.first.size());
  for (const auto& row : rows) {
    std::cout << std::left << std::setw(static_cast<int>(width) + 2)
              << row.first << row.second << "\n";
  }
}

std::string Fixed(double value, int digits) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s << std::fixed << std::setprecision(digits) << value;
  return s.str();
}

// [m] height of the plant: highest node above the base of the trunk.
double PlantHeight(const PlantGraph& graph) {
  if (graph.empty()) return 0.0;
  double top = graph.node(0).position.z();
  for (const PlantNode& n : graph.nodes()) top = std::max(top, n.position.z());
  return top - graph.node(0).position.z();
}

int InfoPlant(const std::string& path,
              const ReadPlantOptions& options,
              bool json) {
  PlantGraph graph;
  ReadPlantSummary summary;
  Status status = ReadPlant(path, options, &graph, &summary);
  if (!status.ok()) return Fail(kCommand, status);
  ReportUnits(summary);
  const double height = PlantHeight(graph);
  const int nodes = graph.size();
  const int axes = graph.empty() ? 0 : static_cast<int>(graph.Axes().size());
  const int max_order = graph.empty() ? 0 : graph.MaxBranchOrder();
  const double length = graph.TotalLength();
  // Forestry figures: tips, branches (axes but the trunk), DBH at 1.3 m above
  // the root (absent below), frustum volume.
  const SkeletonMetrics metrics = ComputeSkeletonMetrics(graph);
  if (json) {
    nlohmann::json out;
    out["file"] = path;
    out["kind"] = "plant";
    out["format"] = summary.format;
    out["nodes"] = nodes;
    out["axes"] = axes;
    out["max_order"] = max_order;
    out["total_length_m"] = length;
    out["tips"] = metrics.tips;
    out["branches"] = metrics.branches;
    if (metrics.has_dbh) out["dbh_m"] = metrics.dbh;
    out["volume_m3"] = metrics.volume;
    out["height_m"] = height;
    out["units"] = summary.units;
    out["length_unit"] = summary.length_unit;
    out["length_unit_source"] = summary.length_unit_source;
    out["units_assumed"] = !summary.assumed_units.empty();
    std::cout << out.dump() << "\n";
  } else {
    std::vector<std::pair<std::string, std::string>> rows = {
        {"file", path},
        {"kind", "plant (" + summary.format + ")"},
        {"nodes", std::to_string(nodes)},
        {"axes", std::to_string(axes)},
        {"max_order", std::to_string(max_order)},
        {"total_length_m", Fixed(length, 4)},
        {"height_m", Fixed(height, 4)},
        {"units", summary.units},
        {"tips", std::to_string(metrics.tips)},
        {"branches", std::to_string(metrics.branches)}};
    if (metrics.has_dbh) rows.push_back({"dbh_m", Fixed(metrics.dbh, 4)});
    rows.push_back({"volume_m3", Fixed(metrics.volume, 6)});
    PrintTable(rows);
  }
  return kExitOk;
}

int InfoMesh(const std::string& path, bool json) {
  Scene scene;
  Status status = ReadScene(path, &scene);
  if (!status.ok()) return Fail(kCommand, status);
  const TriangleMesh merged = scene.Merged();
  Eigen::Vector3f lo, hi;
  merged.Bounds(&lo, &hi);
  const std::string format = FileExtension(path);
  // Organ nodes by type (drawn ones: an instancing group counts per instance).
  std::map<std::string, int> organs;
  // A canopy organ that is an inflorescence holds its flower count.
  long inflorescence_flowers = 0;
  for (const SceneNode& node : scene.nodes) {
    if (node.organ == OrganType::kNone) continue;
    const auto flowers = node.number_metadata.find("flowers");
    if (flowers != node.number_metadata.end())
      inflorescence_flowers += static_cast<long>(flowers->second);
    const auto user = node.string_metadata.find("organ");
    ++organs[node.organ == OrganType::kOther &&
                     user != node.string_metadata.end()
                 ? user->second
                 : std::string(ToString(node.organ))];
  }
  std::string organ_text;
  for (const auto& [name, count] : organs) {
    organ_text +=
        (organ_text.empty() ? "" : ", ") + name + " " + std::to_string(count);
  }
  if (json) {
    nlohmann::json out;
    out["file"] = path;
    out["kind"] = "mesh";
    out["format"] = format;
    // Expanded: what is drawn; instanced: what the file stores (each shared
    // mesh once).
    out["vertices"] = scene.num_vertices();
    out["triangles"] = scene.num_triangles();
    out["instanced_vertices"] = scene.num_stored_vertices();
    out["instanced_triangles"] = scene.num_stored_triangles();
    out["meshes"] = scene.meshes.size();
    out["scene_nodes"] = scene.nodes.size();
    out["organs"] = organs;
    if (inflorescence_flowers > 0)
      out["inflorescence_flowers"] = inflorescence_flowers;
    out["materials"] = scene.materials.size();
    out["bounds_min_m"] = {lo.x(), lo.y(), lo.z()};
    out["bounds_max_m"] = {hi.x(), hi.y(), hi.z()};
    std::cout << out.dump() << "\n";
  } else {
    const auto xyz = [](const Eigen::Vector3f& v) {
      return Fixed(v.x(), 4) + " " + Fixed(v.y(), 4) + " " + Fixed(v.z(), 4);
    };
    PrintTable(
        {{"file", path},
         {"kind", "mesh (" + format + ")"},
         {"vertices", std::to_string(scene.num_vertices())},
         {"triangles", std::to_string(scene.num_triangles())},
         {"instanced_vertices", std::to_string(scene.num_stored_vertices())},
         {"instanced_triangles", std::to_string(scene.num_stored_triangles())},
         {"meshes", std::to_string(scene.meshes.size())},
         {"scene_nodes", std::to_string(scene.nodes.size())},
         {"organs",
          organ_text.empty()
              ? "none"
              : organ_text +
                    (inflorescence_flowers > 0
                         ? " (" + std::to_string(inflorescence_flowers) +
                               " flowers in inflorescences)"
                         : "")},
         {"materials", std::to_string(scene.materials.size())},
         {"bounds_min_m", xyz(lo)},
         {"bounds_max_m", xyz(hi)}});
  }
  return kExitOk;
}

}  // namespace

int RunInfo(int argc, char** argv) {
  CLI::App app(
      "Summarize a plant file (" + ReadPlantExtensions() +
          ": nodes, axes, maximum branch order, total length) or a mesh file "
          "(.glb, .gltf, .obj, .ply with faces: vertices, triangles). A .ply "
          "with an edge element and no faces is a skeleton.",
      kCommand);
  std::string input;
  bool json = false;
  ReadPlantOptions read_options;
  app.add_option("FILE", input, "plant or mesh file")->required();
  app.add_flag("--json", json, "print one JSON object to stdout");
  AddUnitOptions(app, &read_options);
  int exit_code = kExitOk;
  SketchFlags sketch_flags;
  AddSketchOptions(app, &read_options, &sketch_flags);
  if (!ParseArgs(app, argc, argv, &exit_code)) return exit_code;
  {
    const Status sketch_status = FinishSketchOptions(sketch_flags, &read_options);
    if (!sketch_status.ok()) return Fail(kCommand, sketch_status);
  }

  FileKind kind;
  Status status = Classify(input, &kind);
  if (!status.ok()) return Fail(kCommand, status);
  return kind == FileKind::kPlant ? InfoPlant(input, read_options, json)
                                  : InfoMesh(input, json);
}

}  // namespace cli
}  // namespace plantkit
