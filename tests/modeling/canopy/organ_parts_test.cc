#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <map>
#include <set>

#include "common/test_util.h"
#include "modeling/canopy/canopy_test_plant.h"
#include "plantkit/data_formats/scene_io.h"
#include "plantkit/modeling/canopy/canopy_scene.h"
#include "plantkit/modeling/canopy/organ_placement.h"
#include "plantkit/modeling/canopy/organ_template.h"
#include "plantkit/modeling/inflorescence/inflorescence_model.h"
#include "plantkit/modeling/inflorescence/inflorescence_pattern.h"

namespace plantkit {
namespace canopy {
namespace {

OrganTemplateSpec BlossomSpec() {
  OrganTemplateSpec t;
  t.name = "blossom";
  t.organ = "flower";
  t.shape = "file";
  t.file = "flowers/apple_blossom.json";
  return t;
}

OrganTemplateSpec InflorescenceSpecNamed(const std::string& name,
                                         const std::string& what) {
  OrganTemplateSpec t;
  t.name = name;
  t.organ = "flower";
  t.shape = "inflorescence";
  t.inflorescence = what;
  return t;
}

CanopySpec DataCanopy() {
  CanopySpec c;
  c.base_directory = PLANTKIT_SOURCE_DIR "/examples/data";
  return c;
}

// Drawn triangles per material name, every node's mesh counted once.
std::map<std::string, long> TrianglesByMaterial(const Scene& scene) {
  std::map<std::string, long> out;
  for (size_t k = 0; k < scene.nodes.size(); ++k) {
    if (scene.nodes[k].mesh < 0) continue;
    const int m = scene.MaterialOf(static_cast<int>(k));
    out[m >= 0 ? scene.materials[m].name : ""] +=
        scene.MeshOf(static_cast<int>(k)).num_triangles();
  }
  return out;
}

TEST(OrganParts, FlowerDescriptionKeepsOneColourPerOrganKind) {
  CanopySpec c = DataCanopy();
  c.templates.push_back(BlossomSpec());
  std::vector<OrganTemplate> templates;
  const Status s = BuildOrganTemplates(c, "s.json", &templates);
  ASSERT_TRUE(s.ok()) << s.ToString();
  const OrganTemplate& t = templates[0];
  std::map<std::string, Eigen::Vector4f> colors;
  long triangles = 0;
  for (const OrganPart& p : t.parts) {
    EXPECT_FALSE(p.mesh.empty()) << p.name;
    EXPECT_TRUE(colors.emplace(p.name, p.color).second) << "twice: " << p.name;
    triangles += p.mesh.num_triangles();
  }
  // The parts together are the whole organ.
  EXPECT_EQ(triangles, t.mesh.num_triangles());
  // Colours of examples/data/flowers/apple_blossom.json.
  ASSERT_TRUE(colors.count("petal"));
  ASSERT_TRUE(colors.count("sepal"));
  ASSERT_TRUE(colors.count("receptacle"));
  EXPECT_TRUE((colors["petal"] - Eigen::Vector4f(0.98f, 0.88f, 0.9f, 1.0f))
                  .isZero(1e-6f));
  EXPECT_TRUE((colors["sepal"] - Eigen::Vector4f(0.45f, 0.6f, 0.25f, 1.0f))
                  .isZero(1e-6f));
  EXPECT_TRUE((colors["receptacle"] - Eigen::Vector4f(0.5f, 0.65f, 0.3f, 1.0f))
                  .isZero(1e-6f));
  EXPECT_GE(t.parts.size(), 5u);  // + stamen and pistil materials
  // Every part in the organ frame, standing on the insertion.
  Eigen::Vector3f lo, hi;
  t.mesh.Bounds(&lo, &hi);
  EXPECT_NEAR(lo.x(), 0.0, 1e-7);
  for (const OrganPart& p : t.parts) {
    Eigen::Vector3f plo, phi;
    p.mesh.Bounds(&plo, &phi);
    EXPECT_GE(plo.x(), -1e-7) << p.name;
    EXPECT_LE(phi.x(), hi.x()) << p.name;
  }
}

TEST(OrganParts, PerPartColoursSurvivePlacementAndTheGlb) {
  CanopySpec c = DataCanopy();
  c.templates.push_back(BlossomSpec());
  OrganTemplateSpec blade;
  blade.name = "blade";
  blade.organ = "leaf";
  blade.shape = "leaf";
  c.templates.push_back(blade);
  OrganRule flowers;
  flowers.name = "flowers";
  flowers.organ = "flower";
  flowers.nodes = "top";
  flowers.per_node = 3;
  flowers.phyllotaxis = "whorled";
  flowers.length = 0.03;
  flowers.petiole_length_ratio = 1.5;
  flowers.petiole_radius_ratio = 40;
  OrganRule leaves;
  leaves.name = "leaves";
  leaves.organ = "leaf";
  leaves.length = 0.05;
  c.rules = {flowers, leaves};
  std::vector<OrganTemplate> templates;
  ASSERT_TRUE(BuildOrganTemplates(c, "s.json", &templates).ok());
  std::vector<PlacedOrgan> organs;
  Status s = PlaceOrgans(testing::CanopyTestPlant(), c, templates, {}, "s.json",
                         &organs);
  ASSERT_TRUE(s.ok()) << s.ToString();
  long n_flowers = 0, n_leaves = 0;
  for (const PlacedOrgan& p : organs)
    (p.organ == "flower" ? n_flowers : n_leaves) += 1;
  // Top node of each of the three axes, three flowers each.
  ASSERT_EQ(n_flowers, 9);
  Scene scene;
  CanopySceneSummary summary;
  s = AddOrgansToScene(c, templates, organs, &scene, &summary);
  ASSERT_TRUE(s.ok()) << s.ToString();

  const OrganTemplate& t = templates[0];
  const std::vector<OrganPart> parts = TemplatePartsWithPetiole(t, 1.5, 40);
  ASSERT_EQ(parts.size(), t.parts.size() + 1);  // + the petiole
  EXPECT_EQ(parts.back().name, "petiole");
  // One pool mesh per part of the blossom, one for the blade.
  EXPECT_EQ(summary.pool_meshes, static_cast<int>(parts.size()) + 1);
  EXPECT_EQ(scene.meshes.size(), parts.size() + 1);
  // Drawn triangles by material: every flower draws every part once, in the
  // part's own colour; the blade stays one material.
  std::map<std::string, long> expected;
  for (const OrganPart& p : parts)
    expected["organ_blossom/" + p.name] = n_flowers * p.mesh.num_triangles();
  expected["organ_blade"] =
      n_leaves * TemplateWithPetiole(templates[1], 0, 20).num_triangles();
  EXPECT_EQ(TrianglesByMaterial(scene), expected);
  for (const OrganPart& p : parts) {
    const int m =
        scene.FindOrAddMaterial("organ_blossom/" + p.name, Eigen::Vector4f());
    EXPECT_TRUE((scene.materials[m].base_color - p.color).isZero(0.0f))
        << p.name;
  }
  EXPECT_EQ(summary.expanded_triangles, scene.num_triangles());
  // An organ counts once: tagged flower nodes = flowers, parts untagged
  // children sharing the organ's frame.
  long tagged = 0, children = 0;
  for (const SceneNode& n : scene.nodes) {
    if (n.organ == OrganType::kFlower) ++tagged;
    if (n.parent >= 0 && scene.nodes[n.parent].organ == OrganType::kFlower) {
      ++children;
      EXPECT_EQ(n.organ, OrganType::kNone);
      EXPECT_TRUE(n.transform.IsIdentity());
    }
  }
  EXPECT_EQ(tagged, n_flowers);
  EXPECT_EQ(children, n_flowers * static_cast<long>(parts.size() - 1));
  EXPECT_EQ(summary.organ_nodes, n_flowers + n_leaves);

  // Written and read back: valid, the same triangles per material.
  const std::string dir = testing::TempDir("organ_parts_glb");
  ASSERT_TRUE(WriteScene(dir + "/parts.glb", scene).ok());
  const testing::CommandResult v = testing::ValidateGltf(dir + "/parts.glb");
  EXPECT_EQ(v.exit_code, 0) << v.output;
  Scene back;
  ASSERT_TRUE(ReadScene(dir + "/parts.glb", &back).ok());
  EXPECT_EQ(TrianglesByMaterial(back), expected);
}

// The placed organ's world map: translation, rotation, uniform scale.
Eigen::Affine3d OrganMap(const PlacedOrgan& o) {
  Eigen::Affine3d m = Eigen::Affine3d::Identity();
  m.translate(o.insertion);
  m.rotate(o.orientation);
  m.scale(o.scale);
  return m;
}

TEST(OrganParts, InflorescenceAxisOnXAndFlowersOnThePlacedOrgan) {
  // The catkin's lifted stroke bends away from +Z: its turn onto +X is not
  // the flower's fixed quarter turn.
  CanopySpec c = DataCanopy();
  c.templates.push_back(InflorescenceSpecNamed("catkin", "catkin"));
  std::vector<OrganTemplate> templates;
  Status s = BuildOrganTemplates(c, "s.json", &templates);
  ASSERT_TRUE(s.ok()) << s.ToString();
  const OrganTemplate& t = templates[0];
  inflorescence::InflorescencePattern pattern;
  ASSERT_TRUE(inflorescence::InflorescencePreset("catkin", &pattern));
  const inflorescence::InflorescenceLayout layout =
      inflorescence::LayoutInflorescence(pattern, 2);
  ASSERT_EQ(t.flowers, static_cast<int>(layout.flowers.size()));
  ASSERT_EQ(t.flower_bases.size(), layout.flowers.size());
  ASSERT_GE(t.parts.size(), 3u);  // flower parts and the stems
  const Eigen::Vector3d axis =
      (layout.axes[0].points.back() - layout.axes[0].points.front())
          .normalized();
  EXPECT_LT(axis.z(), 0.99);  // the stroke does not stand on +Z
  for (size_t i = 0; i < layout.flowers.size(); ++i) {
    const Eigen::Vector3d p = layout.flowers[i].position;
    const Eigen::Vector3d q = t.flower_bases[i];
    // A rigid turn about the base putting the axis on +X: distance from the
    // base kept, the position along the axis becomes x.
    EXPECT_NEAR(q.norm(), p.norm(), 1e-6) << i;
    EXPECT_NEAR(q.x(), p.dot(axis), 1e-6) << i;
    EXPECT_GE(q.x(), 0.0);
    EXPECT_LE(q.x(), t.length + 1e-9);
  }

  // Placed by hand far from the origin, turned and scaled: every flower base
  // lands on a vertex of the placed organ's flower parts.
  CanopySpec with_rule = c;
  OrganRule r;
  r.name = "catkins";
  r.organ = "flower";
  with_rule.rules = {r};
  PlacedOrgan o;
  o.rule = 0;
  o.templ = 0;
  o.organ = "flower";
  o.insertion = Eigen::Vector3d(1.0, -2.0, 3.0);
  o.orientation = Eigen::Quaterniond(
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  o.scale = Eigen::Vector3d::Constant(1.5);
  Scene scene;
  s = AddOrgansToScene(with_rule, templates, {o}, &scene);
  ASSERT_TRUE(s.ok()) << s.ToString();
  int organ_node = -1;
  for (size_t k = 0; k < scene.nodes.size(); ++k)
    if (scene.nodes[k].organ == OrganType::kFlower)
      organ_node = static_cast<int>(k);
  ASSERT_GE(organ_node, 0);
  EXPECT_EQ(scene.nodes[organ_node].number_metadata.at("flowers"), t.flowers);
  const std::vector<Eigen::Affine3d> world = scene.WorldTransforms();
  std::vector<Eigen::Vector3f> vertices;
  for (size_t k = 0; k < scene.nodes.size(); ++k) {
    const TriangleMesh m = scene.WorldMesh(static_cast<int>(k), world);
    vertices.insert(vertices.end(), m.positions.begin(), m.positions.end());
  }
  const Eigen::Affine3d map = OrganMap(o);
  // A flower's receptacle rim: within a few mm (x 1.5) of its base.
  for (size_t i = 0; i < t.flower_bases.size(); ++i) {
    const Eigen::Vector3f b = (map * t.flower_bases[i]).cast<float>();
    float nearest = 1e9f;
    for (const Eigen::Vector3f& v : vertices)
      nearest = std::min(nearest, (v - b).norm());
    EXPECT_LT(nearest, 1.5f * 0.002f) << "flower " << i;
  }
  // The organ's axis tip (the template's reach along +X) goes where the
  // organ points.
  const Eigen::Vector3d tip = map * Eigen::Vector3d(t.length, 0, 0);
  EXPECT_NEAR((tip - o.insertion)
                  .normalized()
                  .dot(o.orientation * Eigen::Vector3d::UnitX()),
              1.0, 1e-9);
}

TEST(OrganParts, InflorescenceSpecFileAndPresetCountFlowers) {
  CanopySpec c = DataCanopy();
  c.base_directory = PLANTKIT_SOURCE_DIR "/examples/data/species";
  c.templates.push_back(InflorescenceSpecNamed(
      "cluster", "../inflorescences/apple_cluster.json"));
  c.templates.push_back(InflorescenceSpecNamed("corymb", "corymb"));
  std::vector<OrganTemplate> templates;
  const Status s = BuildOrganTemplates(c, "s.json", &templates);
  ASSERT_TRUE(s.ok()) << s.ToString();
  // The apple cluster: a king flower and four laterals.
  EXPECT_EQ(templates[0].flowers, 5);
  inflorescence::InflorescencePattern corymb;
  ASSERT_TRUE(inflorescence::InflorescencePreset("corymb", &corymb));
  EXPECT_EQ(templates[1].flowers, inflorescence::CountFlowers(corymb));
  for (const OrganTemplate& t : templates) {
    EXPECT_GT(t.length, 0.0) << t.name;
    long triangles = 0;
    for (const OrganPart& p : t.parts) triangles += p.mesh.num_triangles();
    EXPECT_EQ(triangles, t.mesh.num_triangles()) << t.name;
    std::set<std::string> names;
    for (const OrganPart& p : t.parts)
      EXPECT_TRUE(names.insert(p.name).second) << t.name << ": " << p.name;
    EXPECT_TRUE(names.count("stem")) << t.name;
  }
  // The default models (bud, open) share organ words: named by model.
  bool by_model = false;
  for (const OrganPart& p : templates[1].parts)
    by_model |= p.name == "open/petal";
  EXPECT_TRUE(by_model);
}

TEST(OrganParts, BadInflorescenceFieldsNameTheJsonPath) {
  const std::string dir = testing::TempDir("organ_parts_bad");
  {
    std::ofstream bad(dir + "/bad.json");
    bad << R"({"preset": "raceme", "levels": [{"laterals": -3}]})";
    std::ofstream flower(dir + "/bad_flower.json");
    flower << R"({"preset": "raceme", "flowers": ["nowhere.json"]})";
  }
  CanopySpec c;
  c.base_directory = dir;
  c.templates.push_back(InflorescenceSpecNamed("a", "no-such-pattern"));
  std::vector<OrganTemplate> templates;
  Status s = BuildOrganTemplates(c, "s.json", &templates);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("s.json: /organs/templates/0/inflorescence: "
                             "unknown preset 'no-such-pattern'"),
            std::string::npos)
      << s.message();
  c.templates[0].inflorescence = "bad.json";
  s = BuildOrganTemplates(c, "s.json", &templates);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("s.json: /organs/templates/0/inflorescence: "
                             "'bad.json'"),
            std::string::npos)
      << s.message();
  EXPECT_NE(s.message().find("levels[0].laterals"), std::string::npos)
      << s.message();
  c.templates[0].inflorescence = "missing.json";
  s = BuildOrganTemplates(c, "s.json", &templates);
  EXPECT_NE(s.message().find("/organs/templates/0/inflorescence: "
                             "'missing.json'"),
            std::string::npos)
      << s.message();
  c.templates[0].inflorescence = "bad_flower.json";
  s = BuildOrganTemplates(c, "s.json", &templates);
  EXPECT_NE(s.message().find("/organs/templates/0/inflorescence: "
                             "'bad_flower.json': flowers[0]"),
            std::string::npos)
      << s.message();
}

}  // namespace
}  // namespace canopy
}  // namespace plantkit
