#include "reconstruct_cloud.h"

#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_util.h"
#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/data_formats/mtg.h"
#include "plantkit/data_formats/plant_graph_json.h"
#include "plantkit/data_formats/ply_skeleton.h"
#include "plantkit/data_formats/point_cloud_io.h"
#include "plantkit/data_formats/qsm_cylinders.h"
#include "plantkit/data_formats/scene_io.h"
#include "plantkit/reconstruct/skeleton_metrics.h"

namespace plantkit {
namespace cli {

void AddCloudOptions(CLI::App& app, CloudCliOptions* o) {
  app.add_flag("--cloud", o->force_cloud,
               "treat INPUT as a point cloud (needed for a .txt cloud; .xyz "
               ".pts .asc .pcd .las and a .ply without edges are clouds)");
  app.add_option("--bin-width", o->skeleton.bin_width,
                 "cloud: [m] geodesic level-set width, the same everywhere; 0 "
                 "= max(5 x point spacing, extent / 125), 0.6 x that on "
                 "strings of evenly spaced points (leaf-free twigs)")
      ->capture_default_str();
  app.add_option("--max-gap", o->skeleton.max_gap,
                 "cloud: [m] longest occlusion gap bridged; 0 = max(3 x bin "
                 "width, extent / 40)")
      ->capture_default_str();
  app.add_option("--min-branch-length", o->skeleton.min_branch_length,
                 "cloud: [m] side branches reaching less than this beyond "
                 "their stem's bark plus one stem radius are pruned; 0 = 1.5 "
                 "x the branch's local bin width")
      ->capture_default_str();
  app.add_option("--neighbours", o->skeleton.neighbours,
                 "cloud: neighbours per point in the graph")
      ->capture_default_str();
  app.add_option("--base", o->base,
                 "cloud: x,y,z [m, cloud frame] of the stem base (default: "
                 "the lowest dense cluster)");
  app.add_flag(
      "--no-fit-radii", [o](int64_t) { o->skeleton.fit_radii = false; },
      "cloud: radii from the pipe-model prior only");
  app.add_option("--cylinders", o->cylinders,
                 "cloud: also write a TreeQSM cylinder table (.txt) here");
}

bool IsCloudInput(const std::string& path, const CloudCliOptions& o) {
  if (o.force_cloud) return true;
  const std::string ext = FileExtension(path);
  if (ext == "xyz" || ext == "pts" || ext == "asc" || ext == "pcd" ||
      ext == "las" || ext == "laz") {
    return true;
  }
  if (ext != "ply") return false;
  std::vector<PlyElementInfo> elements;
  if (!ReadPlyHeader(path, &elements).ok()) return false;
  bool has_edges = false, has_faces = false;
  for (const PlyElementInfo& e : elements) {
    has_edges |= e.name == "edge";
    has_faces |= e.name == "face" && e.count > 0;
  }
  return !has_edges && !has_faces;
}

namespace {

bool ParseBase(const std::string& text, Eigen::Vector3d* base) {
  std::istringstream in(text);
  in.imbue(std::locale::classic());
  char c1 = 0, c2 = 0;
  in >> (*base)[0] >> c1 >> (*base)[1] >> c2 >> (*base)[2];
  return in && c1 == ',' && c2 == ',' && in.peek() == EOF && base->allFinite();
}

}  // namespace

int ReconstructCloud(const std::string& command,
                     const std::string& input,
                     const std::string& output,
                     const CloudCliOptions& o,
                     bool ply_binary,
                     bool json) {
  const std::string out_ext = FileExtension(output);
  if (out_ext != "json" && out_ext != "mtg" && out_ext != "ply") {
    return Fail(command, Status::InvalidInput(
                             output + ": unknown output extension (expected "
                                      ".json, .mtg or .ply)"));
  }
  if (!o.cylinders.empty() && FileExtension(o.cylinders) != "txt") {
    return Fail(command, Status::InvalidInput(
                             "--cylinders " + o.cylinders +
                             ": a TreeQSM cylinder table is a .txt file"));
  }
  CloudSkeletonOptions skel = o.skeleton;
  if (!o.base.empty()) {
    if (!ParseBase(o.base, &skel.base)) {
      return Fail(command, Status::InvalidInput("--base '" + o.base +
                                                "': expected x,y,z in metres"));
    }
    skel.has_base = true;
  }
  std::string error;
  if (!skel.IsValid(&error)) {
    return Fail(command, Status::InvalidInput("--" + error));
  }
  PointCloudReadOptions read;
  FromString(o.units, &read.unit);
  if (skel.has_base) skel.base *= MetresPerUnit(read.unit);
  PointCloud cloud;
  Status status = ReadPointCloud(input, read, &cloud);
  if (!status.ok()) return Fail(command, status);
  // A progress line on a terminal (long clouds take seconds).
  const bool tty = isatty(2);
  std::string last_stage;
  skel.progress = [&](double f, const std::string& stage) {
    if (!tty) return;
    std::fprintf(stderr, "\r%s: %3d%% %-20s", input.c_str(),
                 static_cast<int>(100 * f), stage.c_str());
    std::fflush(stderr);
    last_stage = stage;
  };
  PlantGraph graph;
  CloudSkeletonSummary summary;
  status = SkeletonFromCloud(cloud, skel, &graph, &summary);
  if (tty) std::fprintf(stderr, "\r%*s\r", 80, "");
  if (!status.ok()) {
    return Fail(command,
                Status(status.code(), input + ": " + status.message()));
  }
  if (!o.cylinders.empty()) {
    status = WriteTreeQsmCylinders(
        o.cylinders, CylindersFromPlantGraph(graph, summary.origin));
    if (!status.ok()) return Fail(command, status);
  }
  status = WritePlantFile(output, graph, ply_binary);
  if (!status.ok()) return Fail(command, status);
  const SkeletonMetrics m = ComputeSkeletonMetrics(graph);
  std::cerr << input << ": point cloud, " << summary.BriefReport() << " -> "
            << output << "\n";
  if (summary.recentred) {
    std::cerr << "  georeferenced: recentred on local origin "
              << graph.node(0).features.at("local_origin_m")
              << " m (root feature local_origin_m)\n";
  }
  if (json) {
    nlohmann::json j;
    j["input"] = input;
    j["input_format"] = "point_cloud";
    j["output"] = output;
    j["points"] = summary.input_points;
    j["points_used"] = summary.used_points;
    j["points_dropped"] = summary.dropped_points;
    j["gaps_bridged"] = summary.bridged_parts;
    j["point_spacing_m"] = summary.point_spacing;
    j["bin_width_m"] = summary.bin_width;
    j["fine_bin_points"] = summary.fine_bin_points;
    j["max_gap_m"] = summary.max_gap;
    j["min_branch_length_m"] = summary.min_branch_length;
    j["nodes"] = graph.size();
    j["axes"] = m.branches + 1;
    j["tips"] = m.tips;
    j["branches"] = m.branches;
    j["max_branch_order"] = m.max_order;
    j["total_length_m"] = m.total_length;
    j["volume_m3"] = m.volume;
    if (m.has_dbh) j["dbh_m"] = m.dbh;
    j["radius_fits"] = summary.radius_fits;
    j["radius_fits_used"] = summary.radius_fits_reliable;
    j["local_origin_m"] = {summary.origin.x(), summary.origin.y(),
                           summary.origin.z()};
    j["recentred"] = summary.recentred;
    if (!o.cylinders.empty()) j["cylinders"] = o.cylinders;
    j["seconds"] = summary.seconds;
    std::cout << j.dump() << "\n";
  }
  return kExitOk;
}

}  // namespace cli
}  // namespace plantkit
