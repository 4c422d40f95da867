#include "plantkit/data_formats/scene.h"

namespace plantkit {

int Scene::num_vertices() const {
  int n = 0;
  for (const SceneNode& node : nodes) n += node.mesh.num_vertices();
  return n;
}

int Scene::num_triangles() const {
  int n = 0;
  for (const SceneNode& node : nodes) n += node.mesh.num_triangles();
  return n;
}

TriangleMesh Scene::Merged() const {
  TriangleMesh out;
  for (const SceneNode& node : nodes) out.Append(node.mesh);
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
