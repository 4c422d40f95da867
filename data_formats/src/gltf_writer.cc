// GLB / glTF writer (tinygltf). See scene_io.h for the frame and UV
// conventions.
#include <tiny_gltf.h>

#include <cstring>
#include <limits>
#include <map>
#include <ostream>

#include "plantkit/data_formats/atomic_file.h"
#include "scene_io_internal.h"

namespace plantkit {
namespace internal {
namespace {

constexpr int kArrayBuffer = TINYGLTF_TARGET_ARRAY_BUFFER;
constexpr int kElementArrayBuffer = TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER;

// plantkit Z up -> glTF Y up: (x, y, z) -> (x, z, -y).
Eigen::Vector3f ToGltfFrame(const Eigen::Vector3f& p) {
  return Eigen::Vector3f(p.x(), p.z(), -p.y());
}

// Exact for a signed permutation: no rounding added to the stored values.
std::vector<double> ToGltfTranslation(const Eigen::Vector3d& t) {
  return {t.x(), t.z(), -t.y()};
}
// The rotation conjugated by the frame change: its vector part maps like a
// position.
std::vector<double> ToGltfRotation(const Eigen::Quaterniond& q) {
  const Eigen::Quaterniond u = q.normalized();
  return {u.x(), u.z(), -u.y(), u.w()};
}
std::vector<double> ToGltfScale(const Eigen::Vector3d& s) {
  return {s.x(), s.z(), s.y()};
}

tinygltf::Value MetadataToExtras(const SceneNode& node) {
  tinygltf::Value::Object object;
  for (const auto& [key, value] : node.string_metadata) {
    object[key] = tinygltf::Value(value);
  }
  for (const auto& [key, value] : node.number_metadata) {
    object[key] = tinygltf::Value(value);
  }
  // The typed tag wins over a stray string; a user-defined organ (kOther)
  // keeps the name it has in string_metadata["organ"].
  if (node.organ != OrganType::kNone &&
      !(node.organ == OrganType::kOther &&
        node.string_metadata.count("organ"))) {
    object["organ"] = tinygltf::Value(std::string(ToString(node.organ)));
  }
  if (object.empty()) return tinygltf::Value();
  return tinygltf::Value(std::move(object));
}

void SetTransform(const Transform& t, tinygltf::Node* node) {
  if (!t.translation.isZero(0.0)) {
    node->translation = ToGltfTranslation(t.translation);
  }
  if (!(t.rotation.w() == 1.0 && t.rotation.vec().isZero(0.0))) {
    node->rotation = ToGltfRotation(t.rotation);
  }
  if (t.scale != Eigen::Vector3d::Ones()) node->scale = ToGltfScale(t.scale);
}

class GltfBuilder {
 public:
  explicit GltfBuilder(const SceneWriteOptions& options) : options_(options) {
    model_.buffers.emplace_back();
  }

  tinygltf::Model& model() { return model_; }

  // One triangle primitive from `mesh` (which has triangles).
  tinygltf::Primitive AddPrimitive(const TriangleMesh& mesh, int material) {
    tinygltf::Primitive primitive;
    primitive.mode = TINYGLTF_MODE_TRIANGLES;
    primitive.material = material;
    const size_t n = mesh.positions.size();

    std::vector<float> floats;
    floats.reserve(3 * n);
    Eigen::Vector3f lo =
        Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity());
    Eigen::Vector3f hi = -lo;
    for (const Eigen::Vector3f& p : mesh.positions) {
      const Eigen::Vector3f q = ToGltfFrame(p);
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
      floats.insert(floats.end(), {q.x(), q.y(), q.z()});
    }
    primitive.attributes["POSITION"] =
        AddAccessor(AddView(floats.data(), floats.size() * 4, kArrayBuffer),
                    TINYGLTF_COMPONENT_TYPE_FLOAT, n, TINYGLTF_TYPE_VEC3,
                    {lo.x(), lo.y(), lo.z()}, {hi.x(), hi.y(), hi.z()});

