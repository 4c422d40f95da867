#include "plantkit/pipeline/light_analysis.h"

#include <gtest/gtest.h>

#include <cmath>

namespace plantkit {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A horizontal shoot (one branch node, turned 30 deg about Z and lifted to
// 1 m) carrying 20 leaves of one pool mesh, crowded like roof tiles; each
// leaf node scaled (1.2, 0.8, 1). Leaves 0..15 sit on a 10 deg axis (to be
// optimized), 16..19 carry branch_inclination_deg 60 (inclined by the law).
Scene CrowdedShootScene() {
  Scene scene;
  TriangleMesh bark;
  bark.positions = {
      {0, -0.005f, 0}, {0.5f, -0.005f, 0}, {0.5f, 0.005f, 0}, {0, 0.005f, 0}};
  bark.indices = {0, 1, 2, 0, 2, 3};
  SceneNode axis;
  axis.name = "axis_0";
  axis.organ = OrganType::kBranch;
  axis.transform.translation = {0.1, 0.2, 1.0};
  axis.transform.rotation =
      Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 6, Eigen::Vector3d::UnitZ()));
  axis.mesh = scene.AddMesh(bark, -1, "axis_0");
  const int parent = scene.AddNode(axis);
  TriangleMesh blade;
  blade.positions = {
      {0, -0.02f, 0}, {0.07f, -0.02f, 0}, {0.07f, 0.02f, 0}, {0, 0.02f, 0}};
  blade.indices = {0, 1, 2, 0, 2, 3};
  const int leaf_mesh = scene.AddMesh(blade, -1, "leaf_template");
  for (int k = 0; k < 20; ++k) {
    SceneNode leaf;
    leaf.name = "leaf_" + std::to_string(k);
    leaf.parent = parent;
    leaf.organ = OrganType::kLeaf;
    leaf.mesh = leaf_mesh;
    leaf.transform.translation = {0.02 * k, 0, 0};
    const double side = (k % 2 == 0) ? 1.0 : -1.0;
    leaf.transform.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(
                                  side * 0.3, Eigen::Vector3d::UnitZ())) *
                              Eigen::Quaterniond(Eigen::AngleAxisd(
                                  20 * kPi / 180, Eigen::Vector3d::UnitY()));
    leaf.transform.scale = {1.2, 0.8, 1.0};
    leaf.number_metadata["rank"] = 20 - k;
    leaf.number_metadata["axis"] = 0;
    leaf.number_metadata["branch_inclination_deg"] = k < 16 ? 10.0 : 60.0;
    scene.AddNode(leaf);
  }
  return scene;
}

void ExpectLeafMatchesScene(const Scene& scene, const SceneLeaf& leaf) {
  const TriangleMesh world =
      scene.WorldMesh(leaf.node, scene.WorldTransforms());
  ASSERT_EQ(world.positions.size(), leaf.shape.positions.size());
  for (size_t v = 0; v < world.positions.size(); ++v) {
    const Eigen::Vector3d mine =
        leaf.insertion +
        leaf.orientation * leaf.shape.positions[v].cast<double>();
    EXPECT_LT((mine - world.positions[v].cast<double>()).norm(), 1e-5)
        << leaf.name << " vertex " << v;
  }
}

TEST(LeavesFromScene, WorldGeometryFlagsAndExtras) {
  const Scene scene = CrowdedShootScene();
  std::vector<SceneLeaf> leaves;
  std::vector<Eigen::Vector3d> branch_points;
  ASSERT_TRUE(
      LeavesFromScene(scene, "shoot.glb", &leaves, &branch_points).ok());
  ASSERT_EQ(leaves.size(), 20u);
  EXPECT_EQ(branch_points.size(), 4u);
  for (size_t k = 0; k < leaves.size(); ++k) {
    ExpectLeafMatchesScene(scene, leaves[k]);
    EXPECT_EQ(leaves[k].optimize, k < 16);
    EXPECT_EQ(leaves[k].rank, 20 - static_cast<int>(k));
    EXPECT_EQ(leaves[k].axis, 0);
    // The scale is in the shape: 7 cm x 1.2 long, the centre half way.
    EXPECT_NEAR(leaves[k].centre_local.x(), 0.5 * 0.07 * 1.2, 1e-6);
  }
}

TEST(LeavesFromScene, NoLeafIsBadInputNamingTheSource) {
  Scene scene = CrowdedShootScene();
  for (SceneNode& node : scene.nodes) {
    if (node.organ == OrganType::kLeaf) node.organ = OrganType::kFruit;
  }
  std::vector<SceneLeaf> leaves;
  const Status status = LeavesFromScene(scene, "bare.glb", &leaves, nullptr);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_NE(status.message().find("bare.glb"), std::string::npos);
}

TEST(AnalyzeLight, RaisesVisibilityTurnsOnlyFlatAxisLeavesAndWritesBack) {
  Scene scene = CrowdedShootScene();
  std::vector<SceneLeaf> leaves;
  std::vector<Eigen::Vector3d> branch_points;
  ASSERT_TRUE(LeavesFromScene(scene, "s", &leaves, &branch_points).ok());
  const std::vector<SceneLeaf> input = leaves;
  LightAnalysisOptions options;
  options.figures.cells_across_smallest_leaf = 20;
  LightAnalysis analysis;
  ASSERT_TRUE(AnalyzeLight(leaves, branch_points, options, &analysis).ok());
  SCOPED_TRACE(analysis.visibility.BriefReport());
  EXPECT_EQ(analysis.visibility.leaves_optimized, 16);
  EXPECT_GT(analysis.visibility.total_after, analysis.visibility.total_before);
  ASSERT_EQ(analysis.before.directions.size(), 46u);
  ASSERT_EQ(analysis.after.directions.size(), 46u);
  EXPECT_GT(analysis.before.mean_star, 0.0);
  EXPECT_LT(analysis.before.mean_star, 1.0);
  // Same leaves, same area (up to the float vertices).
  EXPECT_NEAR(analysis.after.total_leaf_area, analysis.before.total_leaf_area,
              1e-6 * analysis.before.total_leaf_area);
  for (size_t k = 16; k < 20; ++k) {
    EXPECT_TRUE(analysis.leaves[k].orientation.isApprox(input[k].orientation));
  }
  ApplyLeafOrientations(analysis.leaves, &scene);
  for (const SceneLeaf& leaf : analysis.leaves) {
    ExpectLeafMatchesScene(scene, leaf);
  }

  options.optimize = false;
  LightAnalysis counted;
  ASSERT_TRUE(AnalyzeLight(input, branch_points, options, &counted).ok());
  EXPECT_EQ(counted.visibility.total_after, counted.visibility.total_before);
  EXPECT_EQ(counted.visibility.total_before, analysis.visibility.total_before);
  EXPECT_EQ(counted.after.mean_star, counted.before.mean_star);
}

TEST(AnalyzeLight, BadOptionsNameTheField) {
  LightAnalysisOptions options;
  options.visibility.hemisphere_subdivisions = -1;
  LightAnalysis analysis;
  const Status status = AnalyzeLight({}, {}, options, &analysis);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_NE(status.message().find("visibility.hemisphere_subdivisions"),
            std::string::npos);
}

}  // namespace
}  // namespace plantkit
