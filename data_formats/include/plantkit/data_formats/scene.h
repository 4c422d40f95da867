#ifndef PLANTKIT_DATA_FORMATS_SCENE_H_
#define PLANTKIT_DATA_FORMATS_SCENE_H_

// A scene: a pool of meshes and a hierarchy of nodes that place them.
//
// Many nodes may reference one mesh (instancing): 10^4 leaves of one template
// are 10^4 nodes and one mesh, and the glTF writer stores that mesh once. A
// node's `transform` is relative to its parent; a parent always comes before
// its children in `nodes` (parent index < node index), so one forward pass
// computes every world transform and no walk over the hierarchy recurses. The
// usual layout is plant -> axes -> organs, but any tree of nodes is valid.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "plantkit/data_formats/organ_type.h"
#include "plantkit/data_formats/triangle_mesh.h"

namespace plantkit {

/// A PBR-style material, as exported to glTF/MTL.
struct Material {
  std::string name;
  Eigen::Vector4f base_color{0.8f, 0.8f, 0.8f,
                             1.0f};  ///< linear RGBA in [0, 1]
  float roughness = 0.9f;            ///< [0, 1]
  float metallic = 0.0f;             ///< [0, 1]
  /// Index into Scene::textures of the base-colour image (multiplied by
  /// base_color, as in glTF), -1 for none. Needs UVs on the meshes.
  int base_color_texture = -1;
  /// Cut-out transparency: fragments whose alpha is below alpha_cutoff are
  /// discarded (glTF alphaMode MASK), for leaf blades drawn by their image's
  /// alpha.
  bool alpha_mask = false;
  float alpha_cutoff = 0.5f;  ///< [0, 1]
  bool double_sided = false;  ///< both faces drawn (leaves, petals)
  /// An image file the texturing step draws this material from instead of
  /// the species' or a procedural one (a per-branch `texture` edit); absolute
  /// or relative to the working directory. Not written by any format.
  std::string image_file;
  /// The texturing step draws its procedural image in base_color even where
  /// the species names an image file (an axis edited to its own colour).
  bool procedural_image = false;
};

/// An encoded image a material samples (glTF image + texture + sampler, an
/// OBJ's map_Kd file). Kept encoded so writers embed the bytes as they are.
struct SceneTexture {
  std::string name;                     ///< one token, e.g. "bark_trunk"
  std::string mime_type = "image/png";  ///< "image/png" or "image/jpeg"
  std::string data;                     ///< the encoded file bytes
  int width = 0, height = 0;            ///< [pixels]
  /// Wrap mode of both coordinates: repeat (tiling bark: v runs over many
  /// copies) or clamp to the edge (one copy, e.g. a leaf blade).
  bool repeat = true;
};

/// Translation, rotation, scale (applied in the order scale, rotate,
/// translate), what glTF nodes and EXT_mesh_gpu_instancing store.
struct Transform {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();         ///< [m]
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  ///< unit
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();  ///< per local axis, != 0

  /// T * R * S as one affine map.
  Eigen::Affine3d Matrix() const;
  bool IsIdentity() const;
};

/// One mesh of the pool, with the material it is drawn with.
struct SceneMesh {
  std::string name;       ///< e.g. "leaf_template_mature" or "axis_12"
  TriangleMesh geometry;  ///< in the frame of the nodes that reference it
  int material = -1;      ///< index into Scene::materials, -1 for the default
};

/// One node of the hierarchy. Metadata values are kept as strings or numbers
/// and exported to glTF `extras` (they reach three.js `userData`), next to the
/// typed `organ` tag.
struct SceneNode {
  std::string name;  ///< e.g. "axis_12" or "leaf_3"
  int parent = -1;   ///< index into Scene::nodes (< this node's), -1 for a root
  Transform transform;  ///< relative to the parent (or to the scene)
  int mesh = -1;        ///< index into Scene::meshes, -1 for none
  OrganType organ = OrganType::kNone;
  std::map<std::string, std::string>
      string_metadata;                            ///< e.g. {"template", "a"}
  std::map<std::string, double> number_metadata;  ///< e.g. {"rank", 3}
};

/// What the modelling pipeline produces and every mesh writer consumes.
struct Scene {
  std::vector<Material> materials;
  std::vector<SceneTexture> textures;  ///< what materials' textures index
  std::vector<SceneMesh> meshes;
  std::vector<SceneNode> nodes;
  std::map<std::string, std::string>
      metadata;  ///< scene-level, e.g. {"generator", ...}

  /// Adds a mesh to the pool; returns its index.
  int AddMesh(TriangleMesh geometry, int material, std::string name);
  /// Adds a node; returns its index. Its parent must already be in the scene.
  int AddNode(SceneNode node);
  /// Adds a root node named `name` drawing a new mesh (the common one-mesh,
  /// one-node case); returns the node index.
  int AddMeshNode(std::string name, TriangleMesh geometry, int material = -1);

  /// The mesh node `node` draws (an empty mesh when it draws none) and its
  /// material (-1 when none or default).
  const TriangleMesh& MeshOf(int node) const;
  int MaterialOf(int node) const;

  /// Node-to-scene transforms of every node, one pass (parents first).
  std::vector<Eigen::Affine3d> WorldTransforms() const;
  /// The mesh of `node` in scene coordinates, given WorldTransforms().
  TriangleMesh WorldMesh(int node,
                         const std::vector<Eigen::Affine3d>& world) const;

  /// Expanded counts: what a renderer draws, each mesh counted once per node
  /// that references it.
  std::int64_t num_vertices() const;
  std::int64_t num_triangles() const;
  /// Stored counts: each mesh of the pool once (what an instancing file holds).
  std::int64_t num_stored_vertices() const;
  std::int64_t num_stored_triangles() const;

  /// Every node's mesh in scene coordinates merged into one mesh (attributes
  /// kept when every merged mesh has them).
  TriangleMesh Merged() const;
  /// Index of the material named `name`, adding it with `color` if absent.
  int FindOrAddMaterial(const std::string& name, const Eigen::Vector4f& color);
};

}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_SCENE_H_
