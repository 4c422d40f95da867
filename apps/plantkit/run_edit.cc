// plantkit edit SKELETON SCRIPT.json -o OUT: the seed's 3D skeleton editing
// (node, line and group modes, batch changes by branch type, cluster
// branches) as a replayable JSON script; undo is replaying it without its
// last steps (--undo N).
#include <iostream>
#include <string>

#include "cli_util.h"
#include "commands.h"
#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/data_formats/mtg.h"
#include "plantkit/data_formats/plant_graph_json.h"
#include "plantkit/data_formats/ply_skeleton.h"
#include "plantkit/modeling/skeleton_edit.h"
#include "plantkit/reconstruct/read_plant.h"

namespace plantkit {
namespace cli {
namespace {

constexpr char kCommand[] = "edit";

}  // namespace

int RunEdit(int argc, char** argv) {
  CLI::App app(
      "Apply a JSON edit script to a skeleton: move_node, "
      "copy/move/delete_branch, "
      "copy/move/rotate/scale/delete_group, set_type, set_property, "
      "add_cluster_branches (docs/sketch_format.md). Nodes are named by id; a "
      "skeleton read from a file has id = index. Steps run in order, all or "
      "nothing.",
      kCommand);
  std::string input, script, output;
  int undo = 0;
  ReadPlantOptions read_options;
  SketchFlags sketch_flags;
  app.add_option("SKELETON", input, "plant file: " + ReadPlantExtensions())
      ->required();
  app.add_option("SCRIPT", script, "edit script (.json)")->required();
  app.add_option("-o,--output", output, "output skeleton: .json, .mtg or .ply")
      ->required();
  app.add_option("--undo", undo, "leave out the last N steps (undo by replay)")
      ->check(CLI::NonNegativeNumber);
  AddSketchOptions(app, &read_options, &sketch_flags);
  int exit_code = kExitOk;
  if (!ParseArgs(app, argc, argv, &exit_code)) return exit_code;
  const std::string ext = FileExtension(output);
  if (ext != "json" && ext != "mtg" && ext != "ply") {
    return Fail(kCommand,
                Status::InvalidInput(
                    output + ": unknown output extension (expected .json, "
                             ".mtg or .ply)"));
  }
  Status status = FinishSketchOptions(sketch_flags, &read_options);
  if (!status.ok()) return Fail(kCommand, status);
  std::vector<SkeletonEdit> steps;
  status = ReadSkeletonEditScript(script, &steps);
  if (!status.ok()) return Fail(kCommand, status);
  if (undo > static_cast<int>(steps.size())) {
    return Fail(kCommand,
                Status::InvalidInput("--undo " + std::to_string(undo) +
                                     ": the script has " +
                                     std::to_string(steps.size()) + " steps"));
  }
  PlantGraph graph;
  status = ReadPlant(input, read_options, &graph);
  if (!status.ok()) return Fail(kCommand, status);
  SkeletonEditSummary summary;
  const int count = static_cast<int>(steps.size()) - undo;
  status = ApplySkeletonEditScript(steps, count, script, &graph, &summary);
  if (!status.ok()) return Fail(kCommand, status);
  graph.Normalize();
  if (ext == "json") {
    status = WritePlantGraphJson(output, graph);
  } else if (ext == "mtg") {
    status = WriteMtg(output, graph);
  } else {
    status = WritePlySkeleton(output, graph, PlyEncoding::kAscii);
  }
  if (!status.ok()) return Fail(kCommand, status);
  std::cerr << script << ": " << count << " of " << steps.size() << " steps: +"
            << summary.nodes_added << " nodes, -" << summary.nodes_removed
            << " nodes, " << summary.nodes_moved << " moved; " << graph.size()
            << " nodes -> " << output << "\n";
  return kExitOk;
}

}  // namespace cli
}  // namespace plantkit
