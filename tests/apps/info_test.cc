// End-to-end tests of `plantkit info` on files written here with counts known
// independently of the readers.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "common/test_util.h"
#include "data_formats/scene_io_test_util.h"
#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/data_formats/plant_graph.h"
#include "plantkit/data_formats/plant_graph_json.h"
#include "plantkit/data_formats/ply_skeleton.h"
#include "plantkit/data_formats/scene_io.h"

namespace plantkit {
namespace {

using testing::CommandResult;
using testing::PlantkitExecutable;
using testing::RunCommand;
using testing::TempDir;

CommandResult Info(const std::string& args) {
  return RunCommand("'" + PlantkitExecutable() + "' info " + args);
}

nlohmann::json InfoJson(const std::string& path) {
  const CommandResult r = Info("'" + path + "' --json");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return nlohmann::json::parse(r.output);
}

int CountLines(const std::string& text) {
  int n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

// Trunk 0-1-2 (1 m internodes), a branch 3-4 on node 1 and a branch 5 on node
// 4, each internode 0.5 m: 6 nodes, 3 axes, order 2, 3.5 m in total.
PlantGraph SmallTree() {
  PlantGraph g;
  const int root = g.AddRoot(Eigen::Vector3d(0, 0, 0), 0.05);
  const int n1 = g.AddNode(root, EdgeType::kSuccessor, {0, 0, 1}, 0.04);
  g.AddNode(n1, EdgeType::kSuccessor, {0, 0, 2}, 0.03);
  const int n3 = g.AddNode(n1, EdgeType::kBranch, {0.3, 0, 1.4}, 0.02,
                           BranchType::kMainBranch);
  const int n4 = g.AddNode(n3, EdgeType::kSuccessor, {0.6, 0, 1.8}, 0.015,
                           BranchType::kMainBranch);
  g.AddNode(n4, EdgeType::kBranch, {0.6, 0.3, 2.2}, 0.01,
            BranchType::kLateralBranch);
  return g;
}

TEST(InfoCommand, MeshFilesReportVerticesAndTriangles) {
  const std::string dir = TempDir("info_mesh");
  // 4x6, 2x2 and 1x2 grids: 35 + 9 + 6 = 50 vertices, 48 + 8 + 4 = 60
  // triangles.
  const Scene scene = testing::ThreeNodeScene();
  for (const char* name : {"tree.glb", "tree.gltf", "tree.obj", "tree.ply"}) {
    SCOPED_TRACE(name);
    const std::string path = dir + "/" + name;
    ASSERT_TRUE(WriteScene(path, scene).ok());
    if (FileExtension(path) == "glb" || FileExtension(path) == "gltf") {
      const CommandResult v = testing::ValidateGltf(path);
      EXPECT_EQ(v.exit_code, 0) << v.output;
    }
    const nlohmann::json j = InfoJson(path);
    EXPECT_EQ(j["kind"], "mesh");
    EXPECT_EQ(j["vertices"], 50);
    EXPECT_EQ(j["triangles"], 60);
    // The trunk sheet is 2 m tall along Z in every format.
    EXPECT_NEAR(j["bounds_max_m"][2].get<double>(), 2.0, 1e-6);
  }
  const CommandResult human = Info("'" + dir + "/tree.obj'");
  EXPECT_EQ(human.exit_code, 0) << human.output;
  // Keys padded to the longest ("instanced_vertices") plus two spaces.
  EXPECT_NE(human.output.find("\nvertices             50\n"), std::string::npos)
      << human.output;
  EXPECT_NE(human.output.find("\ntriangles            60\n"), std::string::npos)
      << human.output;
  EXPECT_NE(human.output.find("\ninstanced_triangles  60\n"), std::string::npos)
      << human.output;
}

// 10^4 leaves, one blade mesh of 2 x 2 quads (8 triangles), plus a 4 x 6
// trunk sheet (48 triangles): the GLB stores 56 triangles, draws 80,048, and
// the OBJ (instances expanded) has as many `f` lines as info reports.
TEST(InfoCommand, InstancedAndExpandedTriangles) {
  const std::string dir = TempDir("info_instancing");
  Scene scene;
  scene.AddMeshNode("axis_0", testing::GridMesh(4, 6, Eigen::Vector3f(0, 0, 0),
                                                Eigen::Vector3f(0.2f, 0, 0),
                                                Eigen::Vector3f(0, 0, 2.0f)));
  scene.nodes[0].organ = OrganType::kBranch;
  const int blade =
      scene.AddMesh(testing::GridMesh(2, 2, Eigen::Vector3f(0, 0, 0),
                                      Eigen::Vector3f(0.05f, 0, 0),
                                      Eigen::Vector3f(0, 0.02f, 0)),
                    -1, "blade");
  for (int k = 0; k < 10000; ++k) {
    SceneNode leaf;
    leaf.name = "leaf_" + std::to_string(k);
    leaf.parent = 0;
    leaf.mesh = blade;
    leaf.organ = k % 10 == 0 ? OrganType::kBud : OrganType::kLeaf;
    leaf.transform.translation = Eigen::Vector3d(0.1, 0.0, 2.0 * k / 10000);
    leaf.transform.rotation =
        Eigen::AngleAxisd(0.001 * k, Eigen::Vector3d::UnitZ());
    scene.AddNode(leaf);
  }
  ASSERT_TRUE(WriteScene(dir + "/tree.glb", scene).ok());
  const CommandResult valid = testing::ValidateGltf(dir + "/tree.glb");
  EXPECT_EQ(valid.exit_code, 0) << valid.output;
  const nlohmann::json glb = InfoJson(dir + "/tree.glb");
  EXPECT_EQ(glb["triangles"], 48 + 8 * 10000);
  EXPECT_EQ(glb["instanced_triangles"], 48 + 8);
  EXPECT_EQ(glb["meshes"], 2);
  EXPECT_EQ(glb["organs"]["leaf"], 9000);
  EXPECT_EQ(glb["organs"]["bud"], 1000);
  EXPECT_EQ(glb["organs"]["branch"], 1);

  // The OBJ written from the GLB as read back: faces counted from its lines.
  Scene back;
  ASSERT_TRUE(ReadScene(dir + "/tree.glb", &back).ok());
  ASSERT_TRUE(WriteScene(dir + "/tree.obj", back).ok());
  std::ifstream obj(dir + "/tree.obj");
  long long faces = 0;
  for (std::string line; std::getline(obj, line);)
    faces += line.rfind("f ", 0) == 0;
  EXPECT_EQ(faces, glb["triangles"].get<long long>());
  const nlohmann::json expanded = InfoJson(dir + "/tree.obj");
  EXPECT_EQ(expanded["triangles"], faces);
  EXPECT_EQ(expanded["instanced_triangles"], faces);  // nothing shared in OBJ
}

TEST(InfoCommand, PlantFilesReportNodesAxesOrderLength) {
  const std::string dir = TempDir("info_plant");
  const PlantGraph tree = SmallTree();
  ASSERT_TRUE(WritePlantGraphJson(dir + "/tree.json", tree).ok());
  ASSERT_TRUE(WritePlySkeleton(dir + "/skeleton.ply", tree).ok());
  ASSERT_TRUE(WritePlySkeleton(dir + "/skeleton_bin.ply", tree,
                               PlyEncoding::kBinaryLittleEndian)
                  .ok());
  for (const char* name : {"tree.json", "skeleton.ply", "skeleton_bin.ply"}) {
    SCOPED_TRACE(name);
    const nlohmann::json j = InfoJson(dir + "/" + name);
    EXPECT_EQ(j["kind"], "plant");
    EXPECT_EQ(j["nodes"], 6);
    EXPECT_EQ(j["axes"], 3);
    EXPECT_EQ(j["max_order"], 2);
    EXPECT_NEAR(j["total_length_m"].get<double>(), 3.5, 1e-9);
    EXPECT_FALSE(j.contains("vertices"));
  }
  const CommandResult human = Info("'" + dir + "/skeleton.ply'");
  EXPECT_EQ(human.exit_code, 0) << human.output;
  EXPECT_NE(human.output.find("axes            3\n"), std::string::npos)
      << human.output;
  EXPECT_NE(human.output.find("total_length_m  3.5000\n"), std::string::npos)
      << human.output;
}

TEST(InfoCommand, BadOrMissingFileIsOneLineAndExit2) {
  const std::string dir = TempDir("info_bad");
  const std::vector<std::pair<std::string, std::string>> files = {
      {"broken.obj", "v 0 0 0\nf 1 2 3\n"},
      {"broken.ply", "ply\nformat ascii 1.0\nelement vertex 1\n"},
      {"cloud.ply",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
       "property float y\nproperty float z\nend_header\n0 0 0\n"},
      {"broken.glb", "glTF but not really"},
      {"notes.xyz", "1 2 3\n"}};
  for (const auto& [name, contents] : files) {
    SCOPED_TRACE(name);
    const std::string path = dir + "/" + name;
    { std::ofstream(path, std::ios::binary) << contents; }
    const CommandResult r = Info("'" + path + "' --json");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_EQ(CountLines(r.output), 1) << r.output;
    EXPECT_NE(r.output.find(name), std::string::npos) << r.output;
  }
  const CommandResult missing = Info("'" + dir + "/missing.glb'");
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_EQ(CountLines(missing.output), 1) << missing.output;
  const CommandResult usage = Info("");
  EXPECT_EQ(usage.exit_code, 2) << usage.output;
}

}  // namespace
}  // namespace plantkit
