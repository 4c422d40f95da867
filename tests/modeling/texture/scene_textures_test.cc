#include "plantkit/modeling/texture/scene_textures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "common/test_util.h"
#include "plantkit/data_formats/texture_image.h"
#include "plantkit/modeling/canopy/canopy_scene.h"
#include "plantkit/modeling/texture/procedural_texture.h"

namespace plantkit {
namespace texture {
namespace {

// A bark tube stand-in with UVs, a shoot mesh without, and a leaf template
// with a petiole, as the branch mesh and the canopy name their materials.
struct Fixture {
  Species species;
  std::vector<canopy::OrganTemplate> templates;
  Scene scene;
};

Fixture MakeFixture() {
  Fixture f;
  BranchTypeProperties trunk;
  trunk.type = BranchType::kTrunk;
  f.species.branch_types = {trunk};
  OrganTemplateSpec blade;
  blade.name = "blade";
  blade.organ = "leaf";
  blade.shape = "leaf";
  blade.outline = "ovate";
  f.species.canopy.templates = {blade};
  canopy::OrganTemplate t;
  t.name = "blade";
  t.organ = "leaf";
  t.mesh = canopy::LeafBladeMesh(0.07, 2.0, "ovate", 20, 8);
  t.length = 0.07;
  t.width = 0.035;
  f.templates = {t};

  TriangleMesh tube = t.mesh;  // any mesh with UVs
  f.scene.AddMeshNode(
      "axis_0", tube,
      f.scene.FindOrAddMaterial("bark_trunk", {0.3f, 0.2f, 0.1f, 1}));
  TriangleMesh bare = t.mesh;
  bare.uvs.clear();
  f.scene.AddMeshNode(
      "axis_1", bare,
      f.scene.FindOrAddMaterial("bark_shoot", {0.4f, 0.4f, 0.2f, 1}));
  f.scene.AddMeshNode(
      "leaf_0", canopy::TemplateWithPetiole(t, 4.0, 20.0),
      f.scene.FindOrAddMaterial("organ_blade", {0.2f, 0.45f, 0.12f, 1}));
  return f;
}

TEST(SceneTextures, ProceduralBarkAndMaskedLeafWithPetioleOnTheMidrib) {
  Fixture f = MakeFixture();
  SceneTextureSummary summary;
  ASSERT_TRUE(AddSceneTextures(f.species, f.templates, "test species",
                               SceneTextureOptions(), &f.scene, &summary)
                  .ok());
  EXPECT_EQ(summary.procedural, 2);
  EXPECT_EQ(summary.materials, 2);
  EXPECT_EQ(summary.skipped_no_uvs, 1);
  ASSERT_EQ(f.scene.textures.size(), 2u);

  const Material& bark = f.scene.materials[0];
  ASSERT_EQ(bark.name, "bark_trunk");
  ASSERT_GE(bark.base_color_texture, 0);
  EXPECT_TRUE(f.scene.textures[bark.base_color_texture].repeat);
  EXPECT_FALSE(bark.alpha_mask);
  EXPECT_FALSE(bark.double_sided);
  EXPECT_EQ(bark.base_color, Eigen::Vector4f(1, 1, 1, 1));
  EXPECT_EQ(f.scene.materials[1].base_color_texture, -1);  // no UVs

  const Material& leaf = f.scene.materials[2];
  ASSERT_GE(leaf.base_color_texture, 0);
  const SceneTexture& image = f.scene.textures[leaf.base_color_texture];
  EXPECT_FALSE(image.repeat);
  EXPECT_EQ(image.width, 256);
  EXPECT_TRUE(leaf.alpha_mask);
  EXPECT_TRUE(leaf.double_sided);
  TextureImage decoded;
  ASSERT_TRUE(DecodeImage(image.data, "leaf", &decoded).ok());
  EXPECT_TRUE(decoded.HasTransparency());
  // The petiole's 8 vertices sample an opaque texel on the midrib base.
  const TriangleMesh& mesh = f.scene.meshes[2].geometry;
  for (int v = 0; v < 8; ++v) {
    const Eigen::Vector2f uv = mesh.uvs[v];
    const int x = static_cast<int>(uv.x() * decoded.width);
    const int y = static_cast<int>((1 - uv.y()) * decoded.height);
    EXPECT_EQ(decoded.At(x, y)[3], 255);
  }
  // The blade samples the leaf picture; every blade vertex lands on it.
  for (size_t v = 8; v < mesh.uvs.size(); ++v) {
    Eigen::Vector2f expected;
    ASSERT_TRUE(
        LeafImageUv("ovate", f.templates[0].mesh.uvs[v - 8], &expected));
    EXPECT_EQ(mesh.uvs[v], expected);
  }

  // Again: already textured materials are left as they are.
  Scene again = f.scene;
  ASSERT_TRUE(AddSceneTextures(f.species, f.templates, "test species",
                               SceneTextureOptions(), &again, &summary)
                  .ok());
  EXPECT_EQ(again.textures.size(), 2u);
  EXPECT_EQ(summary.materials, 0);
}

TEST(SceneTextures, SeededSizeAndDeterministic) {
  Fixture a = MakeFixture(), b = MakeFixture(), c = MakeFixture();
  SceneTextureOptions o;
  o.size = 64;
  ASSERT_TRUE(AddSceneTextures(a.species, a.templates, "s", o, &a.scene).ok());
  ASSERT_TRUE(AddSceneTextures(b.species, b.templates, "s", o, &b.scene).ok());
  o.seed = 9;
  ASSERT_TRUE(AddSceneTextures(c.species, c.templates, "s", o, &c.scene).ok());
  EXPECT_EQ(a.scene.textures[0].width, 64);
  EXPECT_EQ(a.scene.textures[0].data, b.scene.textures[0].data);
  EXPECT_NE(a.scene.textures[0].data, c.scene.textures[0].data);
  o.size = 100;
  const Status s = AddSceneTextures(a.species, a.templates, "s", o, &a.scene);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("power of two"), std::string::npos);
}

TEST(SceneTextures, SpeciesImageFileIsEmbeddedAsRead) {
  Fixture f = MakeFixture();
  const std::string dir = testing::TempDir("scene_textures_file");
  TextureImage image = TextureImage::Blank(32, 32, 3);
  for (size_t i = 0; i < image.pixels.size(); ++i) image.pixels[i] = i % 251;
  std::string png;
  ASSERT_TRUE(EncodePng(image, &png).ok());
  std::ofstream(dir + "/bark.png", std::ios::binary) << png;
  f.species.canopy.base_directory = dir;
  f.species.branch_types[0].texture = "bark.png";
  SceneTextureSummary summary;
  ASSERT_TRUE(AddSceneTextures(f.species, f.templates, "apple.json",
                               SceneTextureOptions(), &f.scene, &summary)
                  .ok());
  EXPECT_EQ(summary.from_files, 1);
  const SceneTexture& t =
      f.scene.textures[f.scene.materials[0].base_color_texture];
  EXPECT_EQ(t.data, png);
  EXPECT_EQ(t.mime_type, "image/png");
  EXPECT_EQ(t.width, 32);

  // A missing or broken file names the species, the JSON path and the file,
  // and leaves the scene as it was.
  Fixture g = MakeFixture();
  g.species.canopy.base_directory = dir;
  g.species.canopy.templates[0].texture = "missing.png";
  const Scene before = g.scene;
  Status s = AddSceneTextures(g.species, g.templates, "apple.json",
                              SceneTextureOptions(), &g.scene);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("apple.json: /organs/templates/0/texture: "
                             "'missing.png'"),
            std::string::npos)
      << s.message();
  EXPECT_TRUE(g.scene.textures.empty());
  EXPECT_EQ(g.scene.materials[0].base_color_texture, -1);
  std::ofstream(dir + "/broken.png", std::ios::binary) << "\x89PNG\r\n\x1a\nxx";
  g.species.canopy.templates[0].texture = "broken.png";
  s = AddSceneTextures(g.species, g.templates, "apple.json",
                       SceneTextureOptions(), &g.scene);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("broken.png"), std::string::npos);
}