    if (options_.write_normals && mesh.normals.size() == n) {
      floats.clear();
      for (const Eigen::Vector3f& v : mesh.normals) {
        const Eigen::Vector3f q = ToGltfFrame(UnitNormal(v));
        floats.insert(floats.end(), {q.x(), q.y(), q.z()});
      }
      primitive.attributes["NORMAL"] =
          AddAccessor(AddView(floats.data(), floats.size() * 4, kArrayBuffer),
                      TINYGLTF_COMPONENT_TYPE_FLOAT, n, TINYGLTF_TYPE_VEC3);
    }
    if (options_.write_uvs && mesh.uvs.size() == n) {
      floats.clear();
      for (const Eigen::Vector2f& uv : mesh.uvs) {
        floats.insert(floats.end(), {uv.x(), 1.0f - uv.y()});
      }
      primitive.attributes["TEXCOORD_0"] =
          AddAccessor(AddView(floats.data(), floats.size() * 4, kArrayBuffer),
                      TINYGLTF_COMPONENT_TYPE_FLOAT, n, TINYGLTF_TYPE_VEC2);
    }

    // uint16 while every index fits below the primitive-restart value 65535.
    const size_t num_indices = mesh.indices.size();
    int view;
    int component_type;
    if (n <= 65535) {
      std::vector<std::uint16_t> small(mesh.indices.begin(),
                                       mesh.indices.end());
      view = AddView(small.data(), small.size() * 2, kElementArrayBuffer);
      component_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
    } else {
      view = AddView(mesh.indices.data(), num_indices * 4, kElementArrayBuffer);
      component_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    }
    primitive.indices =
        AddAccessor(view, component_type, num_indices, TINYGLTF_TYPE_SCALAR);
    return primitive;
  }

