#include "mesh_util.h"

#include <cmath>

#include "plantkit/geometry/rotation_minimizing_frames.h"

namespace plantkit {
namespace flower {
namespace internal {

TriangleMesh GridToMesh(const Grid& grid, bool flip, bool /*weld_columns*/) {
  TriangleMesh mesh;
  mesh.positions.reserve(grid.points.size());
  mesh.uvs.reserve(grid.points.size());
  for (size_t k = 0; k < grid.points.size(); ++k) {
    mesh.positions.push_back(grid.points[k].cast<float>());
    mesh.uvs.push_back(grid.uvs[k].cast<float>());
  }
  auto tri = [&](int a, int b, int c) {
    if (grid.points[a] == grid.points[b] || grid.points[b] == grid.points[c] ||
        grid.points[a] == grid.points[c]) {
      return;
    }
    mesh.indices.push_back(a);
    if (flip) {
      mesh.indices.push_back(c);
      mesh.indices.push_back(b);
    } else {
      mesh.indices.push_back(b);
      mesh.indices.push_back(c);
    }
  };
  for (int i = 0; i + 1 < grid.rows; ++i) {
    for (int j = 0; j + 1 < grid.cols; ++j) {
      const int a = i * grid.cols + j, b = (i + 1) * grid.cols + j;
      tri(a, b, b + 1);
      tri(a, b + 1, a + 1);
    }
  }
  ComputeNormals(&mesh);
  return mesh;
}

void ComputeNormals(TriangleMesh* mesh) {
  std::vector<Eigen::Vector3f> n(mesh->positions.size(),
                                 Eigen::Vector3f::Zero());
  for (size_t t = 0; t + 2 < mesh->indices.size(); t += 3) {
    const std::uint32_t a = mesh->indices[t], b = mesh->indices[t + 1],
                        c = mesh->indices[t + 2];
    const Eigen::Vector3f f =
        (mesh->positions[b] - mesh->positions[a])
            .cross(mesh->positions[c] - mesh->positions[a]);
    n[a] += f;
    n[b] += f;
    n[c] += f;
  }
  for (Eigen::Vector3f& v : n) {
    const float len = v.norm();
    v = len > 0.0f ? Eigen::Vector3f(v / len) : Eigen::Vector3f::UnitZ();
  }
  mesh->normals = std::move(n);
}

void AddBackSide(TriangleMesh* mesh) {
  const std::uint32_t n = static_cast<std::uint32_t>(mesh->positions.size());
  const size_t num_indices = mesh->indices.size();
  if (mesh->normals.size() != n) ComputeNormals(mesh);
  mesh->positions.reserve(2 * n);
  mesh->normals.reserve(2 * n);
  for (std::uint32_t i = 0; i < n; ++i) {
    mesh->positions.push_back(mesh->positions[i]);
    mesh->normals.push_back(-mesh->normals[i]);
  }
  if (mesh->uvs.size() == n) {
    mesh->uvs.reserve(2 * n);
    for (std::uint32_t i = 0; i < n; ++i) mesh->uvs.push_back(mesh->uvs[i]);
  }
  mesh->indices.reserve(2 * num_indices);
  for (size_t t = 0; t + 2 < num_indices; t += 3) {
    mesh->indices.push_back(mesh->indices[t] + n);
    mesh->indices.push_back(mesh->indices[t + 2] + n);
    mesh->indices.push_back(mesh->indices[t + 1] + n);
  }
}

void Transform(const Eigen::Matrix3d& rotation,
               double scale,
               const Eigen::Vector3d& translation,
               TriangleMesh* mesh) {
  const Eigen::Matrix3f r = rotation.cast<float>();
  const Eigen::Matrix3f rs = (rotation * scale).cast<float>();
  const Eigen::Vector3f t = translation.cast<float>();
  for (Eigen::Vector3f& p : mesh->positions) p = rs * p + t;
  for (Eigen::Vector3f& v : mesh->normals) v = r * v;
}

TriangleMesh TubeMesh(const std::vector<Eigen::Vector3d>& points,
                      const std::vector<double>& radii,
                      int sides,
                      bool cap_start,
                      bool cap_end) {
  TriangleMesh mesh;
  const int n = static_cast<int>(points.size());
  if (n < 2 || sides < 3) return mesh;
  std::vector<Eigen::Vector3d> tangents(n);
  std::vector<double> arc(n, 0.0);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d d =
        points[std::min(i + 1, n - 1)] - points[std::max(i - 1, 0)];
    tangents[i] = d.norm() > 0.0 ? Eigen::Vector3d(d.normalized())
                                 : Eigen::Vector3d::UnitZ();
    if (i > 0) arc[i] = arc[i - 1] + (points[i] - points[i - 1]).norm();
  }
  const std::vector<CurveFrame> frames =
      ComputeRotationMinimizingFrames(points, tangents);
  const double total = arc.back() > 0.0 ? arc.back() : 1.0;
  Grid grid(n, sides + 1);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j <= sides; ++j) {
      const double a = 2.0 * M_PI * j / sides;
      grid.at(i, j) = points[i] + radii[i] * (std::cos(a) * frames[i].normal +
                                              std::sin(a) * frames[i].binormal);
      grid.uv(i, j) =
          Eigen::Vector2d(static_cast<double>(j) / sides, arc[i] / total);
    }
  }
  // Row direction = tangent, column direction = around (N -> B): T x (dN/da)
  // points inward for increasing a, so flip for outward faces.
  mesh = GridToMesh(grid, /*flip=*/true, true);
  auto cap = [&](int row, bool start) {
    if (radii[row] <= 0.0) return;
    const std::uint32_t center =
        static_cast<std::uint32_t>(mesh.positions.size());
    mesh.positions.push_back(points[row].cast<float>());
    mesh.normals.push_back(
        (start ? -tangents[row] : tangents[row]).cast<float>());
    mesh.uvs.push_back(Eigen::Vector2f(0.5f, start ? 0.0f : 1.0f));
    for (int j = 0; j < sides; ++j) {
      const std::uint32_t a = row * (sides + 1) + j, b = a + 1;
      mesh.indices.push_back(center);
      mesh.indices.push_back(start ? b : a);
      mesh.indices.push_back(start ? a : b);
    }
  };
  if (cap_start) cap(0, true);
  if (cap_end) cap(n - 1, false);
  return mesh;
}

}  // namespace internal
}  // namespace flower
}  // namespace plantkit
