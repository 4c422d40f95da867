#ifndef PLANTKIT_DATA_FORMATS_SCENE_H_
#define PLANTKIT_DATA_FORMATS_SCENE_H_

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "plantkit/data_formats/triangle_mesh.h"

namespace plantkit {

/// A PBR-style material, as exported to glTF/MTL.
struct Material {
  std::string name;
  Eigen::Vector4f base_color{0.8f, 0.8f, 0.8f,
                             1.0f};  ///< linear RGBA in [0, 1]
  float roughness = 0.9f;            ///< [0, 1]
  float metallic = 0.0f;             ///< [0, 1]
};

/// One named node of a scene: a mesh with its material and metadata. Metadata
/// values are kept as strings or numbers and exported to glTF `extras` (they
/// reach three.js `userData`).
struct SceneNode {
  std::string name;  ///< e.g. "axis_12" or "leaf_3"
  TriangleMesh mesh;
  int material = -1;  ///< index into Scene::materials, -1 for the default
  std::map<std::string, std::string>
      string_metadata;                            ///< e.g. {"organ", "branch"}
  std::map<std::string, double> number_metadata;  ///< e.g. {"rank", 3}
};

/// What the modelling pipeline produces and every mesh writer consumes.
struct Scene {
  std::vector<Material> materials;
  std::vector<SceneNode> nodes;
  std::map<std::string, std::string>
      metadata;  ///< scene-level, e.g. {"generator", ...}

  int num_vertices() const;
  int num_triangles() const;
  /// All nodes merged into one mesh (attributes kept when every node has them).
  TriangleMesh Merged() const;
  /// Index of the material named `name`, adding it with `color` if absent.
  int FindOrAddMaterial(const std::string& name, const Eigen::Vector4f& color);
};

}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_SCENE_H_
