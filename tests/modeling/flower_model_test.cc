#include "plantkit/modeling/flower/flower_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "common/test_util.h"
#include "plantkit/data_formats/scene_io.h"
#include "plantkit/modeling/flower/flower_description.h"
#include "plantkit/modeling/flower/receptacle.h"

namespace plantkit {
namespace flower {
namespace {

Scene Build(const std::string& formula,
            FlowerOptions options = FlowerOptions(),
            FlowerSummary* summary = nullptr) {
  FlowerDescription d;
  Status s = FlowerDescriptionFromFormula(formula, &d);
  EXPECT_TRUE(s.ok()) << s.message();
  Scene scene;
  s = BuildFlower(d, options, &scene, summary);
  EXPECT_TRUE(s.ok()) << s.message();
  return scene;
}

// Organs per kind from the node tags (a stamen is its filament node).
std::map<std::string, int> CountOrgans(const Scene& scene) {
  std::map<std::string, int> n;
  for (const SceneNode& node : scene.nodes) {
    const std::string organ = node.string_metadata.at("organ");
    auto part = node.string_metadata.find("part");
    if (part != node.string_metadata.end() && part->second == "anther")
      continue;
    auto count = node.number_metadata.find("count");
    n[organ] += count != node.number_metadata.end()
                    ? static_cast<int>(count->second)
                    : 1;
  }
  return n;
}

Eigen::Vector3f Centroid(const TriangleMesh& m) {
  Eigen::Vector3f c = Eigen::Vector3f::Zero();
  for (const Eigen::Vector3f& p : m.positions) c += p;
  return c / static_cast<float>(m.positions.size());
}

TEST(FlowerModel, OrganCountsPerFormula) {
  struct Case {
    const char* formula;
    int sepal, petal, stamen, pistil;
  } cases[] = {
      {"* P3+3 A3+3 G(3)", 0, 6, 6, 1},     // lily
      {"* K4 C4 A2+4 G(2)", 4, 4, 6, 1},    // Brassica rapa
      {"* K5 C5 A∞ ^G(5)", 5, 5, -1, 1},    // apple
      {"* K(5) C(5) A5 Ḡ(3)", 5, 5, 5, 1},  // Campanula, fused corolla
  };
  for (const Case& c : cases) {
    FlowerSummary summary;
    const Scene scene = Build(c.formula, FlowerOptions(), &summary);
    std::map<std::string, int> n = CountOrgans(scene);
    EXPECT_EQ(n["sepal"], c.sepal) << c.formula;
    EXPECT_EQ(n["petal"], c.petal) << c.formula;
    if (c.stamen >= 0) EXPECT_EQ(n["stamen"], c.stamen) << c.formula;
    EXPECT_EQ(n["pistil"], c.pistil) << c.formula;
    EXPECT_EQ(n["receptacle"], 1) << c.formula;
    EXPECT_EQ(summary.sepals, c.sepal);
    EXPECT_EQ(summary.petals, c.petal);
    EXPECT_EQ(summary.pistils, c.pistil);
    EXPECT_EQ(summary.scene_nodes, static_cast<int>(scene.nodes.size()));
  }
  // Buttercup: indefinite stamens and carpels fill their bands on the dome.
  FlowerSummary summary;
  const Scene buttercup = Build("* K5 C5 A∞ G∞", FlowerOptions(), &summary);
  EXPECT_GT(summary.stamens, 20);
  EXPECT_GT(summary.pistils, 5);
}

TEST(FlowerModel, WhorlsSitInOrderOnTheReceptacle) {
  // Organ bases: the farther out the whorl, the farther along the receptacle
  // profile from the apex (here a dome: lower and wider).
  FlowerDescription d;
  ASSERT_TRUE(FlowerDescriptionFromFormula("* K5 C5 A10 G1", &d).ok());
  const Receptacle rec = Receptacle::Default(
      d.diagram.ovary, d.receptacle.radius, d.receptacle.height);
  Scene scene;
  ASSERT_TRUE(BuildFlower(d, FlowerOptions(), &scene).ok());
  std::map<std::string, double> base_radius;
  for (const SceneNode& node : scene.nodes) {
    const std::string organ = node.string_metadata.at("organ");
    if (organ == "receptacle" ||
        node.string_metadata.count("part") &&
            node.string_metadata.at("part") == "anther")
      continue;
    // The lowest vertex is near the organ's base.
    double r = 1e9;
    for (const Eigen::Vector3f& p : scene.meshes[node.mesh].geometry.positions)
      r = std::min<double>(r, std::hypot(p.x(), p.y()));
    base_radius[organ] = std::max(base_radius[organ], r);
  }
  EXPECT_LT(base_radius["pistil"], base_radius["stamen"]);
  EXPECT_LT(base_radius["stamen"], base_radius["petal"]);
  EXPECT_LT(base_radius["petal"], base_radius["sepal"]);
  EXPECT_LE(base_radius["sepal"], d.receptacle.radius * 1.01);
}

TEST(FlowerModel, NodesAreNamedAndTagged) {
  const Scene scene = Build("* K5 C5 A5 G1");
  std::set<std::string> names;
  for (const SceneNode& node : scene.nodes) {
    EXPECT_TRUE(names.insert(node.name).second) << "duplicate " << node.name;
    EXPECT_TRUE(node.string_metadata.count("organ"));
    EXPECT_TRUE(node.number_metadata.count("whorl"));
    EXPECT_TRUE(node.number_metadata.count("index"));
    EXPECT_GE(scene.meshes[node.mesh].material, 0);
    EXPECT_EQ(scene.meshes[node.mesh].geometry.uvs.size(),
              scene.meshes[node.mesh].geometry.positions.size())
        << node.name;
    EXPECT_EQ(scene.meshes[node.mesh].geometry.normals.size(),
              scene.meshes[node.mesh].geometry.positions.size())
        << node.name;
  }
  EXPECT_TRUE(names.count("sepal_w0_0"));
  EXPECT_TRUE(names.count("petal_w1_4"));
  EXPECT_TRUE(names.count("stamen_w2_3"));
  EXPECT_TRUE(names.count("stamen_w2_3_anther"));
  EXPECT_TRUE(names.count("pistil_w3_0"));
  EXPECT_TRUE(names.count("receptacle"));
}

TEST(FlowerModel, ConnateCorollaIsOneWatertightTube) {
  FlowerOptions options;
  options.resolution.two_sided = false;
  FlowerDescription d;
  ASSERT_TRUE(FlowerDescriptionFromFormula("* K5 C(5) A5 G(3)", &d).ok());
  d.petal.tube_fraction = 0.6;
  Scene scene;
  ASSERT_TRUE(BuildFlower(d, options, &scene).ok());
  const SceneNode* corolla = nullptr;
  for (const SceneNode& node : scene.nodes) {
    if (node.name == "corolla_w1") corolla = &node;
  }
  ASSERT_NE(corolla, nullptr);
  EXPECT_EQ(corolla->number_metadata.at("connate"), 1.0);
  EXPECT_EQ(corolla->number_metadata.at("count"), 5.0);
  // Boundary edges (used by one triangle) exist only at the base ring and
  // above the tube (the free lobes): the tube itself has no seam.
  const TriangleMesh& m = scene.meshes[corolla->mesh].geometry;
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (size_t t = 0; t < m.indices.size(); t += 3) {
    for (int k = 0; k < 3; ++k) {
      std::uint32_t a = m.indices[t + k], b = m.indices[t + (k + 1) % 3];
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
  }
  int base_edges = 0;
  for (const auto& e : edges) {
    EXPECT_LE(e.second, 2);
    if (e.second != 1) continue;
    const float va = m.uvs[e.first.first].y(), vb = m.uvs[e.first.second].y();
    if (va == 0.0f && vb == 0.0f) {
      ++base_edges;
      continue;
    }
    EXPECT_GT(std::max(va, vb), 0.6f)
        << "seam in the tube at v = " << va << ", " << vb;
  }
  // The base is one closed ring: 5 petals x (columns - 1) edges.
  EXPECT_EQ(base_edges, 5 * (options.resolution.lamina_across - 1));
  // Shared vertices: fewer than 5 separate petals would have.
  EXPECT_LT(m.num_vertices(), 5 * options.resolution.lamina_across *
                                  options.resolution.lamina_along);
}

double PointTriangleDistance(const Eigen::Vector3d& p,
                             const Eigen::Vector3d& a,
                             const Eigen::Vector3d& b,
                             const Eigen::Vector3d& c) {
  // Closest point by sampling barycentric coordinates finely (test helper).
  double best = 1e9;
  const int n = 24;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; i + j <= n; ++j) {
      const double u = static_cast<double>(i) / n,
                   v = static_cast<double>(j) / n;
      best = std::min(best, (p - (a + u * (b - a) + v * (c - a))).norm());
    }
  }
  return best;
}

TEST(FlowerModel, AdnateStamensStartOnTheirPetal) {
  FlowerOptions options;
  options.resolution.two_sided = false;
  for (const char* formula : {"* K(5) [C(5) A5] G(5)", "* K5 C5_A5 G1"}) {
    FlowerDescription d;
    ASSERT_TRUE(FlowerDescriptionFromFormula(formula, &d).ok());
    Scene scene;
    ASSERT_TRUE(BuildFlower(d, options, &scene).ok());
    std::vector<const SceneNode*> petals, filaments;
    for (const SceneNode& node : scene.nodes) {
      if (node.string_metadata.at("organ") == "petal") petals.push_back(&node);
      auto part = node.string_metadata.find("part");
      if (part != node.string_metadata.end() && part->second == "filament")
        filaments.push_back(&node);
    }
    ASSERT_EQ(filaments.size(), 5u) << formula;
    for (const SceneNode* f : filaments) {
      EXPECT_EQ(f->number_metadata.at("adnate_to"), 1.0);
      // The filament's first ring (its base) centre.
      Eigen::Vector3d base = Eigen::Vector3d::Zero();
      const int sides = options.resolution.stamen_sides;
      for (int k = 0; k <= sides; ++k)
        base += scene.meshes[f->mesh].geometry.positions[k].cast<double>();
      base /= sides + 1;
      double distance = 1e9;
      for (const SceneNode* p : petals) {
        const TriangleMesh& m = scene.meshes[p->mesh].geometry;
        for (size_t t = 0; t < m.indices.size(); t += 3) {
          distance = std::min(
              distance, PointTriangleDistance(
                            base, m.positions[m.indices[t]].cast<double>(),
                            m.positions[m.indices[t + 1]].cast<double>(),
                            m.positions[m.indices[t + 2]].cast<double>()));
        }
      }
      // On the petal, lifted by the filament radius.
      EXPECT_LT(distance, 2.0 * d.stamen.filament_radius)
          << formula << " " << f->name;
    }
  }
}

TEST(FlowerModel, InferiorOvarySitsBelowThePerianth) {
  const Scene apple = Build("* K5 C5 A20 ^G(5)");
  double pistil_base = 1e9, petal_base = 1e9;
  for (const SceneNode& node : apple.nodes) {
    const std::string organ = node.string_metadata.at("organ");
    double zmin = 1e9;
    for (const Eigen::Vector3f& p : apple.meshes[node.mesh].geometry.positions)
      zmin = std::min<double>(zmin, p.z());
    if (organ == "pistil") pistil_base = std::min(pistil_base, zmin);
    if (organ == "petal") petal_base = std::min(petal_base, zmin);
  }
  EXPECT_LT(pistil_base, petal_base);
}

TEST(FlowerModel, GlbOfEveryKindValidates) {
  const std::string dir = testing::TempDir("flower_model_glb");
  int i = 0;
  for (const char* formula : {"* P3+3 A3+3 G(3)", "* K5 C5 A∞ G∞",
                              "↑ K(5) C(5)_A4 G(2)", "* Br2 K5 C5 A10 G5"}) {
    const Scene scene = Build(formula);
    const std::string path = dir + "/flower" + std::to_string(i++) + ".glb";
    ASSERT_TRUE(WriteScene(path, scene).ok());
    const testing::CommandResult v = testing::ValidateGltf(path);
    EXPECT_EQ(v.exit_code, 0) << formula << "\n" << v.output;
  }
}

TEST(FlowerModel, DeterministicAndMergedMeshMatchesTheScene) {
  FlowerDescription d;
  ASSERT_TRUE(FlowerDescriptionFromFormula("* K5 C5 A∞ G∞", &d).ok());
  d.petal.noise = 0.0005;
  Scene a, b;
  ASSERT_TRUE(BuildFlower(d, FlowerOptions(), &a).ok());
  ASSERT_TRUE(BuildFlower(d, FlowerOptions(), &b).ok());
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  for (size_t i = 0; i < a.nodes.size(); ++i) {
    ASSERT_EQ(a.MeshOf(i).positions, b.MeshOf(i).positions);
  }
  TriangleMesh merged;
  FlowerSummary summary;
  ASSERT_TRUE(BuildFlowerMesh(d, FlowerOptions(), &merged, &summary).ok());
  EXPECT_EQ(merged.num_triangles(), a.num_triangles());
  EXPECT_EQ(summary.triangles, a.num_triangles());
}

TEST(FlowerModel, BadDescriptionsNameTheField) {
  FlowerDescription d;
  ASSERT_TRUE(FlowerDescriptionFromFormula("K5 C5", &d).ok());
  d.petal.width = -1;
  Scene scene;
  Status s = BuildFlower(d, FlowerOptions(), &scene);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("petal.width"), std::string::npos) << s.message();
  EXPECT_TRUE(scene.nodes.empty());
  ASSERT_TRUE(FlowerDescriptionFromFormula("K5 C5", &d).ok());
  FlowerOptions options;
  options.resolution.lamina_across = 1;
  s = BuildFlower(d, options, &scene);
  EXPECT_NE(s.message().find("lamina_across"), std::string::npos)
      << s.message();
}

}  // namespace
}  // namespace flower
}  // namespace plantkit
