// End-to-end tests of `plantkit edit`.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/test_util.h"
#include "plantkit/data_formats/plant_graph_json.h"
#include "plantkit/data_formats/texture_image.h"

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

// The JSON chunk of a GLB file.
nlohmann::json GlbJson(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream b;
  b << in.rdbuf();
  const std::string bytes = b.str();
  std::uint32_t length = 0;
  if (bytes.size() < 20) return nlohmann::json();
  std::memcpy(&length, bytes.data() + 12, 4);
  return nlohmann::json::parse(bytes.substr(20, length));
}

// Batch edits of a branch type's colour, bark image and organs reach the
// dressed model: own materials and image, no organ where "none" is set.
TEST(SketchCommand, BatchLookAndOrgansReachTheCanopyModel) {
  const std::string dir = testing::TempDir("sketch_edit_look");
  TextureImage image = TextureImage::Blank(8, 8, 3);
  for (size_t i = 0; i < image.pixels.size(); ++i) image.pixels[i] = 37 * i;
  std::string png;
  ASSERT_TRUE(EncodePng(image, &png).ok());
  std::ofstream(dir + "/my_bark.png", std::ios::binary) << png;
  std::ofstream(dir + "/look.json")
      << "{\"steps\": [\n"
         "  {\"op\": \"set_property\", \"type\": \"main_branch\", "
         "\"property\": \"colour\", \"value\": \"#c04020\"},\n"
         "  {\"op\": \"set_property\", \"type\": \"lateral_branch\", "
         "\"property\": \"texture\", \"value\": \""
      << dir
      << "/my_bark.png\"},\n"
         "  {\"op\": \"set_property\", \"type\": \"lateral_branch\", "
         "\"property\": \"organs\", \"value\": \"none\"}]}\n";
  CommandResult r = RunCommand(Plantkit() + " edit " + Sketch() + " '" + dir +
                               "/look.json' -o " + dir + "/e.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // canopy segments the axes by the species' law first: the new nodes keep
  // the edited features.
  r = RunCommand(Plantkit() + " canopy '" + dir +
                 "/e.json' --species apple -o " + dir + "/c.glb");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const CommandResult v = testing::ValidateGltf(dir + "/c.glb");
  EXPECT_EQ(v.exit_code, 0) << v.output;
  const nlohmann::json j = GlbJson(dir + "/c.glb");
  std::map<std::string, nlohmann::json> materials;
  for (const nlohmann::json& m : j["materials"]) materials[m["name"]] = m;
  ASSERT_TRUE(materials.count("bark_main_branch/c04020")) << j["materials"];
  ASSERT_TRUE(materials.count("bark_lateral_branch/my_bark.png"))
      << j["materials"];
  ASSERT_TRUE(materials.count("bark_trunk"));
  // The edited image is embedded as it was written.
  const int texture =
      materials["bark_lateral_branch/my_bark.png"]["pbrMetallicRoughness"]
               ["baseColorTexture"]["index"];
  const int source = j["textures"][texture]["source"];
  EXPECT_EQ(j["images"][source]["name"], "bark_lateral_branch/my_bark.png");
  // Axis index -> branch type from the branch nodes; no organ on a lateral.
  std::map<int, std::string> type_of_axis;
  int organs = 0, on_laterals = 0;
  for (const nlohmann::json& n : j["nodes"]) {
    if (!n.contains("extras") || !n["extras"].contains("organ")) continue;
    if (n["extras"]["organ"] == "branch")
      type_of_axis[n["extras"]["axis_id"]] = n["extras"]["branch_type"];
  }
  for (const nlohmann::json& n : j["nodes"]) {
    if (!n.contains("extras") || !n["extras"].contains("organ") ||
        n["extras"]["organ"] == "branch")
      continue;
    ++organs;
    on_laterals += type_of_axis[n["extras"]["axis"]] == "lateral_branch";
  }
  EXPECT_GT(organs, 0);
  EXPECT_EQ(on_laterals, 0);
  // The unedited sketch does carry organs on its laterals.
  r = RunCommand(Plantkit() + " canopy " + Sketch() + " --species apple -o " +
                 dir + "/c0.glb");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j0 = GlbJson(dir + "/c0.glb");
  type_of_axis.clear();
  on_laterals = 0;
  for (const nlohmann::json& n : j0["nodes"]) {
    if (n.contains("extras") && n["extras"].contains("organ") &&
        n["extras"]["organ"] == "branch")
      type_of_axis[n["extras"]["axis_id"]] = n["extras"]["branch_type"];
  }
  for (const nlohmann::json& n : j0["nodes"]) {
    if (n.contains("extras") && n["extras"].contains("organ") &&
        n["extras"]["organ"] != "branch")
      on_laterals += type_of_axis[n["extras"]["axis"]] == "lateral_branch";
  }
  EXPECT_GT(on_laterals, 0);
}

}  // namespace
}  // namespace plantkit
