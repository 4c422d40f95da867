#include "plantkit/data_formats/scene.h"

#include <stdexcept>

namespace plantkit {

Eigen::Affine3d Transform::Matrix() const {
  Eigen::Affine3d m = Eigen::Affine3d::Identity();
  m.translate(translation);
  m.rotate(rotation);
  m.scale(scale);
  return m;
}

bool Transform::IsIdentity() const {
  return translation.isZero(0.0) && scale == Eigen::Vector3d::Ones() &&
         rotation.w() == 1.0 && rotation.vec().isZero(0.0);
}

int Scene::AddMesh(TriangleMesh geometry, int material, std::string name) {
  SceneMesh mesh;
  mesh.name = std::move(name);
  mesh.geometry = std::move(geometry);
  mesh.material = material;
  meshes.push_back(std::move(mesh));
  return static_cast<int>(meshes.size()) - 1;
}

int Scene::AddNode(SceneNode node) {
  if (node.parent >= static_cast<int>(nodes.size()) || node.parent < -1) {
    throw std::invalid_argument("ERROR (Scene::AddNode): parent " +
                                std::to_string(node.parent) + " of node '" +
                                node.name + "' is not in the scene yet");
  }
  nodes.push_back(std::move(node));
  return static_cast<int>(nodes.size()) - 1;
}

int Scene::AddMeshNode(std::string name, TriangleMesh geometry, int material) {
  SceneNode node;
  node.name = name;
  node.mesh = AddMesh(std::move(geometry), material, std::move(name));
  return AddNode(std::move(node));
}

const TriangleMesh& Scene::MeshOf(int node) const {
  static const TriangleMesh kEmpty;
  const int m = nodes.at(node).mesh;
  return m >= 0 && m < static_cast<int>(meshes.size()) ? meshes[m].geometry
                                                       : kEmpty;
}

int Scene::MaterialOf(int node) const {
  const int m = nodes.at(node).mesh;
  return m >= 0 && m < static_cast<int>(meshes.size()) ? meshes[m].material
                                                       : -1;
}

std::vector<Eigen::Affine3d> Scene::WorldTransforms() const {
  std::vector<Eigen::Affine3d> world(nodes.size());
  for (size_t k = 0; k < nodes.size(); ++k) {
    const int p = nodes[k].parent;
    const Eigen::Affine3d local = nodes[k].transform.Matrix();
    // A parent index that does not precede the node is a broken scene (the
    // writers refuse it); treat the node as a root rather than read garbage.
    world[k] = p >= 0 && p < static_cast<int>(k) ? world[p] * local : local;
  }
  return world;
}

TriangleMesh Scene::WorldMesh(int node,
                              const std::vector<Eigen::Affine3d>& world) const {
  TriangleMesh out = MeshOf(node);
  const Eigen::Affine3d& m = world.at(node);
  if (m.matrix().isIdentity(0.0)) return out;
  const Eigen::Matrix3f linear = m.linear().cast<float>();
  const Eigen::Vector3f translation = m.translation().cast<float>();
  for (Eigen::Vector3f& p : out.positions) p = linear * p + translation;
  if (!out.normals.empty()) {
    // Normals follow the inverse transpose (non-uniform scale).
    const Eigen::Matrix3f normal_matrix =
        m.linear().inverse().transpose().cast<float>();
    for (Eigen::Vector3f& n : out.normals) {
      const Eigen::Vector3f t = normal_matrix * n;
      const float norm = t.norm();
      n = norm > 0.0f ? Eigen::Vector3f(t / norm) : t;
    }
  }
  if (m.linear().determinant() < 0.0) {
    // A mirroring transform turns triangles inside out: keep them CCW.
    for (size_t i = 0; i + 2 < out.indices.size(); i += 3) {
      std::swap(out.indices[i + 1], out.indices[i + 2]);
    }
  }
  return out;
}

std::int64_t Scene::num_vertices() const {
  std::int64_t n = 0;
  for (size_t k = 0; k < nodes.size(); ++k) {
    n += MeshOf(static_cast<int>(k)).num_vertices();
  }
  return n;
}

std::int64_t Scene::num_triangles() const {
  std::int64_t n = 0;
  for (size_t k = 0; k < nodes.size(); ++k) {
    n += MeshOf(static_cast<int>(k)).num_triangles();
  }
  return n;
}

std::int64_t Scene::num_stored_vertices() const {
  std::int64_t n = 0;
  for (const SceneMesh& m : meshes) n += m.geometry.num_vertices();
  return n;
}

std::int64_t Scene::num_stored_triangles() const {
  std::int64_t n = 0;
  for (const SceneMesh& m : meshes) n += m.geometry.num_triangles();
  return n;
}

TriangleMesh Scene::Merged() const {
  const std::vector<Eigen::Affine3d> world = WorldTransforms();
  TriangleMesh out;
  for (size_t k = 0; k < nodes.size(); ++k) {
    if (nodes[k].mesh < 0) continue;
    out.Append(WorldMesh(static_cast<int>(k), world));
  }
  return out;
}

int Scene::FindOrAddMaterial(const std::string& name,
                             const Eigen::Vector4f& color) {
  for (size_t i = 0; i < materials.size(); ++i) {
    if (materials[i].name == name) return static_cast<int>(i);
  }
  Material m;
  m.name = name;
  m.base_color = color;
  materials.push_back(m);
  return static_cast<int>(materials.size()) - 1;
}

}  // namespace plantkit
