// Flower instancing of the inflorescence model: each (flower model, material
// group) is one template mesh of the scene pool, placed by the flower nodes.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "common/test_util.h"
#include "plantkit/data_formats/scene_io.h"
#include "plantkit/modeling/inflorescence/inflorescence_model.h"
#include "plantkit/modeling/inflorescence/inflorescence_pattern.h"

namespace plantkit {
namespace inflorescence {
namespace {

InflorescencePattern Preset(const std::string& name) {
  InflorescencePattern p;
  EXPECT_TRUE(InflorescencePreset(name, &p)) << name;
  return p;
}

// A compound raceme of `flowers` flowers (laterals of 20), as in the bench.
InflorescencePattern CompoundRaceme(int flowers) {
  InflorescencePattern p = Preset("compound-raceme");
  p.levels[0].laterals = flowers / 20;
  p.levels[0].axis_length = 0.02 * (flowers / 20);
  p.levels[1].laterals = 20;
  return p;
}

// The flower index of a node named "flower_<i>" or "flower_<i>_<part>".
int FlowerIndex(const SceneNode& n) {
  const std::string prefix = "flower_";
  if (n.organ != OrganType::kFlower || n.name.rfind(prefix, 0) != 0) return -1;
  return std::stoi(n.name.substr(prefix.size()));
}

TEST(InflorescenceInstancing, EveryPresetStoresOneMeshPerFlowerTemplate) {
  const std::vector<FlowerModel> models = DefaultFlowerModels();
  size_t groups = 0;  // distinct materials per model, summed
  for (const FlowerModel& m : models) {
    std::set<int> materials;
    for (size_t k = 0; k < m.scene.nodes.size(); ++k) {
      if (m.scene.nodes[k].mesh >= 0)
        materials.insert(m.scene.MaterialOf(static_cast<int>(k)));
    }
    groups += materials.size();
  }
  for (const std::string& name : InflorescencePresetNames()) {
    Scene scene;
    InflorescenceSummary summary;
    ASSERT_TRUE(BuildInflorescence(Preset(name), models, InflorescenceOptions(),
                                   &scene, &summary)
                    .ok())
        << name;
    std::set<int> flower_meshes, other_meshes;
    std::map<int, std::string> model_of_mesh;
    for (const SceneNode& n : scene.nodes) {
      ASSERT_GE(n.mesh, 0) << name << " " << n.name;
      if (n.organ == OrganType::kFlower) {
        flower_meshes.insert(n.mesh);
        // A template belongs to one flower model.
        const std::string& model = n.string_metadata.at("model");
        const auto [it, added] = model_of_mesh.emplace(n.mesh, model);
        EXPECT_EQ(it->second, model) << name << " " << n.name;
      } else {
        other_meshes.insert(n.mesh);
      }
    }
    // Axes and curved pedicels own their mesh, straight pedicels share a
    // unit tube; flowers share a few templates.
    EXPECT_EQ(other_meshes.size(),
              static_cast<size_t>(summary.axes - summary.instanced_pedicels +
                                  summary.pedicel_templates))
        << name;
    EXPECT_LE(summary.pedicel_templates, 1) << name;
    EXPECT_EQ(flower_meshes.size(), static_cast<size_t>(summary.templates))
        << name;
    EXPECT_LE(flower_meshes.size(), groups) << name;
    EXPECT_EQ(scene.meshes.size(), other_meshes.size() + flower_meshes.size())
        << name;
    EXPECT_EQ(scene.num_triangles(), summary.triangles) << name;
    EXPECT_EQ(scene.num_stored_triangles(), summary.stored_triangles) << name;
    if (summary.flowers > summary.templates)
      EXPECT_LT(summary.stored_triangles, summary.triangles) << name;
  }
}

// Each instanced flower draws exactly the flower model moved by its placement
// (what the former per-flower copies held): same triangle count and the same
// vertex sum R * size * sum(p) + n * t, independent of vertex order.
TEST(InflorescenceInstancing, InstancedFlowersDrawTheirPlacedModel) {
  const std::vector<FlowerModel> models = DefaultFlowerModels();
  for (const char* name : {"raceme", "compound-umbel", "dichasium", "head"}) {
    const InflorescencePattern pattern = Preset(name);
    const InflorescenceLayout layout =
        LayoutInflorescence(pattern, static_cast<int>(models.size()));
    Scene scene;
    ASSERT_TRUE(BuildInflorescence(pattern, models, InflorescenceOptions(),
                                   &scene, nullptr)
                    .ok())
        << name;
    const std::vector<Eigen::Affine3d> world = scene.WorldTransforms();
    std::vector<Eigen::Vector3d> sum(layout.flowers.size(),
                                     Eigen::Vector3d::Zero());
    std::vector<long long> vertices(layout.flowers.size(), 0);
    std::vector<long long> triangles(layout.flowers.size(), 0);
    for (size_t k = 0; k < scene.nodes.size(); ++k) {
      const int i = FlowerIndex(scene.nodes[k]);
      if (i < 0) continue;
      ASSERT_LT(static_cast<size_t>(i), layout.flowers.size());
      const TriangleMesh mesh = scene.WorldMesh(static_cast<int>(k), world);
      for (const Eigen::Vector3f& p : mesh.positions)
        sum[i] += p.cast<double>();
      vertices[i] += mesh.num_vertices();
      triangles[i] += mesh.num_triangles();
    }
    for (size_t i = 0; i < layout.flowers.size(); ++i) {
      const FlowerPlacement& f = layout.flowers[i];
      const TriangleMesh model = models[f.model].scene.Merged();
      Eigen::Vector3d model_sum = Eigen::Vector3d::Zero();
      for (const Eigen::Vector3f& p : model.positions)
        model_sum += p.cast<double>();
      const Eigen::Vector3d expected =
          f.rotation * (f.size * model_sum) +
          static_cast<double>(model.num_vertices()) * f.position;
      ASSERT_EQ(vertices[i], model.num_vertices()) << name << " flower " << i;
      EXPECT_EQ(triangles[i], model.num_triangles()) << name << " flower " << i;
      // float vertices: 1e-6 m per vertex
      EXPECT_LT((sum[i] - expected).norm(), 1e-6 * model.num_vertices())
          << name << " flower " << i;
    }
  }
}

TEST(InflorescenceInstancing, ThousandFlowersGlbHoldsEachTemplateOnce) {
  const std::vector<FlowerModel> models = DefaultFlowerModels();
  Scene scene;
  InflorescenceSummary summary;
  ASSERT_TRUE(BuildInflorescence(CompoundRaceme(1000), models,
                                 InflorescenceOptions(), &scene, &summary)
                  .ok());
  ASSERT_EQ(summary.flowers, 1000);
  const std::string dir = testing::TempDir("inflorescence_instancing");
  for (bool gpu : {false, true}) {
    const std::string path = dir + (gpu ? "/gpu.glb" : "/nodes.glb");
    SceneWriteOptions options;
    options.gpu_instancing = gpu;
    ASSERT_TRUE(WriteScene(path, scene, options).ok());
    const testing::CommandResult v = testing::ValidateGltf(path);
    EXPECT_EQ(v.exit_code, 0) << v.output;
    Scene back;
    ASSERT_TRUE(ReadScene(path, &back).ok());
    // One glTF mesh per pool mesh: axes plus the flower templates.
    EXPECT_EQ(back.meshes.size(), scene.meshes.size()) << gpu;
    EXPECT_EQ(back.num_triangles(), scene.num_triangles()) << gpu;
    EXPECT_EQ(back.num_stored_triangles(), scene.num_stored_triangles()) << gpu;
    int flowers = 0;
    for (const SceneNode& n : back.nodes)
      flowers += n.organ == OrganType::kFlower && n.mesh >= 0 &&
                 !n.string_metadata.count("part");
    // With EXT_mesh_gpu_instancing each instance reads back as a child of the
    // instancing node; every flower's first part is still there.
    EXPECT_GE(flowers, 1000) << gpu;
    // World geometry survives (bounding box to float precision).
    const TriangleMesh a = scene.Merged(), b = back.Merged();
    ASSERT_EQ(a.num_vertices(), b.num_vertices());
    Eigen::AlignedBox3f box_a, box_b;
    for (const auto& p : a.positions) box_a.extend(p);
    for (const auto& p : b.positions) box_b.extend(p);
    EXPECT_LT((box_a.min() - box_b.min()).norm(), 1e-5) << gpu;
    EXPECT_LT((box_a.max() - box_b.max()).norm(), 1e-5) << gpu;
  }
}

}  // namespace
}  // namespace inflorescence
}  // namespace plantkit
