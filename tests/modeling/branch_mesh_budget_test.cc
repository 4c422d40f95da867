// Hostile sizes and coordinates for the branch mesh: the triangle budget is
// checked before allocation, and a georeferenced plant keeps millimetres in
// float32 through a local origin.
#include <gtest/gtest.h>

#include <set>
#include <sstream>
#include <tuple>

#include "common/test_util.h"
#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/data_formats/scene_io.h"
#include "plantkit/modeling/branch_mesh.h"
#include "plantkit/modeling/internode_segmentation.h"

namespace plantkit {
namespace {

PlantGraph Tree(const Eigen::Vector3d& at) {
  PlantGraph g;
  int prev = g.AddRoot(at, 0.05);
  int third = -1;
  for (int i = 1; i <= 6; ++i) {
    prev = g.AddNode(prev, EdgeType::kSuccessor,
                     at + Eigen::Vector3d(0.002 * i, 0.001 * i, 0.2 * i), 0.04);
    if (i == 3) third = prev;
  }
  int b =
      g.AddNode(third, EdgeType::kBranch, at + Eigen::Vector3d(0.2, 0.01, 0.7),
                0.02, BranchType::kMainBranch);
  g.AddNode(b, EdgeType::kSuccessor, at + Eigen::Vector3d(0.4, 0.03, 0.8), 0.01,
            BranchType::kMainBranch);
  return g;
}

TEST(BranchMeshBudgetTest, TriangleBudgetIsCheckedBeforeMeshing) {
  // 8 internodes x 100 x 1000 x 2 = 1.6e6 triangles against a budget of 1e6.
  BranchMeshOptions options;
  options.vertical_division = 100;
  options.horizon_division = 1000;
  options.max_triangles = 1000000;
  Scene scene;
  Status s = BuildBranchMesh(Tree({0, 0, 0}), DefaultAppleSpecies(), options,
                             &scene, nullptr);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("max_triangles"), std::string::npos);
  EXPECT_TRUE(scene.nodes.empty());
  options.max_triangles = 0;
  std::string why;
  EXPECT_FALSE(options.IsValid(&why));
}

TEST(BranchMeshBudgetTest, SegmentationNodeBudget) {
  InternodeSegmentationOptions options;
  options.mode = SegmentationMode::kEqual;
  options.internode_count = 1000000;
  PlantGraph out;
  Status s = SegmentInternodes(Tree({0, 0, 0}), options, &out, nullptr);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("max-nodes"), std::string::npos) << s.message();
  EXPECT_TRUE(out.empty());
  options.max_nodes = 3000000;
  EXPECT_TRUE(SegmentInternodes(Tree({0, 0, 0}), options, &out, nullptr).ok());
  EXPECT_GT(out.size(), 1000000);
}

TEST(BranchMeshBudgetTest, GeoreferencedPlantKeepsMillimetres) {
  // UTM-like: 5e6 m north. A float32 step there is 0.5 m; relative to the
  // local origin the mesh must match the one built at (0, 0, 0).
  const Eigen::Vector3d utm(612345.678, 5123456.789, 123.4);
  Scene near, far;
  ASSERT_TRUE(BuildBranchMesh(Tree({0, 0, 0}), DefaultAppleSpecies(),
                              BranchMeshOptions(), &near, nullptr)
                  .ok());
  ASSERT_TRUE(BuildBranchMesh(Tree(utm), DefaultAppleSpecies(),
                              BranchMeshOptions(), &far, nullptr)
                  .ok());
  ASSERT_TRUE(far.metadata.count("local_origin_m"));
  std::istringstream in(far.metadata.at("local_origin_m"));
  Eigen::Vector3d origin;
  in >> origin.x() >> origin.y() >> origin.z();
  EXPECT_EQ(origin, Eigen::Vector3d(612346, 5123457, 123));
  const Eigen::Vector3d shift = utm - origin;  // what the local frame keeps
  ASSERT_EQ(near.num_vertices(), far.num_vertices());
  std::set<std::tuple<long, long, long>> distinct;
  for (size_t n = 0; n < near.nodes.size(); ++n) {
    const auto& a = near.MeshOf(static_cast<int>(n)).positions;
    const auto& b = far.MeshOf(static_cast<int>(n)).positions;
    ASSERT_EQ(a.size(), b.size());
    for (size_t v = 0; v < a.size(); ++v) {
      const Eigen::Vector3d local = b[v].cast<double>() - shift;
      EXPECT_LT((local - a[v].cast<double>()).norm(), 1e-4) << v;
      distinct.insert({std::lround(b[v].x() * 1e4), std::lround(b[v].y() * 1e4),
                       std::lround(b[v].z() * 1e4)});
    }
  }
  EXPECT_GT(distinct.size(), static_cast<size_t>(near.num_vertices()) / 2);
  // The origin reaches the files: glTF asset extras and an OBJ comment.
  const std::string dir = testing::TempDir("georef_mesh");
  ASSERT_TRUE(WriteScene(dir + "/t.glb", far, SceneWriteOptions()).ok());
  EXPECT_EQ(testing::ValidateGltf(dir + "/t.glb").exit_code, 0);
  Scene back;
  ASSERT_TRUE(ReadScene(dir + "/t.glb", &back).ok());
  EXPECT_EQ(back.metadata["local_origin_m"], far.metadata["local_origin_m"]);
  ASSERT_TRUE(WriteScene(dir + "/t.obj", far, SceneWriteOptions()).ok());
  std::string obj;
  ASSERT_TRUE(ReadFileToString(dir + "/t.obj", &obj).ok());
  EXPECT_NE(obj.find("# local_origin_m 612346 5123457 123"), std::string::npos);
}

}  // namespace
}  // namespace plantkit
