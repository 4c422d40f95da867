// Textured plant models through the pipeline and the writers: the exported
// UVs tile the bark as the species' texture mode says, every textured GLB is
// valid, and textures off writes the untextured file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/test_util.h"
#include "plantkit/data_formats/scene_io.h"
#include "plantkit/pipeline/plant_model.h"

namespace plantkit {
namespace {

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

nlohmann::json GlbJson(const std::string& bytes) {
  std::uint32_t length;
  std::memcpy(&length, bytes.data() + 12, 4);
  return nlohmann::json::parse(bytes.substr(20, length));
}

// A 1.2 m trunk of 4 internodes with a 0.6 m main branch from its second
// node, straight, so each axis' arc length is its polyline length.
PlantGraph TwoAxisTree() {
  PlantGraph g;
  int n = g.AddRoot({0, 0, 0}, 0.03);
  int fork = -1;
  for (int i = 1; i <= 4; ++i) {
    n = g.AddNode(n, EdgeType::kSuccessor, {0, 0, 0.3 * i}, 0.03 - 0.005 * i);
    if (i == 2) fork = n;
  }
  int b = fork;
  for (int i = 1; i <= 3; ++i)
    b = g.AddNode(b, i == 1 ? EdgeType::kBranch : EdgeType::kSuccessor,
                  {0.2 * i, 0, 0.6}, 0.01, BranchType::kMainBranch);
  return g;
}

Species TilingTrunkRepeatBranch() {
  Species species = DefaultAppleSpecies();
  for (BranchTypeProperties& p : species.branch_types) {
    if (p.type == BranchType::kTrunk) {
      p.texture_mode = "tiling";
      p.texture_length = 0.15;
    } else if (p.type == BranchType::kMainBranch) {
      p.texture_mode = "repeat";
      p.texture_repeat = 2.0;
    }
  }
  return species;
}

PlantModelOptions Options(bool textures) {
  PlantModelOptions o;
  o.mesh.posture = BranchPosture::kStraight;
  o.mesh.convex_ratio = 0.0;
  o.mesh.cap_trunk_base = false;
  o.mesh.cap_branch_bases = false;
  o.mesh.tip = TipPosture::kCuspidal;
  o.textures = textures;
  o.texture.size = 64;
  return o;
}

TEST(TexturedModel, ExportedUvsRepeatPerTextureLengthOrPerBranch) {
  const std::string dir = testing::TempDir("textured_model_uvs");
  const Species species = TilingTrunkRepeatBranch();
  PlantModel model;
  PlantModelSummary summary;
  ASSERT_TRUE(
      BuildPlantModel(TwoAxisTree(), species, Options(true), &model, &summary)
          .ok());
  EXPECT_EQ(summary.textures.procedural, 2);
  const std::string path = dir + "/tree.glb";
  ASSERT_TRUE(WriteScene(path, model.scene).ok());
  const testing::CommandResult v = testing::ValidateGltf(path);
  EXPECT_EQ(v.exit_code, 0) << v.output;
  EXPECT_EQ(v.output.find("IMAGE_"), std::string::npos) << v.output;

  // Both barks sample with REPEAT: tiling runs v over many copies.
  const nlohmann::json j = GlbJson(ReadBytes(path));
  ASSERT_EQ(j["textures"].size(), 2u);
  for (const nlohmann::json& t : j["textures"])
    EXPECT_EQ(j["samplers"][t["sampler"].get<int>()]["wrapT"], 10497);

  // The UVs as written, read back (the reader undoes glTF's v flip).
  Scene back;
  ASSERT_TRUE(ReadScene(path, &back).ok());
  int checked = 0;
  for (size_t k = 0; k < back.nodes.size(); ++k) {
    const TriangleMesh& m = back.MeshOf(static_cast<int>(k));
    if (m.empty()) continue;
    ASSERT_EQ(m.uvs.size(), m.positions.size());
    float lo = 1e9f, hi = -1e9f;
    for (const Eigen::Vector2f& uv : m.uvs) {
      lo = std::min(lo, uv.y());
      hi = std::max(hi, uv.y());
      EXPECT_GE(uv.x(), -1e-6f);
      EXPECT_LE(uv.x(), 1.0f + 1e-6f);
    }
    if (back.nodes[k].name == "axis_0") {
      // 1.2 m of trunk / 0.15 m per copy = 8 copies; v = height / 0.15.
      EXPECT_NEAR(lo, 0.0f, 1e-5f);
      EXPECT_NEAR(hi, 1.2f / 0.15f, 1e-4f);
      for (size_t i = 0; i < m.positions.size(); ++i)
        EXPECT_NEAR(m.uvs[i].y(), m.positions[i].z() / 0.15f, 1e-3f) << i;
      ++checked;
    } else if (back.nodes[k].name == "axis_1") {
      // The branch runs 0.6 m along x from the fork: two copies over it,
      // whatever its length.
      EXPECT_NEAR(lo, 0.0f, 1e-5f);
      EXPECT_NEAR(hi, 2.0f, 1e-4f);
      for (size_t i = 0; i < m.positions.size(); ++i)
        EXPECT_NEAR(m.uvs[i].y(), 2.0f * m.positions[i].x() / 0.6f, 1e-3f) << i;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 2);
}

TEST(TexturedModel, TexturesOffWritesTheUntexturedScene) {
  const std::string dir = testing::TempDir("textured_model_off");
  const Species species = TilingTrunkRepeatBranch();
  PlantModel off, on;
  PlantModelSummary summary;
  ASSERT_TRUE(
      BuildPlantModel(TwoAxisTree(), species, Options(false), &off, &summary)
          .ok());
  EXPECT_TRUE(off.scene.textures.empty());
  for (const Material& m : off.scene.materials)
    EXPECT_EQ(m.base_color_texture, -1);
  ASSERT_TRUE(
      BuildPlantModel(TwoAxisTree(), species, Options(true), &on, &summary)
          .ok());
  // Same geometry and UVs either way: only materials and images differ.
  ASSERT_EQ(off.scene.meshes.size(), on.scene.meshes.size());
  for (size_t k = 0; k < off.scene.meshes.size(); ++k) {
    EXPECT_EQ(off.scene.meshes[k].geometry.positions,
              on.scene.meshes[k].geometry.positions);
    EXPECT_EQ(off.scene.meshes[k].geometry.uvs,
              on.scene.meshes[k].geometry.uvs);
  }
  ASSERT_TRUE(WriteScene(dir + "/off.glb", off.scene).ok());
  const nlohmann::json j = GlbJson(ReadBytes(dir + "/off.glb"));
  EXPECT_FALSE(j.contains("images"));
  EXPECT_FALSE(j.contains("textures"));
}

}  // namespace
}  // namespace plantkit
