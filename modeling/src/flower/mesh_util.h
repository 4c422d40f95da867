#ifndef PLANTKIT_MODELING_FLOWER_SRC_MESH_UTIL_H_
#define PLANTKIT_MODELING_FLOWER_SRC_MESH_UTIL_H_

// Small mesh helpers shared by the flower and inflorescence builders.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "plantkit/data_formats/triangle_mesh.h"

namespace plantkit {
namespace flower {
namespace internal {

/// A rows x cols grid of points with texture coordinates.
struct Grid {
  Grid() = default;
  Grid(int r, int c) : rows(r), cols(c), points(r * c), uvs(r * c) {}
  int rows = 0;
  int cols = 0;
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector2d> uvs;
  Eigen::Vector3d& at(int i, int j) { return points[i * cols + j]; }
  const Eigen::Vector3d& at(int i, int j) const { return points[i * cols + j]; }
  Eigen::Vector2d& uv(int i, int j) { return uvs[i * cols + j]; }
};

/// Triangulates the grid: quad (i, j) (i+1, j) (i+1, j+1) (i, j+1), front
/// side where (row direction) x (column direction) points; `flip` reverses.
/// Triangles with two coincident corners are skipped. Normals per vertex.
TriangleMesh GridToMesh(const Grid& grid, bool flip, bool weld_columns);

/// Area-weighted vertex normals from the triangles.
void ComputeNormals(TriangleMesh* mesh);

/// Appends the back side (same positions, reversed winding, negated normals)
/// so single sheets show from both sides without a double-sided material.
void AddBackSide(TriangleMesh* mesh);

/// Applies x -> rotation * scale * x + translation (normals rotated).
void Transform(const Eigen::Matrix3d& rotation,
               double scale,
               const Eigen::Vector3d& translation,
               TriangleMesh* mesh);

/// A closed tube of `sides` around the polyline `points` with one radius per
/// point (rotation-minimizing frames); ends closed by fans when the radius
/// there is > 0. UV: u around, v = arc-length fraction.
TriangleMesh TubeMesh(const std::vector<Eigen::Vector3d>& points,
                      const std::vector<double>& radii,
                      int sides,
                      bool cap_start,
                      bool cap_end);

}  // namespace internal
}  // namespace flower
}  // namespace plantkit

#endif  // PLANTKIT_MODELING_FLOWER_SRC_MESH_UTIL_H_