// An axis edited to its own bark image (BuildBranchMesh names the material
// "bark_<type>/..." and sets image_file) gets that file as read, not the
// species' or a procedural bark; a missing one names the file and the type.
TEST(SceneTextures, EditedBranchImageIsEmbeddedAsRead) {
  Fixture f = MakeFixture();
  const std::string dir = testing::TempDir("scene_textures_edit");
  TextureImage image = TextureImage::Blank(16, 16, 3);
  for (size_t i = 0; i < image.pixels.size(); ++i) image.pixels[i] = i % 13;
  std::string png;
  ASSERT_TRUE(EncodePng(image, &png).ok());
  std::ofstream(dir + "/edited.png", std::ios::binary) << png;
  TriangleMesh tube = f.templates[0].mesh;
  const int k =
      f.scene.FindOrAddMaterial("bark_trunk/edited.png", {0.3f, 0.2f, 0.1f, 1});
  f.scene.materials[k].image_file = dir + "/edited.png";
  f.scene.AddMeshNode("axis_2", tube, k);
  SceneTextureSummary summary;
  ASSERT_TRUE(AddSceneTextures(f.species, f.templates, "apple.json",
                               SceneTextureOptions(), &f.scene, &summary)
                  .ok());
  EXPECT_EQ(summary.from_files, 1);
  const Material& edited = f.scene.materials[k];
  ASSERT_GE(edited.base_color_texture, 0);
  EXPECT_EQ(f.scene.textures[edited.base_color_texture].data, png);
  EXPECT_TRUE(f.scene.textures[edited.base_color_texture].repeat);
  // The unedited trunk keeps its procedural bark.
  const Material& trunk = f.scene.materials[0];
  ASSERT_GE(trunk.base_color_texture, 0);
  EXPECT_NE(trunk.base_color_texture, edited.base_color_texture);

  // An axis edited to its own colour gets the procedural bark in that
  // colour, even though the species names a bark image for its type.
  Fixture c = MakeFixture();
  c.species.branch_types[0].texture = dir + "/edited.png";
  const int red =
      c.scene.FindOrAddMaterial("bark_trunk/ff0000", {1.0f, 0.0f, 0.0f, 1});
  c.scene.materials[red].procedural_image = true;
  c.scene.AddMeshNode("axis_2", tube, red);
  SceneTextureSummary by_colour;
  ASSERT_TRUE(AddSceneTextures(c.species, c.templates, "apple.json",
                               SceneTextureOptions(), &c.scene, &by_colour)
                  .ok());
  EXPECT_EQ(by_colour.from_files, 1);  // the unedited trunk's image
  const SceneTexture& drawn =
      c.scene.textures[c.scene.materials[red].base_color_texture];
  EXPECT_NE(drawn.data, png);
  // Red bark: the ratio of its red to its green channel is more than twice
  // that of the unedited procedural brown bark of `f`.
  auto red_over_green = [](const SceneTexture& t) {
    TextureImage image;
    EXPECT_TRUE(DecodeImage(t.data, t.name, &image).ok());
    double r = 0, g = 0;
    for (size_t i = 0; i + 2 < image.pixels.size(); i += image.channels) {
      r += image.pixels[i];
      g += image.pixels[i + 1];
    }
    return r / std::max(g, 1.0);
  };
  EXPECT_GT(red_over_green(drawn),
            2 * red_over_green(f.scene.textures[trunk.base_color_texture]));

  Fixture g = MakeFixture();
  const int m =
      g.scene.FindOrAddMaterial("bark_trunk/gone.png", {0.3f, 0.2f, 0.1f, 1});
  g.scene.materials[m].image_file = dir + "/gone.png";
  g.scene.AddMeshNode("axis_2", tube, m);
  const Status s = AddSceneTextures(g.species, g.templates, "apple.json",
                                    SceneTextureOptions(), &g.scene);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("texture '" + dir + "/gone.png' set on trunk"),
            std::string::npos)
      << s.message();
}

}  // namespace
}  // namespace texture
}  // namespace plantkit
