// Textured scenes through the glTF and OBJ writers: images embedded or
// written beside the MTL, samplers, alpha mask, double-sided materials.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/test_util.h"
#include "data_formats/scene_io_test_util.h"
#include "plantkit/data_formats/scene_io.h"
#include "plantkit/data_formats/texture_image.h"

namespace plantkit {
namespace {

using testing::TempDir;
using testing::ThreeNodeScene;

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Png(int size, bool alpha) {
  TextureImage image = TextureImage::Blank(size, size, alpha ? 4 : 3);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      std::uint8_t* p = image.At(x, y);
      p[0] = static_cast<std::uint8_t>(4 * x);
      p[1] = static_cast<std::uint8_t>(4 * y);
      p[2] = 90;
      if (alpha) p[3] = x < size / 4 ? 0 : 255;
    }
  std::string png;
  EXPECT_TRUE(EncodePng(image, &png).ok());
  return png;
}

// ThreeNodeScene with its bark tiled by a repeating image and its leaf cut
// out by an alpha mask.
Scene TexturedScene(std::string* bark_png, std::string* leaf_png) {
  Scene scene = ThreeNodeScene();
  *bark_png = Png(64, false);
  *leaf_png = Png(32, true);
  SceneTexture bark;
  bark.name = "bark_trunk";
  bark.data = *bark_png;
  bark.width = bark.height = 64;
  bark.repeat = true;
  SceneTexture leaf;
  leaf.name = "leaf";
  leaf.data = *leaf_png;
  leaf.width = leaf.height = 32;
  leaf.repeat = false;
  scene.textures = {bark, leaf};
  scene.materials[0].base_color_texture = 0;
  scene.materials[1].base_color_texture = 1;
  scene.materials[1].base_color[3] = 1.0f;
  scene.materials[1].alpha_mask = true;
  scene.materials[1].double_sided = true;
  return scene;
}

void SplitGlb(const std::string& bytes,
              nlohmann::json* json,
              std::string* bin) {
  std::uint32_t json_length;
  std::memcpy(&json_length, bytes.data() + 12, 4);
  *json = nlohmann::json::parse(bytes.substr(20, json_length));
  std::uint32_t bin_length;
  std::memcpy(&bin_length, bytes.data() + 20 + json_length, 4);
  *bin = bytes.substr(20 + json_length + 8, bin_length);
}

TEST(SceneIoTextures, GlbEmbedsImagesSamplersAndMaskedDoubleSidedLeaf) {
  const std::string dir = TempDir("scene_io_textures_glb");
  std::string bark_png, leaf_png;
  const Scene scene = TexturedScene(&bark_png, &leaf_png);
  const std::string path = dir + "/tree.glb";
  ASSERT_TRUE(WriteScene(path, scene).ok());
  const testing::CommandResult v = testing::ValidateGltf(path);
  EXPECT_EQ(v.exit_code, 0) << v.output;
  EXPECT_NE(v.output.find("0 errors"), std::string::npos) << v.output;
  EXPECT_EQ(v.output.find("IMAGE_"), std::string::npos) << v.output;

  nlohmann::json j;
  std::string bin;
  SplitGlb(ReadBytes(path), &j, &bin);
  ASSERT_EQ(j["images"].size(), 2u);
  ASSERT_EQ(j["textures"].size(), 2u);
  ASSERT_EQ(j["samplers"].size(), 2u);
  const std::string expected[2] = {bark_png, leaf_png};
  for (int i = 0; i < 2; ++i) {
    const nlohmann::json& image = j["images"][i];
    EXPECT_EQ(image["mimeType"], "image/png");
    const nlohmann::json& view =
        j["bufferViews"][image["bufferView"].get<int>()];
    EXPECT_EQ(bin.substr(view.value("byteOffset", size_t(0)),
                         view["byteLength"].get<size_t>()),
              expected[i]);
  }
  const nlohmann::json& bark_sampler =
      j["samplers"][j["textures"][0]["sampler"].get<int>()];
  EXPECT_EQ(bark_sampler["wrapS"], 10497);  // REPEAT
  EXPECT_EQ(bark_sampler["wrapT"], 10497);
  const nlohmann::json& leaf_sampler =
      j["samplers"][j["textures"][1]["sampler"].get<int>()];
  EXPECT_EQ(leaf_sampler["wrapS"], 33071);  // CLAMP_TO_EDGE

  const nlohmann::json& bark = j["materials"][0];
  EXPECT_EQ(bark["pbrMetallicRoughness"]["baseColorTexture"]["index"], 0);
  EXPECT_FALSE(bark.contains("alphaMode"));  // OPAQUE is the default
  EXPECT_FALSE(bark.value("doubleSided", false));
  const nlohmann::json& leaf = j["materials"][1];
  EXPECT_EQ(leaf["pbrMetallicRoughness"]["baseColorTexture"]["index"], 1);
  EXPECT_EQ(leaf["alphaMode"], "MASK");
  EXPECT_TRUE(leaf["doubleSided"].get<bool>());
  // Every textured primitive carries the UVs the texture needs.
  for (const nlohmann::json& mesh : j["meshes"])
    for (const nlohmann::json& p : mesh["primitives"])
      if (p.contains("material"))
        EXPECT_TRUE(p["attributes"].contains("TEXCOORD_0"));
}

TEST(SceneIoTextures, UnusedOrAbsentTexturesWriteTheUntexturedBytes) {
  const std::string dir = TempDir("scene_io_textures_same_bytes");
  const Scene plain = ThreeNodeScene();
  Scene with_unused = plain;
  std::string a, b;
  with_unused.textures = TexturedScene(&a, &b).textures;  // no material uses
  ASSERT_TRUE(WriteScene(dir + "/plain.glb", plain).ok());
  ASSERT_TRUE(WriteScene(dir + "/unused.glb", with_unused).ok());
  EXPECT_EQ(ReadBytes(dir + "/plain.glb"), ReadBytes(dir + "/unused.glb"));
  nlohmann::json j;
  std::string bin;
  SplitGlb(ReadBytes(dir + "/plain.glb"), &j, &bin);
  EXPECT_FALSE(j.contains("images"));
  EXPECT_FALSE(j.contains("samplers"));
  EXPECT_FALSE(j.contains("textures"));
}

TEST(SceneIoTextures, MergedLayoutKeepsTextures) {
  const std::string dir = TempDir("scene_io_textures_merged");
  std::string bark_png, leaf_png;
  SceneWriteOptions options;
  options.gltf_layout = GltfNodeLayout::kMerged;
  const std::string path = dir + "/merged.glb";
  ASSERT_TRUE(
      WriteScene(path, TexturedScene(&bark_png, &leaf_png), options).ok());
  const testing::CommandResult v = testing::ValidateGltf(path);
  EXPECT_EQ(v.exit_code, 0) << v.output;
  EXPECT_EQ(v.output.find("IMAGE_"), std::string::npos) << v.output;
}

TEST(SceneIoTextures, ObjWritesImagesBesideTheMtlWithMapKdAndMapD) {
  const std::string dir = TempDir("scene_io_textures_obj");
  std::string bark_png, leaf_png;
  ASSERT_TRUE(
      WriteScene(dir + "/tree.obj", TexturedScene(&bark_png, &leaf_png)).ok());
  EXPECT_EQ(ReadBytes(dir + "/tree_bark_trunk.png"), bark_png);
  EXPECT_EQ(ReadBytes(dir + "/tree_leaf.png"), leaf_png);
  const std::string mtl = ReadBytes(dir + "/tree.mtl");
  EXPECT_NE(mtl.find("newmtl bark\n"), std::string::npos);
  EXPECT_NE(mtl.find("map_Kd tree_bark_trunk.png\n"), std::string::npos);
  EXPECT_EQ(mtl.find("map_d tree_bark_trunk.png"), std::string::npos);
  EXPECT_NE(mtl.find("map_Kd tree_leaf.png\nmap_d tree_leaf.png\n"),
            std::string::npos);
  // The OBJ keeps its texture coordinates and still reads back.
  const std::string obj = ReadBytes(dir + "/tree.obj");
  EXPECT_NE(obj.find("\nvt "), std::string::npos);
  Scene back;
  ASSERT_TRUE(ReadScene(dir + "/tree.obj", &back).ok());
  EXPECT_EQ(back.num_triangles(), ThreeNodeScene().num_triangles());
}

TEST(SceneIoTextures, BadTextureIndexIsRefusedWithoutOutput) {
  const std::string dir = TempDir("scene_io_textures_bad");
  std::string a, b;
  Scene scene = TexturedScene(&a, &b);
  scene.materials[0].base_color_texture = 5;
  for (const char* ext : {"glb", "obj"}) {
    const std::string path = dir + "/bad." + ext;
    const Status s = WriteScene(path, scene);
    EXPECT_FALSE(s.ok());
    EXPECT_NE(s.message().find("base_color_texture"), std::string::npos);
    EXPECT_FALSE(std::filesystem::exists(path));
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

}  // namespace
}  // namespace plantkit
