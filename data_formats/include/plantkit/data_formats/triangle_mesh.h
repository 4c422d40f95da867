#ifndef PLANTKIT_DATA_FORMATS_TRIANGLE_MESH_H_
#define PLANTKIT_DATA_FORMATS_TRIANGLE_MESH_H_

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace plantkit {

/// An indexed triangle mesh in the plantkit frame (metres, Z up). Normals and
/// UVs are either empty or one per vertex.
struct TriangleMesh {
  std::vector<Eigen::Vector3f> positions;  ///< [m] one per vertex
  std::vector<Eigen::Vector3f> normals;    ///< unit, one per vertex or empty
  std::vector<Eigen::Vector2f>
      uvs;  ///< texture coordinates, one per vertex or empty
  std::vector<std::uint32_t>
      indices;  ///< 3 per triangle, counter-clockwise seen from outside

  int num_vertices() const { return static_cast<int>(positions.size()); }
  int num_triangles() const { return static_cast<int>(indices.size() / 3); }
  bool empty() const { return indices.empty(); }

  /// Appends `other`, offsetting its indices. Attributes present in only one of
  /// the two meshes are dropped (or must both be present) so the result stays
  /// consistent.
  void Append(const TriangleMesh& other);
  /// Axis-aligned bounds of the positions; both zero when empty.
  void Bounds(Eigen::Vector3f* min, Eigen::Vector3f* max) const;
};

}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_TRIANGLE_MESH_H_
