#include "plantkit/data_formats/triangle_mesh.h"

namespace plantkit {

void TriangleMesh::Append(const TriangleMesh& other) {
  const bool was_empty = positions.empty();
  const std::uint32_t offset = static_cast<std::uint32_t>(positions.size());
  const bool keep_normals = (was_empty || normals.size() == positions.size()) &&
                            other.normals.size() == other.positions.size();
  const bool keep_uvs = (was_empty || uvs.size() == positions.size()) &&
                        other.uvs.size() == other.positions.size();
  positions.insert(positions.end(), other.positions.begin(),
                   other.positions.end());
  if (keep_normals) {
    normals.insert(normals.end(), other.normals.begin(), other.normals.end());
  } else {
    normals.clear();
  }
  if (keep_uvs) {
    uvs.insert(uvs.end(), other.uvs.begin(), other.uvs.end());
  } else {
    uvs.clear();
  }
  // resize, not reserve(size + n): an exact reserve on every call would
  // reallocate each time and make a loop of appends quadratic.
  const size_t first = indices.size();
  indices.resize(first + other.indices.size());
  for (size_t i = 0; i < other.indices.size(); ++i)
    indices[first + i] = other.indices[i] + offset;
}

void TriangleMesh::Bounds(Eigen::Vector3f* min, Eigen::Vector3f* max) const {
  if (positions.empty()) {
    *min = *max = Eigen::Vector3f::Zero();
    return;
  }
  *min = *max = positions.front();
  for (const Eigen::Vector3f& p : positions) {
    *min = min->cwiseMin(p);
    *max = max->cwiseMax(p);
  }
}

}  // namespace plantkit
