// End-to-end tests of `plantkit canopy` on the bundled young apple tree.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "common/test_util.h"
#include "modeling/canopy/canopy_test_plant.h"
#include "plantkit/data_formats/plant_graph_json.h"
#include "plantkit/data_formats/scene_io.h"

namespace plantkit {
namespace {

using testing::CommandResult;
using testing::PlantkitExecutable;
using testing::RunCommand;
using testing::TempDir;

const std::string kTree = PLANTKIT_SOURCE_DIR "/examples/data/young_apple.txt";
const std::string kApple =
    PLANTKIT_SOURCE_DIR "/examples/data/species/apple.json";

CommandResult Plantkit(const std::string& args) {
  return RunCommand("'" + PlantkitExecutable() + "' " + args + " 2>&1");
}

bool Exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream b;
  b << in.rdbuf();
  return b.str();
}

// The last line of the output that parses as a JSON object.
nlohmann::json LastJson(const std::string& output) {
  std::istringstream in(output);
  nlohmann::json j;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] == '{') j = nlohmann::json::parse(line);
  return j;
}

TEST(CanopyCommand, FloweringTreeOpensWithOrgansCountedByInfo) {
  const std::string dir = TempDir("canopy_cmd_flowering");
  const std::string glb = dir + "/flowering.glb";
  CommandResult r =
      Plantkit("canopy '" + kTree +
               "' --species apple --season flowering -o '" + glb + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json summary = LastJson(r.output);
  ASSERT_TRUE(summary.contains("organs")) << r.output;
  EXPECT_GT(summary["organs"]["leaf"].get<int>(), 0);
  EXPECT_GT(summary["organs"]["flower"].get<int>(), 0);
  const CommandResult v = testing::ValidateGltf(glb);
  EXPECT_EQ(v.exit_code, 0) << v.output;
  // info counts the organs by type and the instanced vs drawn triangles.
  r = Plantkit("info '" + glb + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json info = LastJson(r.output);
  EXPECT_EQ(info["organs"]["leaf"], summary["organs"]["leaf"]);
  EXPECT_EQ(info["organs"]["flower"], summary["organs"]["flower"]);
  // Each flower organ of the apple is a cluster of 5 blossoms.
  EXPECT_EQ(info["inflorescence_flowers"].get<int>(),
            5 * summary["organs"]["flower"].get<int>());
  EXPECT_EQ(info["triangles"], summary["triangles"]);
  EXPECT_EQ(info["instanced_triangles"], summary["instanced_triangles"]);
  EXPECT_LT(info["instanced_triangles"].get<long>(),
            info["triangles"].get<long>());
  // The expanded OBJ has as many faces as info says are drawn.
  const std::string obj = dir + "/flowering.obj";
  r = Plantkit("canopy '" + kTree + "' --species '" + kApple +
               "' --season flowering -o '" + obj + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::istringstream in(ReadText(obj));
  long faces = 0;
  for (std::string line; std::getline(in, line);)
    faces += line.rfind("f ", 0) == 0;
  EXPECT_EQ(faces, info["triangles"].get<long>());
  // The flower clusters' parts as children of their organ nodes stay valid
  // when the leaves are collapsed into EXT_mesh_gpu_instancing.
  const std::string ext = dir + "/flowering_ext.glb";
  r = Plantkit("canopy '" + kTree +
               "' --species apple --season flowering --gpu-instancing -o '" +
               ext + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(testing::ValidateGltf(ext).exit_code, 0);
}

// EXT_mesh_gpu_instancing collapses each axis' organs of one template into
// one node; read back (expanded) it draws what the node-per-organ file draws.
// (With few organs per axis it is not smaller: each group adds 3 accessors.)
TEST(CanopyCommand, GpuInstancingIsValidWithFewerNodesAndSameDrawing) {
  const std::string dir = TempDir("canopy_cmd_instancing");
  for (const char* flag : {"", " --gpu-instancing"}) {
    const CommandResult r =
        Plantkit("canopy '" + kTree + "' --season summer -o '" + dir +
                 (*flag ? "/ext.glb'" : "/nodes.glb'") + flag);
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  EXPECT_EQ(testing::ValidateGltf(dir + "/ext.glb").exit_code, 0);
  EXPECT_NE(ReadText(dir + "/ext.glb").find("EXT_mesh_gpu_instancing"),
            std::string::npos);
  // glTF node counts from the GLB's JSON chunk (length at byte 12).
  const auto gltf_nodes = [](const std::string& glb) {
    std::uint32_t length = 0;
    std::memcpy(&length, glb.data() + 12, 4);
    return nlohmann::json::parse(glb.substr(20, length))["nodes"].size();
  };
  EXPECT_LT(gltf_nodes(ReadText(dir + "/ext.glb")),
            gltf_nodes(ReadText(dir + "/nodes.glb")));
  Scene ext, nodes;
  ASSERT_TRUE(ReadScene(dir + "/ext.glb", &ext).ok());
  ASSERT_TRUE(ReadScene(dir + "/nodes.glb", &nodes).ok());
  EXPECT_EQ(ext.num_triangles(), nodes.num_triangles());
  EXPECT_EQ(ext.num_stored_triangles(), nodes.num_stored_triangles());
}

// A law fitted by `plantkit fit` (FIT.json) inclines the leaves of steep
// branches instead of the species' law.
TEST(CanopyCommand, LeafInclinationFromAFitJson) {
  const std::string dir = TempDir("canopy_cmd_fit");
  ASSERT_TRUE(
      WritePlantGraphJson(dir + "/plant.json", testing::CanopyTestPlant())
          .ok());
  {
    std::ofstream csv(dir + "/leaves.csv");
    csv << "rank,leaf_inclination_deg\n";
    for (int x = 1; x <= 10; ++x)
      csv << x << "," << 60.0 * std::exp(-x / 2.0) - 10.0 << "\n";
  }
  CommandResult r = Plantkit("fit '" + dir + "/leaves.csv' -o '" + dir +
                             "/fit.json' --model exp-decay --x rank --y "
                             "leaf_inclination_deg");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = Plantkit("canopy '" + dir + "/plant.json' --leaf-inclination-fit '" +
               dir + "/fit.json' --no-optimize -o '" + dir + "/out.glb'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  Scene scene;
  ASSERT_TRUE(ReadScene(dir + "/out.glb", &scene).ok());
  int steep = 0;
  for (const SceneNode& n : scene.nodes) {
    if (n.organ != OrganType::kLeaf) continue;
    // The bearing axis' inclination is stored once, on the axis node.
    ASSERT_GE(n.parent, 0);
    const SceneNode& axis = scene.nodes[n.parent];
    ASSERT_EQ(axis.organ, OrganType::kBranch);
    EXPECT_EQ(n.number_metadata.count("branch_inclination_deg"), 0u);
    if (!(axis.number_metadata.at("inclination_deg") > 45.0)) continue;
    ++steep;
    const double rank = n.number_metadata.at("rank");
    EXPECT_NEAR(n.number_metadata.at("inclination_deg"),
                60.0 * std::exp(-rank / 2.0) - 10.0, 0.1)
        << "rank " << rank;
  }
  EXPECT_GT(steep, 0);
  r = Plantkit("canopy '" + dir + "/plant.json' --leaf-inclination-fit '" +
               dir + "/leaves.csv' -o '" + dir + "/bad.glb'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(Exists(dir + "/bad.glb"));
}

TEST(CanopyCommand, SameSeedSameBytes) {
  const std::string dir = TempDir("canopy_cmd_seed");
  for (const char* name : {"a", "b"}) {
    const CommandResult r = Plantkit("canopy '" + kTree + "' --seed 3 -o '" +
                                     dir + "/" + name + ".glb'");
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  EXPECT_EQ(ReadText(dir + "/a.glb"), ReadText(dir + "/b.glb"));
  EXPECT_EQ(testing::ValidateGltf(dir + "/a.glb").exit_code, 0);
}

// Bad species files and impossible rules: exit 2, the JSON field named,
// nothing written (and an existing file left as it was).
TEST(CanopyCommand, BadSpeciesNamesTheFieldAndWritesNothing) {
  const std::string dir = TempDir("canopy_cmd_bad");
  // The copy lives elsewhere: its flower cluster spec by absolute path.
  std::string apple = ReadText(kApple);
  const std::string cluster = "\"../inflorescences/apple_cluster.json\"";
  ASSERT_NE(apple.find(cluster), std::string::npos);
  apple.replace(apple.find(cluster), cluster.size(),
                "\"" PLANTKIT_SOURCE_DIR
                "/examples/data/inflorescences/apple_cluster.json\"");
  // ... and its texture images too (relative to the species file).
  const std::string textures = "\"apple_textures/";
  for (size_t at = apple.find(textures); at != std::string::npos;
       at = apple.find(textures, at + 1)) {
    apple.replace(at, textures.size(),
                  "\"" PLANTKIT_SOURCE_DIR
                  "/examples/data/species/apple_textures/");
  }
  struct Case {
    std::string from, to, field;
  };
  const Case cases[] = {
      {R"("length": 0.065, "radius": 0.036)",
       R"("length": -0.065, "radius": 0.036)", "/organs/templates/"},
      {"\"inflorescence\": \"" PLANTKIT_SOURCE_DIR
       "/examples/data/inflorescences/apple_cluster.json\"",
       R"("inflorescence": "no_such_cluster.json")",
       "/organs/templates/11/inflorescence: 'no_such_cluster.json'"},
      {"\"inflorescence\": \"" PLANTKIT_SOURCE_DIR
       "/examples/data/inflorescences/apple_cluster.json\"",
       R"("inflorescence": "umbrella")",
       "/organs/templates/11/inflorescence: unknown preset 'umbrella'"},
      {R"("nodes": "top", "per_node": 1)",
       R"("nodes": "range", "ranks": [400, 500], "per_node": 1)",
       "/organs/rules/1/ranks"},
      {R"("size_law": "leaf_length")", R"("size_law": "leaf_size")",
       "/organs/rules/0/size_law"},
  };
  for (const Case& c : cases) {
    std::string text = apple;
    const size_t at = text.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.from;
    text.replace(at, c.from.size(), c.to);
    const std::string species = dir + "/bad.json";
    {
      std::ofstream out(species);
      out << text;
    }
    const std::string out = dir + "/out.glb";
    const CommandResult r =
        Plantkit("canopy '" + kTree + "' --species '" + species +
                 "' --season flowering -o '" + out + "'");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(c.field), std::string::npos) << r.output;
    EXPECT_FALSE(Exists(out)) << c.to;
  }
  // An existing output stays as it was when the species is bad.
  const std::string keep = dir + "/keep.glb";
  {
    std::ofstream out(keep);
    out << "old";
  }
  const CommandResult r =
      Plantkit("canopy '" + kTree + "' --species apple --season autumn -o '" +
               keep + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("no season 'autumn'"), std::string::npos) << r.output;
  EXPECT_EQ(ReadText(keep), "old");
  const CommandResult unknown =
      Plantkit("canopy '" + kTree + "' --species pear -o '" + keep + "'");
  EXPECT_EQ(unknown.exit_code, 2) << unknown.output;
  EXPECT_NE(unknown.output.find("no bundled species"), std::string::npos);
}

}  // namespace
}  // namespace plantkit
