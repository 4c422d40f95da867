// End-to-end tests of `plantkit edit`.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/test_util.h"
#include "plantkit/data_formats/plant_graph_json.h"

namespace plantkit {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;
using testing::RunCommand;

std::string Plantkit() { return "'" + testing::PlantkitExecutable() + "'"; }
std::string Sketch() {
  return "'" + testing::DataPath("sketch/young_apple_sketch.svg") + "'";
}

TEST(SketchCommand, EditScriptAndUndoByReplay) {
  const std::string dir = testing::TempDir("sketch_edit");
  CommandResult r = RunCommand(Plantkit() + " reconstruct " + Sketch() +
                               " -o " + dir + "/t.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  PlantGraph before;
  ASSERT_TRUE(ReadPlantGraphJson(dir + "/t.json", &before).ok());
  // Node 10 is on the trunk; the first main branch starts at the first
  // branch-edge node.
  int main_node = -1;
  for (int i = 0; i < before.size() && main_node < 0; ++i)
    if (before.node(i).edge == EdgeType::kBranch) main_node = i;
  ASSERT_GE(main_node, 0);
  std::ofstream(dir + "/s.json")
      << "{\"steps\": [\n"
         "  {\"op\": \"scale_group\", \"node\": "
      << main_node
      << ", \"factor\": 1.2},\n"
         "  {\"op\": \"set_type\", \"type\": \"shoot\", \"new_type\": "
         "\"leaf-cluster-branch\"},\n"
         "  {\"op\": \"delete_group\", \"node\": "
      << main_node << "}]}\n";
  r = RunCommand(Plantkit() + " edit '" + dir + "/t.json' '" + dir +
                 "/s.json' -o " + dir + "/e.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  PlantGraph edited;
  ASSERT_TRUE(ReadPlantGraphJson(dir + "/e.json", &edited).ok());
  EXPECT_LT(edited.size(), before.size());
  EXPECT_EQ(edited.Axes().size(),
            before.Axes().size() - 4);  // main + 2 laterals + shoot
  r = RunCommand(Plantkit() + " edit '" + dir + "/t.json' '" + dir +
                 "/s.json' --undo 1 -o " + dir + "/u.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  PlantGraph undone;
  ASSERT_TRUE(ReadPlantGraphJson(dir + "/u.json", &undone).ok());
  EXPECT_EQ(undone.size(), before.size());
  int clusters = 0;
  for (const Axis& a : undone.Axes())
    clusters += a.branch_type == BranchType::kLeafClusterBranch;
  EXPECT_EQ(clusters, 6);
  std::ofstream(dir + "/bad.json")
      << R"({"steps": [{"op": "delete_group", "node": 0}]})";
  r = RunCommand(Plantkit() + " edit '" + dir + "/t.json' '" + dir +
                 "/bad.json' -o " + dir + "/x.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(
      r.output.find("steps[0] (delete_group): the trunk cannot be deleted"),
      std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir + "/x.json"));
}

}  // namespace
}  // namespace plantkit
