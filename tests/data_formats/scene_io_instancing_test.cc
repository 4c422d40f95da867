// Instancing and hierarchy through the writers and readers: shared meshes are
// stored once in glTF, expanded in OBJ/PLY, and every reader fills the same
// Scene types.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "common/test_util.h"
#include "data_formats/scene_io_test_util.h"
#include "plantkit/data_formats/scene_io.h"

namespace plantkit {
namespace {

using testing::GridMesh;
using testing::TempDir;

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

nlohmann::json GlbJson(const std::string& path) {
  const std::string bytes = ReadBytes(path);
  std::uint32_t json_length = 0;
  if (bytes.size() < 20) return nlohmann::json();
  std::memcpy(&json_length, bytes.data() + 12, 4);
  return nlohmann::json::parse(bytes.substr(20, json_length));
}

// A plant of `num_axes` axes carrying `per_axis` leaves each, every leaf an
// instance of one 16-triangle blade, with seeded random poses and sizes.
Scene LeafScene(int num_axes, int per_axis) {
  Scene scene;
  const int leaf_material =
      scene.FindOrAddMaterial("leaf", Eigen::Vector4f(0.2f, 0.6f, 0.15f, 1.0f));
  const int blade = scene.AddMesh(
      GridMesh(4, 2, Eigen::Vector3f(0, -0.01f, 0),
               Eigen::Vector3f(0.05f, 0, 0), Eigen::Vector3f(0, 0.02f, 0)),
      leaf_material, "leaf_blade");
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  SceneNode plant;
  plant.name = "plant";
  const int p = scene.AddNode(plant);
  for (int a = 0; a < num_axes; ++a) {
    SceneNode axis;
    axis.name = "axis_" + std::to_string(a);
    axis.parent = p;
    axis.transform.translation = Eigen::Vector3d(0.1 * a, 0, 0);
    const int ai = scene.AddNode(axis);
    for (int k = 0; k < per_axis; ++k) {
      SceneNode leaf;
      leaf.name = "leaf_" + std::to_string(a) + "_" + std::to_string(k);
      leaf.parent = ai;
      leaf.mesh = blade;
      leaf.organ = OrganType::kLeaf;
      leaf.number_metadata["rank"] = per_axis - k;
      leaf.transform.translation = Eigen::Vector3d(u(rng), u(rng), 1 + u(rng));
      leaf.transform.rotation =
          Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
      const double s = 1.0 + 0.5 * u(rng);
      leaf.transform.scale = Eigen::Vector3d(s, s, s);
      scene.AddNode(leaf);
    }
  }
  return scene;
}

void ExpectSameWorldGeometry(const Scene& expected,
                             const Scene& actual,
                             float tolerance) {
  const TriangleMesh a = expected.Merged();
  const TriangleMesh b = actual.Merged();
  ASSERT_EQ(a.num_vertices(), b.num_vertices());
  ASSERT_EQ(a.indices, b.indices);
  float worst = 0.0f;
  for (int i = 0; i < a.num_vertices(); ++i) {
    worst = std::max(worst, (a.positions[i] - b.positions[i]).norm());
  }
  EXPECT_LE(worst, tolerance);
}

TEST(SceneIoInstancing, TenThousandLeavesWriteOneMesh) {
  const std::string dir = TempDir("scene_io_instancing_10k");
  const Scene scene = LeafScene(100, 100);
  ASSERT_EQ(scene.nodes.size(), 1u + 100u + 10000u);
  ASSERT_EQ(scene.num_triangles(), 16 * 10000);
  const std::string path = dir + "/leaves.glb";
  ASSERT_TRUE(WriteScene(path, scene).ok());
  const testing::CommandResult r = testing::ValidateGltf(path);
  EXPECT_EQ(r.exit_code, 0) << r.output;

  const nlohmann::json json = GlbJson(path);
  ASSERT_EQ(json["meshes"].size(), 1u);
  ASSERT_EQ(json["nodes"].size(), 10101u);
  // One position accessor for the one blade, not one per leaf.
  EXPECT_EQ(json["accessors"].size(), 4u);  // POSITION NORMAL TEXCOORD indices
  EXPECT_EQ(json["nodes"][0]["children"].size(), 100u);
  EXPECT_EQ(json["nodes"][1]["children"].size(), 100u);
  EXPECT_EQ(json["nodes"][2]["mesh"], 0);
  EXPECT_EQ(json["nodes"][2]["extras"]["organ"], "leaf");
  EXPECT_EQ(json["scenes"][0]["nodes"].size(), 1u);

  Scene back;
  ASSERT_TRUE(ReadScene(path, &back).ok());
  ASSERT_EQ(back.meshes.size(), 1u);
  ASSERT_EQ(back.nodes.size(), scene.nodes.size());
  for (size_t k = 0; k < scene.nodes.size(); ++k) {
    EXPECT_EQ(back.nodes[k].parent, scene.nodes[k].parent);
    EXPECT_EQ(back.nodes[k].mesh, scene.nodes[k].mesh);
    EXPECT_EQ(back.nodes[k].organ, scene.nodes[k].organ);
    EXPECT_EQ(back.nodes[k].name, scene.nodes[k].name);
  }
  EXPECT_EQ(back.num_stored_triangles(), 16);
  EXPECT_EQ(back.num_triangles(), scene.num_triangles());
  testing::ExpectSameMesh(scene.meshes[0].geometry, back.meshes[0].geometry);
  ExpectSameWorldGeometry(scene, back, 1e-5f);
}

TEST(SceneIoInstancing, GpuInstancingIsValidAndReadsBackExpanded) {
  const std::string dir = TempDir("scene_io_gpu_instancing");
  const Scene scene = LeafScene(10, 50);
  SceneWriteOptions options;
  options.gpu_instancing = true;
  const std::string path = dir + "/leaves.glb";
  ASSERT_TRUE(WriteScene(path, scene, options).ok());
  const testing::CommandResult r = testing::ValidateGltf(path);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json json = GlbJson(path);
  ASSERT_EQ(json["meshes"].size(), 1u);
  ASSERT_EQ(json["extensionsUsed"],
            nlohmann::json::array({"EXT_mesh_gpu_instancing"}));
  // plant + 10 axes + one instancing node per axis.
  ASSERT_EQ(json["nodes"].size(), 21u);
  const nlohmann::json& group = json["nodes"][2];
  EXPECT_EQ(group["extras"]["instances"], 50);
  const int translations = group["extensions"]["EXT_mesh_gpu_instancing"]
                                ["attributes"]["TRANSLATION"];
  EXPECT_EQ(json["accessors"][translations]["count"], 50);

  Scene back;
  ASSERT_TRUE(ReadScene(path, &back).ok());
  EXPECT_EQ(back.meshes.size(), 1u);
  EXPECT_EQ(back.num_triangles(), scene.num_triangles());
  // float32 instance transforms: sub-micrometre differences.
  ExpectSameWorldGeometry(scene, back, 1e-5f);
}

// A multi-part organ (a flower: petals, then its stamens and pistil as
// untagged child nodes drawn in its frame) instances too: one instancing
// node per part, beside the organ's, with the same per-instance transforms.
TEST(SceneIoInstancing, GpuInstancingCollapsesMultiPartOrgans) {
  const std::string dir = TempDir("scene_io_gpu_instancing_parts");
  Scene scene = LeafScene(6, 20);
  const int stamens = scene.AddMesh(
      GridMesh(1, 3, Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(0.002f, 0, 0),
               Eigen::Vector3f(0, 0, 0.01f)),
      scene.FindOrAddMaterial("stamen", Eigen::Vector4f(1, 0.9f, 0.2f, 1)),
      "flower/stamens");
  const int pistil = scene.AddMesh(
      GridMesh(2, 2, Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(0.003f, 0, 0),
               Eigen::Vector3f(0, 0.003f, 0.012f)),
      scene.FindOrAddMaterial("pistil", Eigen::Vector4f(0.4f, 0.8f, 0.3f, 1)),
      "flower/pistil");
  const size_t organs = scene.nodes.size();
  for (size_t k = 0; k < organs; ++k) {
    if (scene.nodes[k].organ != OrganType::kLeaf) continue;
    scene.nodes[k].organ = OrganType::kFlower;
    scene.nodes[k].number_metadata["flowers"] = 5;  // an inflorescence
    for (int part : {stamens, pistil}) {
      SceneNode child;
      child.name = scene.nodes[k].name + "/" + scene.meshes[part].name;
      child.parent = static_cast<int>(k);
      child.mesh = part;
      scene.AddNode(std::move(child));
    }
  }
  SceneWriteOptions options;
  options.gpu_instancing = true;
  const std::string path = dir + "/flowers.glb";
  ASSERT_TRUE(WriteScene(path, scene, options).ok());
  const testing::CommandResult r = testing::ValidateGltf(path);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json json = GlbJson(path);
  ASSERT_EQ(json["meshes"].size(), 3u);
  // plant + 6 axes + per axis one instancing node for the organ and one per
  // part.
  ASSERT_EQ(json["nodes"].size(), 1u + 6u + 6u * 3u);
  int organ_groups = 0, part_groups = 0;
  for (const nlohmann::json& node : json["nodes"]) {
    if (!node.contains("extensions")) continue;
    const nlohmann::json& extras = node["extras"];
    if (extras.contains("instances")) {
      ++organ_groups;
      EXPECT_EQ(extras["instances"], 20);
      EXPECT_EQ(extras["organ"], "flower");
    } else {
      ++part_groups;
      EXPECT_EQ(extras["part_of_instances"], 20);
      EXPECT_FALSE(extras.contains("organ"));
    }
  }
  EXPECT_EQ(organ_groups, 6);
  EXPECT_EQ(part_groups, 12);

  Scene back;
  ASSERT_TRUE(ReadScene(path, &back).ok());
  EXPECT_EQ(back.num_triangles(), scene.num_triangles());
  int organ_nodes = 0;
  double flowers = 0;
  for (const SceneNode& node : back.nodes) {
    if (node.organ == OrganType::kNone) continue;
    EXPECT_EQ(node.organ, OrganType::kFlower);
    EXPECT_GE(node.mesh, 0) << node.name;
    ++organ_nodes;
    flowers += node.number_metadata.count("flowers")
                   ? node.number_metadata.at("flowers")
                   : 0.0;
  }
  EXPECT_EQ(organ_nodes, 6 * 20);       // each organ counted once
  EXPECT_EQ(flowers, 6 * 20 * 5);  // and keeps its flower count
  // Per mesh, the world geometry of the nodes drawing it, in node order.
  const auto world_of = [](const Scene& s, const std::string& mesh_name) {
    const std::vector<Eigen::Affine3d> world = s.WorldTransforms();
    TriangleMesh merged;
    for (size_t k = 0; k < s.nodes.size(); ++k) {
      const int m = s.nodes[k].mesh;
      if (m >= 0 && s.meshes[m].name == mesh_name)
        merged.Append(s.WorldMesh(static_cast<int>(k), world));
    }
    return merged;
  };
  for (const char* name : {"leaf_blade", "flower/stamens", "flower/pistil"}) {
    const TriangleMesh a = world_of(scene, name);
    const TriangleMesh b = world_of(back, name);
    ASSERT_EQ(a.num_vertices(), b.num_vertices()) << name;
    ASSERT_GT(a.num_vertices(), 0) << name;
    float worst = 0.0f;
    for (int i = 0; i < a.num_vertices(); ++i)
      worst = std::max(worst, (a.positions[i] - b.positions[i]).norm());
    EXPECT_LE(worst, 1e-5f) << name;
  }

  // A part with a transform of its own is not a plain part: its organ is
  // written as a node with its part children, the others still instance.
  scene.nodes.back().transform.translation.x() = 0.01;
  ASSERT_TRUE(WriteScene(dir + "/moved.glb", scene, options).ok());
  EXPECT_EQ(testing::ValidateGltf(dir + "/moved.glb").exit_code, 0);
  const nlohmann::json moved = GlbJson(dir + "/moved.glb");
  int instanced = 0, expanded = 0;
  for (const nlohmann::json& node : moved["nodes"]) {
    if (node.contains("extras") && node["extras"].contains("instances"))
      instanced += node["extras"]["instances"].get<int>();
    if (node.contains("children") && node.contains("mesh")) {
      ++expanded;
      EXPECT_EQ(node["children"].size(), 2u);
    }
  }
  EXPECT_EQ(instanced, 6 * 20 - 1);
  EXPECT_EQ(expanded, 1);
}

// OBJ and PLY have no instancing: every node's mesh is written in scene
// coordinates, and the OBJ's own face count (counted here from its lines)
// equals the expanded count.
TEST(SceneIoInstancing, ObjAndPlyExpandInstances) {
  const std::string dir = TempDir("scene_io_instancing_expand");
  const Scene scene = LeafScene(5, 20);
  ASSERT_TRUE(WriteScene(dir + "/leaves.obj", scene).ok());
  std::istringstream obj(ReadBytes(dir + "/leaves.obj"));
  int faces = 0, objects = 0;
  for (std::string line; std::getline(obj, line);) {
    faces += line.rfind("f ", 0) == 0;
    objects += line.rfind("o ", 0) == 0;
  }
  EXPECT_EQ(faces, scene.num_triangles());
  EXPECT_EQ(faces, 16 * 100);
  EXPECT_EQ(objects, 100);
  Scene back;
  ASSERT_TRUE(ReadScene(dir + "/leaves.obj", &back).ok());
  EXPECT_EQ(back.meshes.size(), 100u);
  ExpectSameWorldGeometry(scene, back, 1e-5f);

  ASSERT_TRUE(WriteScene(dir + "/leaves.ply", scene).ok());
  ASSERT_TRUE(ReadScene(dir + "/leaves.ply", &back).ok());
  EXPECT_EQ(back.num_triangles(), scene.num_triangles());
  ExpectSameWorldGeometry(scene, back, 1e-5f);
}

// A node `matrix` (as other tools write) reads back as the same TRS.
TEST(SceneIoInstancing, NodeMatrixReadsAsTrs) {
  const std::string dir = TempDir("scene_io_node_matrix");
  Scene scene;
  const int n = scene.AddMeshNode(
      "sheet", GridMesh(1, 1, Eigen::Vector3f(0, 0, 0),
                        Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(0, 1, 0)));
  Transform& t = scene.nodes[n].transform;
  t.translation = Eigen::Vector3d(1, 2, 3);
  t.rotation = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 2).normalized());
  t.scale = Eigen::Vector3d(2, 0.5, 3);
  ASSERT_TRUE(WriteScene(dir + "/a.gltf", scene).ok());
  nlohmann::json json = nlohmann::json::parse(ReadBytes(dir + "/a.gltf"));
  nlohmann::json& node = json["nodes"][0];
  Eigen::Affine3d m = Eigen::Affine3d::Identity();
  m.translate(Eigen::Vector3d(node["translation"][0], node["translation"][1],
                              node["translation"][2]));
  m.rotate(Eigen::Quaterniond(node["rotation"][3], node["rotation"][0],
                              node["rotation"][1], node["rotation"][2]));
  m.scale(
      Eigen::Vector3d(node["scale"][0], node["scale"][1], node["scale"][2]));
  node.erase("translation");
  node.erase("rotation");
  node.erase("scale");
  node["matrix"] = nlohmann::json::array();
  for (int k = 0; k < 16; ++k)
    node["matrix"].push_back(m.matrix()(k % 4, k / 4));
  { std::ofstream(dir + "/b.gltf") << json.dump(); }
  Scene back;
  ASSERT_TRUE(ReadScene(dir + "/b.gltf", &back).ok());
  ASSERT_EQ(back.nodes.size(), 1u);
  EXPECT_LE(
      (back.nodes[0].transform.Matrix().matrix() - t.Matrix().matrix()).norm(),
      1e-9);

