// plantkit reconstruct INPUT -o OUT: a skeleton (PlantGraph) from a digitizer
// export, an MTG file, a PlantGraph JSON or a PLY skeleton, optionally
// segmented into internodes, written as PlantGraph JSON, MTG or PLY.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_util.h"
#include "commands.h"
#include "organ_class_option.h"
#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/data_formats/mtg.h"
#include "plantkit/data_formats/plant_graph_json.h"
#include "plantkit/data_formats/ply_skeleton.h"
#include "plantkit/data_formats/species.h"
#include "plantkit/modeling/internode_segmentation.h"
#include "plantkit/modeling/plant_radii.h"
#include "plantkit/reconstruct/read_plant.h"
#include "reconstruct_cloud.h"

namespace plantkit {
namespace cli {
namespace {

constexpr char kCommand[] = "reconstruct";

}  // namespace

int RunReconstruct(int argc, char** argv) {
  CLI::App app(
      "Build a plant skeleton from a digitizer export (.txt, measurement "
      "regulation, see docs/digitizer_format.md), an MTG file (.mtg), a "
      "PlantGraph JSON (.json) or a PLY skeleton (.ply); optionally segment "
      "its axes into internodes; or extract the skeleton of a point cloud "
      "(.xyz .pts .asc .ply .pcd .las, or a .txt with --cloud); write .json, "
      ".mtg or .ply.",
      kCommand);
  std::string input;
  std::string output;
  ReadPlantOptions read_options;
  InternodeSegmentationOptions seg;
  std::string segment = "none";
  bool no_keep_branch_nodes = false;
  bool ply_binary = false;
  bool json_output = false;
  SketchFlags sketch_flags;
  std::string radii;
  std::string species_path;
  std::string unplaced;
  app.add_option("INPUT", input, "plant file: " + ReadPlantExtensions())
      ->required();
  app.add_option("-o,--output", output, "output file: .json, .mtg or .ply")
      ->required();
  app.add_option("--end-of-branch-tolerance",
                 read_options.regulation.end_of_branch_tolerance,
                 "[m] two presses this close end a branch (digitizer input)")
      ->capture_default_str();
  app.add_option("--insertion-tolerance",
                 read_options.regulation.insertion_tolerance,
                 "[m] max distance of an insertion point from its axis")
      ->capture_default_str();
  app.add_option("--split-min-distance",
                 read_options.regulation.split_min_distance,
                 "[m] insertion nearer than this to a node attaches to it "
                 "instead of splitting the internode")
      ->capture_default_str();
  app.add_option("--segment", segment,
                 "internode segmentation: none, equal or allometric")
      ->check(CLI::IsMember({"none", "equal", "allometric"}))
      ->capture_default_str();
  app.add_option("--internode-length", seg.internode_length,
                 "[m] equal: target internode length")
      ->capture_default_str();
  app.add_option("--internode-count", seg.internode_count,
                 "equal: internodes per axis instead of --internode-length")
      ->capture_default_str();
  app.add_option("--p1", seg.p1,
                 "allometric: y = p1 x^2 + p2 x + p3 [cm], x = rank from top")
      ->capture_default_str();
  app.add_option("--p2", seg.p2, "allometric: see --p1")->capture_default_str();
  app.add_option("--p3", seg.p3, "allometric: see --p1")->capture_default_str();
  app.add_option("--variation", seg.variation_percent,
                 "[%] random variation of internode lengths")
      ->capture_default_str();
  app.add_option("--seed", seg.seed, "seed of the variation")
      ->capture_default_str();
  app.add_option("--max-nodes", seg.max_nodes,
                 "output budget: most nodes a segmentation may make")
      ->capture_default_str();
  app.add_flag("--no-keep-branch-nodes", no_keep_branch_nodes,
               "allometric: re-attach branches to the nearest new node "
               "instead of keeping their original insertion nodes");
  app.add_option("--unplaced", unplaced,
                 "MTG vertices on axes without any XX YY ZZ (agraf: 23 "
                 "flowers, 34 internodes): keep (at their axis base, flagged "
                 "unplaced; an .mtg output writes them without coordinates) "
                 "or drop (left out and counted in one line) [default: keep "
                 "for an .mtg output, drop otherwise]")
      ->check(CLI::IsMember({"keep", "drop"}));
  app.add_flag("--ply-binary", ply_binary,
               "write PLY as binary_little_endian (default ascii)");
  app.add_flag("--json", json_output, "print a JSON summary to stdout");
  AddSketchOptions(app, &read_options, &sketch_flags);
  CloudCliOptions cloud_options;
  AddCloudOptions(app, &cloud_options);
  std::vector<std::string> organ_class_specs;
  app.add_option("--organ-class", organ_class_specs, kOrganClassHelp);
  app.add_option("--radii", radii,
                 "write the radii the mesh will use: keep (the file's radii, "
                 "pipe model where missing) or pipe (every radius from the "
                 "pipe model); tip radii estimated from the plant's measured "
                 "radii, laterals never thicker than their bearer [default: "
                 "the radii as read]")
      ->check(CLI::IsMember({"keep", "pipe"}));
  app.add_option("--species", species_path,
                 "species for --radii (tip radii, taper): a bundled name "
                 "(apple) or a species JSON; default: the built-in apple");
  AddUnitOptions(app, &read_options);

  int exit_code = kExitOk;
  if (!ParseArgs(app, argc, argv, &exit_code)) return exit_code;
  if (IsCloudInput(input, cloud_options)) {
    // One --units for every input: a cloud without it is in metres.
    if (read_options.length_unit != "auto")
      cloud_options.units = read_options.length_unit;
    return ReconstructCloud(kCommand, input, output, cloud_options, ply_binary,
                            json_output);
  }

  const std::string out_ext = FileExtension(output);
  if (out_ext != "json" && out_ext != "mtg" && out_ext != "ply") {
    return Fail(kCommand, Status::InvalidInput(
                              output + ": unknown output extension (expected "
                                       ".json, .mtg or .ply)"));
  }
  // An MTG output keeps every vertex (those without a place get no XX YY
  // ZZ); a mesh-bound output would get zero-length axes, so drops them.
  read_options.mtg.keep_unplaced_axes =
      unplaced.empty() ? out_ext == "mtg" : unplaced == "keep";
  Status organ_status =
      ParseOrganClasses(organ_class_specs, &read_options.mtg.organ_classes);
  if (!organ_status.ok()) return Fail(kCommand, organ_status);
  std::string error;
  if (!read_options.regulation.IsValid(&error)) {
    return Fail(kCommand, Status::InvalidInput("--" + error));
  }

  PlantGraph graph;
  ReadPlantSummary read_summary;
  Status status = FinishSketchOptions(sketch_flags, &read_options);
  if (!status.ok()) return Fail(kCommand, status);
  status = ReadPlant(input, read_options, &graph, &read_summary);
  if (!status.ok()) return Fail(kCommand, status);
  ReportUnits(read_summary);
  const int read_nodes = graph.size();
  const size_t complexes_read = graph.complexes().size();

  InternodeSegmentationSummary seg_summary;
  const bool segmented = segment != "none";
  if (segmented) {
    FromString(segment, &seg.mode);
    seg.keep_branch_nodes = !no_keep_branch_nodes;
    if (!seg.IsValid(&error)) {
      return Fail(kCommand, Status::InvalidInput("segmentation: " + error));
    }
    PlantGraph coarse = std::move(graph);
    graph = PlantGraph();
    status = SegmentInternodes(coarse, seg, &graph, &seg_summary);
    if (!status.ok()) return Fail(kCommand, status);
  }

  PlantRadiiSummary radii_summary;
  if (!radii.empty()) {
    Species species = DefaultAppleSpecies();
    if (!species_path.empty()) {
      std::string source;
      status = LoadSpecies(species_path, &species, &source);
      if (!status.ok()) return Fail(kCommand, status);
    }
    PlantRadiiOptions ro;
    ro.pipe = PipeModelOptions::FromSpecies(species);
    if (species.meshing.taper) ro.pipe.taper = *species.meshing.taper;
    ro.pipe.keep_measured_radii = radii == "keep";
    if (!ro.pipe.IsValid(&error)) {
      return Fail(kCommand, Status::InvalidInput(
                                "invalid pipe-model parameter: " + error));
    }
    ro.species_name = species.name;
    const auto sp = graph.node(0).features.find("species");
    if (sp != graph.node(0).features.end()) ro.plant_species = sp->second;
    status = AssignPlantRadii(graph, ro, &graph, &radii_summary);
    if (!status.ok()) return Fail(kCommand, status);
  }

  status = WritePlantFile(output, graph, ply_binary);
  if (!status.ok()) return Fail(kCommand, status);

  // After the output: a failure above stays one line.
  if (out_ext == "mtg" && complexes_read > 0) {
    // Coarser MTG scales that cannot be written are said, not lost quietly.
    const std::string why = graph.complexes().empty()
                                ? "--segment builds new nodes without them"
                                : MtgComplexesNotWritten(graph);
    if (!why.empty()) {
      std::cerr << "plantkit reconstruct: " << output << ": the "
                << complexes_read
                << " MTG complexes (coarser scales) are not written: " << why
                << "; only the plant and its nodes are\n";
    }
  }
  if (read_summary.mtg.collapsed > 0) {
    std::cerr << "plantkit reconstruct: " << input << ": "
              << read_summary.mtg.collapsed
              << " MTG vertices on axes without XX YY ZZ kept unplaced (at "
                 "their axis base, PositionSource unplaced; --unplaced drop "
                 "leaves them out)\n";
  }
  if (read_summary.mtg.unplaced > 0) {
    std::cerr << "plantkit reconstruct: " << input << ": "
              << read_summary.mtg.unplaced << " MTG vertices without a place "
              << "left out:";
    for (const auto& kv : read_summary.mtg.unplaced_reasons) {
      std::cerr << " " << kv.second << " " << kv.first << ";";
    }
    std::cerr << " (see --json)\n";
  }
  if (!radii.empty()) {
    std::cerr << "plantkit reconstruct: " << radii_summary.BriefReport()
              << "\n";
    for (const std::string& w : radii_summary.warnings) {
      std::cerr << "plantkit reconstruct: warning: " << w << "\n";
    }
  }

  const size_t axes = graph.Axes().size();
  char length[64];
  std::snprintf(length, sizeof(length), "%.3f", graph.TotalLength());
  std::cerr << input << ": " << read_summary.format << ", " << read_nodes
            << " nodes";
  if (segmented) {
    std::cerr << "; " << segment << " segmentation: " << graph.size()
              << " nodes";
  }
  if (read_summary.format == "svg_sketch" ||
      read_summary.format == "json_sketch") {
    std::cerr << " from " << read_summary.sketch.strokes << " strokes (scale "
              << read_summary.sketch.scale << " m per unit, from "
              << read_summary.sketch.scale_source << "; "
              << read_summary.lift.rotated_branches << " branches spread, "
              << read_summary.lift.randomized_branches << " turned at random)";
  }
  std::cerr << ", " << axes << " axes, max order " << graph.MaxBranchOrder()
            << ", total length " << length << " m -> " << output << "\n";
  if (json_output) {
    nlohmann::json j;
    j["input"] = input;
    j["input_format"] = read_summary.format;
    j["output"] = output;
    j["nodes_read"] = read_nodes;
    j["nodes"] = graph.size();
    j["axes"] = axes;
    j["max_branch_order"] = graph.MaxBranchOrder();
    j["total_length_m"] = graph.TotalLength();
    j["units"] = read_summary.units;
    j["length_unit"] = read_summary.length_unit;
    j["length_unit_source"] = read_summary.length_unit_source;
    j["units_assumed"] = !read_summary.assumed_units.empty();
    if (!radii.empty()) {
      j["radii"] = radii;
      j["radii_measured"] = radii_summary.measured;
      j["radii_from_pipe_model"] = radii_summary.pipe.num_assigned;
      j["laterals_limited"] = radii_summary.laterals_limited;
    }
    if (read_summary.format == "mtg") {
      j["mtg_unplaced"] = read_summary.mtg.unplaced;
      j["mtg_unplaced_kept"] = read_summary.mtg.collapsed;
      j["mtg_complexes"] = read_summary.mtg.complexes;
      j["mtg_unplaced_reasons"] = read_summary.mtg.unplaced_reasons;
    }
    if (segmented) {
      nlohmann::json s;
      s["mode"] = segment;
      s["seed"] = seg.seed;
      s["variation_percent"] = seg.variation_percent;
      nlohmann::json per_axis = nlohmann::json::array();
      for (const AxisSegmentation& a : seg_summary.axes) {
        per_axis.push_back({{"axis", a.axis},
                            {"original_internodes", a.original_internodes},
                            {"internodes", a.internodes},
                            {"length_m", a.length},
                            {"chord_length_m", a.chord_length},
                            {"scale", a.scale}});
      }
      s["axes"] = per_axis;
      j["segmentation"] = s;
    }
    std::cout << j.dump() << "\n";
  }
  return kExitOk;
}

}  // namespace cli
}  // namespace plantkit
