#include "plantkit/data_formats/scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "data_formats/scene_io_test_util.h"

namespace plantkit {
namespace {

using testing::GridMesh;

constexpr double kPi = 3.14159265358979323846;

TEST(Transform, MatrixIsTranslateRotateScale) {
  Transform t;
  t.translation = Eigen::Vector3d(1, 2, 3);
  t.rotation = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ());
  t.scale = Eigen::Vector3d(2, 3, 4);
  EXPECT_FALSE(t.IsIdentity());
  EXPECT_TRUE(Transform().IsIdentity());
  // (1, 1, 1) scaled to (2, 3, 4), turned 90 deg about Z to (-3, 2, 4), moved.
  const Eigen::Vector3d p = t.Matrix() * Eigen::Vector3d(1, 1, 1);
  EXPECT_LE((p - Eigen::Vector3d(-2, 4, 7)).norm(), 1e-12);
}

// A plant -> axis -> leaf chain: world transforms compose parent first, and
// the expanded counts count a shared mesh once per node.
TEST(Scene, HierarchyComposesAndCountsInstances) {
  Scene scene;
  const int leaf_mesh = scene.AddMesh(
      GridMesh(2, 1, Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(0.1f, 0, 0),
               Eigen::Vector3f(0, 0.05f, 0)),
      -1, "leaf");
  SceneNode plant;
  plant.name = "plant";
  plant.transform.translation = Eigen::Vector3d(10, 0, 0);
  const int p = scene.AddNode(plant);
  SceneNode axis;
  axis.name = "axis_0";
  axis.parent = p;
  axis.transform.rotation =
      Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ());
  const int a = scene.AddNode(axis);
  for (int k = 0; k < 3; ++k) {
    SceneNode leaf;
    leaf.name = "leaf_" + std::to_string(k);
    leaf.parent = a;
    leaf.mesh = leaf_mesh;
    leaf.organ = OrganType::kLeaf;
    leaf.transform.translation = Eigen::Vector3d(0, 0, 1.0 + k);
    leaf.transform.scale = Eigen::Vector3d(2, 1, 1);
    scene.AddNode(leaf);
  }
  EXPECT_EQ(scene.num_stored_triangles(), 4);
  EXPECT_EQ(scene.num_triangles(), 12);
  EXPECT_EQ(scene.num_vertices(), 18);
  EXPECT_EQ(scene.num_stored_vertices(), 6);

  const std::vector<Eigen::Affine3d> world = scene.WorldTransforms();
  // Local (0.05, 0, 0) of leaf 1: scaled to (0.1, 0, 0), at z = 2, turned to
  // (0, 0.1, 2), then moved by the plant to (10, 0.1, 2).
  const TriangleMesh m = scene.WorldMesh(3, world);
  EXPECT_LE((m.positions[1] - Eigen::Vector3f(10, 0.1f, 2)).norm(), 1e-6f);
  // Normals stay unit and follow the rotation (+Z stays +Z).
  EXPECT_LE((m.normals[0] - Eigen::Vector3f(0, 0, 1)).norm(), 1e-6f);
  EXPECT_EQ(scene.Merged().num_triangles(), 12);
}

TEST(Scene, MirroringTransformKeepsTrianglesCounterClockwise) {
  Scene scene;
  const int n = scene.AddMeshNode(
      "sheet", GridMesh(1, 1, Eigen::Vector3f(0, 0, 0),
                        Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(0, 1, 0)));
  scene.nodes[n].transform.scale = Eigen::Vector3d(1, 1, -1);
  const TriangleMesh m = scene.WorldMesh(n, scene.WorldTransforms());
  for (int t = 0; t < m.num_triangles(); ++t) {
    const Eigen::Vector3f a = m.positions[m.indices[3 * t]];
    const Eigen::Vector3f b = m.positions[m.indices[3 * t + 1]];
    const Eigen::Vector3f c = m.positions[m.indices[3 * t + 2]];
    // The mirrored normal is -Z and the face winding agrees with it.
    EXPECT_GT((b - a).cross(c - a).dot(m.normals[m.indices[3 * t]]), 0.0f);
    EXPECT_LT(m.normals[m.indices[3 * t]].z(), 0.0f);
  }
}

// Merging a scene appends one node's mesh after another: the index array
// must grow geometrically (an exact reserve per append reallocated and
// copied every time, so `info` on a 6-million-triangle canopy took minutes).
TEST(TriangleMesh, AppendGrowsGeometrically) {
  const TriangleMesh piece =
      GridMesh(2, 2, Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 0, 0),
               Eigen::Vector3f(0, 1, 0));
  TriangleMesh merged;
  int reallocations = 0;
  size_t capacity = merged.indices.capacity();
  for (int k = 0; k < 10000; ++k) {
    merged.Append(piece);
    if (merged.indices.capacity() != capacity) {
      ++reallocations;
      capacity = merged.indices.capacity();
    }
  }
  EXPECT_EQ(merged.num_triangles(), 10000 * piece.num_triangles());
  EXPECT_EQ(merged.indices[piece.indices.size()],
            piece.indices[0] + piece.num_vertices());
  EXPECT_LE(reallocations, 40);  // about log2(240000 / 24) + 1
}

TEST(Scene, AddNodeRefusesAParentNotYetAdded) {
  Scene scene;
  SceneNode orphan;
  orphan.name = "orphan";
  orphan.parent = 0;
  EXPECT_THROW(scene.AddNode(orphan), std::invalid_argument);
}

TEST(OrganType, NamesRoundTrip) {
  for (OrganType t :
       {OrganType::kNone, OrganType::kBranch, OrganType::kLeaf,
        OrganType::kLeaflet, OrganType::kBud, OrganType::kFlower,
        OrganType::kFruit, OrganType::kInflorescence, OrganType::kOther}) {
    OrganType back = OrganType::kNone;
    ASSERT_TRUE(FromString(ToString(t), &back));
    EXPECT_EQ(back, t);
  }
  OrganType t;
  EXPECT_FALSE(FromString("tendril", &t));
  // Scene-only tags are not organs a plant node may bear.
  EXPECT_FALSE(IsPlantOrganType(OrganType::kNone));
  EXPECT_FALSE(IsPlantOrganType(OrganType::kBranch));
  EXPECT_TRUE(IsPlantOrganType(OrganType::kLeaflet));
}

}  // namespace
}  // namespace plantkit