  // A shear is not a TRS: refused, naming the node.
  node["matrix"][4] = 0.7;
  { std::ofstream(dir + "/c.gltf") << json.dump(); }
  const Status status = ReadScene(dir + "/c.gltf", &back);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_NE(status.message().find("node 0"), std::string::npos)
      << status.message();
}

TEST(SceneIoInstancing, BrokenHierarchyIsRefusedNamingTheNode) {
  const std::string dir = TempDir("scene_io_broken_hierarchy");
  Scene scene = LeafScene(1, 2);
  scene.nodes[1].parent = 3;  // a parent after its child
  Status status = WriteScene(dir + "/a.glb", scene);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_NE(status.message().find("node 1 'axis_0'"), std::string::npos)
      << status.message();
  scene = LeafScene(1, 2);
  scene.nodes[2].mesh = 5;
  status = WriteScene(dir + "/a.obj", scene);
  EXPECT_NE(status.message().find("mesh 5 out of range"), std::string::npos)
      << status.message();
  scene = LeafScene(1, 2);
  scene.nodes[3].transform.rotation.coeffs() *= 2.0;
  status = WriteScene(dir + "/a.ply", scene);
  EXPECT_NE(status.message().find("unit quaternion"), std::string::npos)
      << status.message();
  scene = LeafScene(1, 2);
  scene.nodes[3].transform.scale.y() = 0.0;
  EXPECT_EQ(WriteScene(dir + "/a.glb", scene).code(),
            StatusCode::kInvalidInput);
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

}  // namespace
}  // namespace plantkit