  // Appends bytes to the single buffer at a 4-byte aligned offset.
  int AddView(const void* bytes, size_t length, int target) {
    std::vector<unsigned char>& data = model_.buffers[0].data;
    data.resize((data.size() + 3) & ~size_t(3), 0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = data.size();
    view.byteLength = length;
    view.target = target;
    const size_t offset = data.size();
    data.resize(offset + length);
    std::memcpy(data.data() + offset, bytes, length);
    model_.bufferViews.push_back(std::move(view));
    return static_cast<int>(model_.bufferViews.size()) - 1;
  }

  int AddAccessor(int view,
                  int component_type,
                  size_t count,
                  int type,
                  std::vector<double> min = {},
                  std::vector<double> max = {}) {
    tinygltf::Accessor accessor;
    accessor.bufferView = view;
    accessor.byteOffset = 0;
    accessor.componentType = component_type;
    accessor.count = count;
    accessor.type = type;
    accessor.minValues = std::move(min);
    accessor.maxValues = std::move(max);
    model_.accessors.push_back(std::move(accessor));
    return static_cast<int>(model_.accessors.size()) - 1;
  }

 private:
  const SceneWriteOptions& options_;
  tinygltf::Model model_;
};

tinygltf::Material ToGltfMaterial(const Material& m) {
  tinygltf::Material out;
  out.name = m.name;
  out.pbrMetallicRoughness.baseColorFactor = {m.base_color[0], m.base_color[1],
                                              m.base_color[2], m.base_color[3]};
  out.pbrMetallicRoughness.roughnessFactor = m.roughness;
  out.pbrMetallicRoughness.metallicFactor = m.metallic;
  out.doubleSided = false;
  out.alphaMode = m.base_color[3] < 1.0f ? "BLEND" : "OPAQUE";
  return out;
}

// Childless nodes drawing one glTF mesh under one parent, two or more of
// them: what EXT_mesh_gpu_instancing collapses. Returns, per scene node, the
// group it belongs to (-1 for none) and the members of each group.
std::vector<int> InstanceGroups(const Scene& scene,
                                const std::vector<int>& gltf_mesh,
                                std::vector<std::vector<int>>* groups) {
  const int n = static_cast<int>(scene.nodes.size());
  std::vector<bool> has_child(n, false);
  for (const SceneNode& node : scene.nodes) {
    if (node.parent >= 0) has_child[node.parent] = true;
  }
  std::map<std::pair<int, int>, std::vector<int>> by_key;
  for (int k = 0; k < n; ++k) {
    const SceneNode& node = scene.nodes[k];
    if (has_child[k] || node.mesh < 0 || gltf_mesh[node.mesh] < 0) continue;
    by_key[{node.parent, node.mesh}].push_back(k);
  }
  std::vector<int> group_of(n, -1);
  for (auto& [key, members] : by_key) {
    if (members.size() < 2) continue;
    for (int k : members) group_of[k] = static_cast<int>(groups->size());
    groups->push_back(std::move(members));
  }
  return group_of;
}

// One node carrying every instance of a group (TRS relative to the parent).
tinygltf::Node InstancingNode(const Scene& scene,
                              const std::vector<int>& members,
                              int mesh,
                              GltfBuilder* builder) {
  const SceneNode& first = scene.nodes[members.front()];
  tinygltf::Node out;
  out.name = scene.meshes[first.mesh].name + "_instances";
  out.mesh = mesh;
  std::vector<float> translation, rotation, scale;
  translation.reserve(3 * members.size());
  rotation.reserve(4 * members.size());
  scale.reserve(3 * members.size());
  for (int k : members) {
    const Transform& t = scene.nodes[k].transform;
    for (double v : ToGltfTranslation(t.translation)) translation.push_back(v);
    for (double v : ToGltfRotation(t.rotation)) rotation.push_back(v);
    for (double v : ToGltfScale(t.scale)) scale.push_back(v);
  }
  const size_t count = members.size();
  tinygltf::Value::Object attributes;
  attributes["TRANSLATION"] = tinygltf::Value(builder->AddAccessor(
      builder->AddView(translation.data(), translation.size() * 4, 0),
      TINYGLTF_COMPONENT_TYPE_FLOAT, count, TINYGLTF_TYPE_VEC3));
  attributes["ROTATION"] = tinygltf::Value(builder->AddAccessor(
      builder->AddView(rotation.data(), rotation.size() * 4, 0),
      TINYGLTF_COMPONENT_TYPE_FLOAT, count, TINYGLTF_TYPE_VEC4));
  attributes["SCALE"] = tinygltf::Value(builder->AddAccessor(
      builder->AddView(scale.data(), scale.size() * 4, 0),
      TINYGLTF_COMPONENT_TYPE_FLOAT, count, TINYGLTF_TYPE_VEC3));
  tinygltf::Value::Object extension;
  extension["attributes"] = tinygltf::Value(std::move(attributes));
  out.extensions["EXT_mesh_gpu_instancing"] =
      tinygltf::Value(std::move(extension));
  tinygltf::Value::Object extras;
  extras["instances"] = tinygltf::Value(static_cast<int>(count));
  if (first.organ != OrganType::kNone) {
    extras["organ"] = tinygltf::Value(std::string(ToString(first.organ)));
  }
  out.extras = tinygltf::Value(std::move(extras));
  return out;
}

void AddHierarchy(const Scene& scene,
                  const SceneWriteOptions& options,
                  GltfBuilder* builder,
                  tinygltf::Scene* gltf_scene) {
  tinygltf::Model& model = builder->model();
  // Each pool mesh with triangles becomes one glTF mesh, stored once.
  std::vector<int> gltf_mesh(scene.meshes.size(), -1);
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    const SceneMesh& mesh = scene.meshes[m];
    if (mesh.geometry.empty()) continue;  // a glTF mesh needs a primitive
    tinygltf::Mesh out;
    out.name = mesh.name;
    out.primitives.push_back(
        builder->AddPrimitive(mesh.geometry, mesh.material));
    model.meshes.push_back(std::move(out));
    gltf_mesh[m] = static_cast<int>(model.meshes.size()) - 1;
  }
  std::vector<std::vector<int>> groups;
  const std::vector<int> group_of =
      options.gpu_instancing ? InstanceGroups(scene, gltf_mesh, &groups)
                             : std::vector<int>(scene.nodes.size(), -1);
  std::vector<bool> group_written(groups.size(), false);
  std::vector<int> gltf_node(scene.nodes.size(), -1);
  model.nodes.reserve(scene.nodes.size());
  for (size_t k = 0; k < scene.nodes.size(); ++k) {
    const SceneNode& node = scene.nodes[k];
    const int group = group_of[k];
    if (group >= 0 && group_written[group]) continue;
    tinygltf::Node out;
    if (group >= 0) {
      out = InstancingNode(scene, groups[group], gltf_mesh[node.mesh], builder);
      group_written[group] = true;
    } else {
      out.name = node.name;
      out.extras = MetadataToExtras(node);
      SetTransform(node.transform, &out);
      if (node.mesh >= 0) out.mesh = gltf_mesh[node.mesh];
    }
    const int index = static_cast<int>(model.nodes.size());
    model.nodes.push_back(std::move(out));
    gltf_node[k] = index;
    if (node.parent >= 0) {
      model.nodes[gltf_node[node.parent]].children.push_back(index);
    } else {
      gltf_scene->nodes.push_back(index);
    }
  }
  if (!groups.empty())
    model.extensionsUsed.push_back("EXT_mesh_gpu_instancing");
}

void AddMerged(const Scene& scene,
               GltfBuilder* builder,
               tinygltf::Scene* gltf_scene) {
  tinygltf::Model& model = builder->model();
  const std::vector<Eigen::Affine3d> world = scene.WorldTransforms();
  tinygltf::Mesh mesh;
  mesh.name = "plantkit_merged";
  for (int material = -1; material < static_cast<int>(scene.materials.size());
       ++material) {
    TriangleMesh merged;
    for (size_t k = 0; k < scene.nodes.size(); ++k) {
      const int node = static_cast<int>(k);
      if (scene.nodes[k].mesh < 0 || scene.MaterialOf(node) != material ||
          scene.MeshOf(node).empty()) {
        continue;
      }
      merged.Append(scene.WorldMesh(node, world));
    }
    if (merged.empty()) continue;
    mesh.primitives.push_back(builder->AddPrimitive(merged, material));
  }
  model.meshes.push_back(std::move(mesh));
  tinygltf::Node gltf_node;
  gltf_node.name = "plantkit_merged";
  gltf_node.mesh = 0;
  model.nodes.push_back(std::move(gltf_node));
  gltf_scene->nodes.push_back(0);
}

Status BuildModel(const Scene& scene,
                  const SceneWriteOptions& options,
                  tinygltf::Model* model_out) {
  GltfBuilder builder(options);
  tinygltf::Model& model = builder.model();
  model.asset.version = "2.0";
  model.asset.generator = options.generator;
  for (const Material& m : scene.materials) {
    model.materials.push_back(ToGltfMaterial(m));
  }

  tinygltf::Scene gltf_scene;
  gltf_scene.name = "plantkit";
  if (!scene.metadata.empty()) {
    tinygltf::Value::Object extras;
    for (const auto& [key, value] : scene.metadata) {
      extras[key] = tinygltf::Value(value);
    }
    gltf_scene.extras = tinygltf::Value(std::move(extras));
  }
  if (options.gltf_layout == GltfNodeLayout::kNodePerSceneNode) {
    AddHierarchy(scene, options, &builder, &gltf_scene);
  } else {
    AddMerged(scene, &builder, &gltf_scene);
  }
  model.buffers[0].data.resize((model.buffers[0].data.size() + 3) & ~size_t(3),
                               0);
  model.scenes.push_back(std::move(gltf_scene));
  model.defaultScene = 0;
  *model_out = std::move(model);
  return Status::Ok();
}

}  // namespace

Status WriteGltf(const std::string& path,
                 const Scene& scene,
                 const SceneWriteOptions& options,
                 bool binary) {
  tinygltf::Model model;
  Status status = BuildModel(scene, options, &model);
  if (!status.ok()) return status;
  return WriteFileAtomically(
      path,
      [&](std::ostream& out) {
        tinygltf::TinyGLTF gltf;
        if (!gltf.WriteGltfSceneToStream(
                &model, out, options.pretty_json && !binary, binary)) {
          return Status::IoError(path + ": tinygltf could not serialize");
        }
        return Status::Ok();
      },
      /*binary=*/true);
}

}  // namespace internal
}  // namespace plantkit
