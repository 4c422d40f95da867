// Textures through the commands: `plantkit textures`, and `mesh` / `canopy`
// with and without --no-textures.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/test_util.h"
#include "plantkit/data_formats/texture_image.h"

namespace plantkit {
namespace {

using testing::DataPath;
using testing::PlantkitExecutable;
using testing::RunCommand;
using testing::TempDir;

testing::CommandResult Plantkit(const std::string& args) {
  return RunCommand("'" + PlantkitExecutable() + "' " + args + " 2>&1");
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

nlohmann::json GlbJson(const std::string& path) {
  const std::string bytes = ReadBytes(path);
  std::uint32_t length = 0;
  if (bytes.size() > 20) std::memcpy(&length, bytes.data() + 12, 4);
  return nlohmann::json::parse(bytes.substr(20, length));
}

void ExpectValidWithoutImageWarnings(const std::string& path) {
  const testing::CommandResult v = testing::ValidateGltf(path);
  EXPECT_EQ(v.exit_code, 0) << v.output;
  EXPECT_EQ(v.output.find("IMAGE_"), std::string::npos) << v.output;
}

TEST(TexturesCommand, WritesEveryImageOfTheBundledApple) {
  const std::string dir = TempDir("textures_command_apple");
  const testing::CommandResult r =
      Plantkit("textures --species apple --texture-size 64 -o '" + dir + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The apple ships its bark images: they come out as they are.
  for (const char* name : {"bark_trunk", "bark_shoot", "organ_blade_mature_1",
                           "organ_apple", "organ_leaf_bud"}) {
    const std::string path = dir + "/" + name + ".png";
    TextureImage image;
    ASSERT_TRUE(ReadImageFile(path, &image).ok()) << path << "\n" << r.output;
    EXPECT_TRUE(IsPowerOfTwo(image.width)) << path;
  }
  TextureImage leaf;
  ASSERT_TRUE(ReadImageFile(dir + "/organ_blade_mature_1.png", &leaf).ok());
  EXPECT_TRUE(leaf.HasTransparency());
  const testing::CommandResult bad =
      Plantkit("textures --texture-size 100 -o '" + dir + "/x'");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("power of two"), std::string::npos) << bad.output;
}

TEST(TexturesCommand, MeshEmbedsBarkAndNoTexturesLeavesThemOut) {
  const std::string dir = TempDir("textures_command_mesh");
  const std::string input = DataPath("digitizer/young_apple.txt");
  testing::CommandResult r = Plantkit("mesh '" + input + "' -o '" + dir +
                                      "/tree.glb' --texture-size 64 --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ExpectValidWithoutImageWarnings(dir + "/tree.glb");
  nlohmann::json j = GlbJson(dir + "/tree.glb");
  ASSERT_TRUE(j.contains("images"));
  EXPECT_GE(j["images"].size(), 1u);
  for (const nlohmann::json& m : j["materials"])
    EXPECT_TRUE(m["pbrMetallicRoughness"].contains("baseColorTexture"))
        << m.dump();

  r = Plantkit("mesh '" + input + "' -o '" + dir + "/plain.glb' --no-textures");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  j = GlbJson(dir + "/plain.glb");
  EXPECT_FALSE(j.contains("images"));
  EXPECT_FALSE(j.contains("textures"));

  r = Plantkit("mesh '" + input + "' -o '" + dir +
               "/tree.obj' --texture-size 64");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string mtl = ReadBytes(dir + "/tree.mtl");
  EXPECT_NE(mtl.find("map_Kd tree_bark_trunk.png"), std::string::npos) << mtl;
  EXPECT_TRUE(std::filesystem::exists(dir + "/tree_bark_trunk.png"));
}

TEST(TexturesCommand, CanopyLeavesAreMaskedAndDoubleSided) {
  const std::string dir = TempDir("textures_command_canopy");
  const testing::CommandResult r =
      Plantkit("canopy '" + DataPath("digitizer/young_apple.txt") +
               "' --species apple --season summer --texture-size 64 -o '" +
               dir + "/summer.glb'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ExpectValidWithoutImageWarnings(dir + "/summer.glb");
  const nlohmann::json j = GlbJson(dir + "/summer.glb");
  int leaves = 0;
  for (const nlohmann::json& m : j["materials"]) {
    const std::string name = m["name"];
    EXPECT_TRUE(m["pbrMetallicRoughness"].contains("baseColorTexture")) << name;
    if (name.rfind("organ_blade", 0) == 0) {
      ++leaves;
      EXPECT_EQ(m.value("alphaMode", ""), "MASK") << name;
      EXPECT_TRUE(m.value("doubleSided", false)) << name;
    }
  }
  EXPECT_GT(leaves, 0);
}

TEST(TexturesCommand, MissingSpeciesImageNamesItsJsonPathAndWritesNothing) {
  const std::string dir = TempDir("textures_command_missing");
  std::ifstream in(std::string(PLANTKIT_SOURCE_DIR) +
                   "/examples/data/species/apple.json");
  nlohmann::json species = nlohmann::json::parse(in);
  species["branch_types"][0]["texture"] = "no_such_bark.png";
  // The species' other files stay where the bundled species is.
  for (nlohmann::json& t : species["organs"]["templates"])
    for (const char* member : {"file", "inflorescence"})
      if (t.contains(member))
        t[member] = std::string(PLANTKIT_SOURCE_DIR) +
                    "/examples/data/species/" + t[member].get<std::string>();
  for (nlohmann::json& b : species["branch_types"])
    if (b.contains("texture") && b["texture"] != "no_such_bark.png")
      b["texture"] = std::string(PLANTKIT_SOURCE_DIR) +
                     "/examples/data/species/" +
                     b["texture"].get<std::string>();
  for (nlohmann::json& t : species["organs"]["templates"])
    if (t.contains("texture"))
      t["texture"] = std::string(PLANTKIT_SOURCE_DIR) +
                     "/examples/data/species/" +
                     t["texture"].get<std::string>();
  std::ofstream(dir + "/apple.json") << species.dump();
  const testing::CommandResult r =
      Plantkit("canopy '" + DataPath("digitizer/young_apple.txt") +
               "' --species '" + dir + "/apple.json' -o '" + dir + "/out.glb'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("apple.json: /branch_types/0/texture: "
                          "'no_such_bark.png'"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out.glb"));
}

}  // namespace
}  // namespace plantkit
