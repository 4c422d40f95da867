#ifndef PLANTKIT_TESTS_DATA_FORMATS_SCENE_IO_TEST_UTIL_H_
#define PLANTKIT_TESTS_DATA_FORMATS_SCENE_IO_TEST_UTIL_H_

// Scenes with independently known counts for the scene_io tests.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "plantkit/data_formats/scene.h"

namespace plantkit {
namespace testing {

/// A flat grid of nx * ny quads on the plane through `origin` spanned by `du`
/// and `dv`: (nx + 1) * (ny + 1) vertices, 2 * nx * ny triangles, normal
/// du x dv, uv = (i / nx, j / ny).
inline TriangleMesh GridMesh(int nx,
                             int ny,
                             const Eigen::Vector3f& origin,
                             const Eigen::Vector3f& du,
                             const Eigen::Vector3f& dv) {
  TriangleMesh mesh;
  const Eigen::Vector3f normal = du.cross(dv).normalized();
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      const float u = static_cast<float>(i) / nx;
      const float v = static_cast<float>(j) / ny;
      mesh.positions.push_back(origin + u * du + v * dv);
      mesh.normals.push_back(normal);
      mesh.uvs.emplace_back(u, v);
    }
  }
  const auto id = [nx](int i, int j) {
    return static_cast<std::uint32_t>(j * (nx + 1) + i);
  };
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      mesh.indices.insert(mesh.indices.end(),
                          {id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      mesh.indices.insert(mesh.indices.end(),
                          {id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return mesh;
}

/// Three nodes, two materials: a vertical "trunk" sheet 2 m tall (x in [0,
/// 0.2], z in [0, 2]), a horizontal "leaf" at z = 1.5 and a "flower" that uses
/// the default material. 35 + 9 + 6 = 50 vertices, 48 + 8 + 4 = 60 triangles.
inline Scene ThreeNodeScene() {
  Scene scene;
  Material bark;
  bark.name = "bark";
  bark.base_color = Eigen::Vector4f(0.4f, 0.25f, 0.1f, 1.0f);
  bark.roughness = 0.95f;
  Material leaf;
  leaf.name = "leaf";
  leaf.base_color = Eigen::Vector4f(0.1f, 0.6f, 0.1f, 0.5f);
  leaf.roughness = 0.5f;
  leaf.metallic = 0.25f;
  scene.materials = {bark, leaf};

  SceneNode trunk;
  trunk.name = "axis_0";
  trunk.mesh = scene.AddMesh(
      GridMesh(4, 6, Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(0.2f, 0, 0),
               Eigen::Vector3f(0, 0, 2.0f)),  // normal -Y
      0, "axis_0");
  trunk.organ = OrganType::kBranch;
  trunk.string_metadata = {{"branch_type", "trunk"}};
  trunk.number_metadata = {{"order", 0}, {"rank", 7}};
  SceneNode leaf_node;
  leaf_node.name = "leaf_3";
  leaf_node.mesh =
      scene.AddMesh(GridMesh(2, 2, Eigen::Vector3f(0.2f, 0.1f, 1.5f),
                             Eigen::Vector3f(0.1f, 0, 0),
                             Eigen::Vector3f(0, 0.05f, 0)),  // normal +Z
                    1, "leaf_3");
  leaf_node.organ = OrganType::kLeaf;
  leaf_node.number_metadata = {{"rank", 3},
                               {"inclination_rad", 0.7853981633974483}};
  SceneNode flower;
  flower.name = "flower_1";
  flower.mesh = scene.AddMesh(
      GridMesh(1, 2, Eigen::Vector3f(-0.1f, -0.1f, 1.9f),
               Eigen::Vector3f(0.05f, 0, 0), Eigen::Vector3f(0, 0, 0.05f)),
      -1, "flower_1");
  scene.nodes = {trunk, leaf_node, flower};
  scene.metadata = {{"species", "Malus domestica"}, {"source", "unit test"}};
  return scene;
}

/// Same mesh up to float tolerance: counts, positions, normals, uvs, indices.
inline void ExpectSameMesh(const TriangleMesh& expected,
                           const TriangleMesh& actual,
                           float tolerance = 1e-6f,
                           bool check_uvs = true) {
  ASSERT_EQ(expected.num_vertices(), actual.num_vertices());
  ASSERT_EQ(expected.num_triangles(), actual.num_triangles());
  EXPECT_EQ(expected.indices, actual.indices);
  for (size_t i = 0; i < expected.positions.size(); ++i) {
    EXPECT_LE((expected.positions[i] - actual.positions[i]).norm(), tolerance)
        << "position " << i;
  }
  ASSERT_EQ(expected.normals.size(), actual.normals.size());
  for (size_t i = 0; i < expected.normals.size(); ++i) {
    EXPECT_LE((expected.normals[i] - actual.normals[i]).norm(), tolerance)
        << "normal " << i;
  }
  if (!check_uvs) return;
  ASSERT_EQ(expected.uvs.size(), actual.uvs.size());
  for (size_t i = 0; i < expected.uvs.size(); ++i) {
    EXPECT_LE((expected.uvs[i] - actual.uvs[i]).norm(), tolerance)
        << "uv " << i;
  }
}

}  // namespace testing
}  // namespace plantkit

#endif  // PLANTKIT_TESTS_DATA_FORMATS_SCENE_IO_TEST_UTIL_H_
