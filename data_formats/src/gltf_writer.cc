// GLB / glTF writer (tinygltf). See scene_io.h for the frame and UV
// conventions.
#include <tiny_gltf.h>

#include <cctype>
#include <charconv>
#include <cstring>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <tuple>
#include <vector>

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
// position. A quaternion unit to 1e-6 (what WriteScene accepts, inside the
// validator's tolerance) is kept as given, so rounded values stay short.
std::vector<double> ToGltfRotation(const Eigen::Quaterniond& q) {
  const Eigen::Quaterniond u =
      std::abs(q.norm() - 1.0) <= 1e-6 ? q : q.normalized();
  return {u.x(), u.z(), -u.y(), u.w()};
}
std::vector<double> ToGltfScale(const Eigen::Vector3d& s) {
  return {s.x(), s.z(), s.y()};
}

// The node array is written as JSON text here rather than through
// tinygltf: its Value tree costs seconds and ~4 allocations per value for
// 10^5 organs, all spent on the node array.
void AppendJsonString(const std::string& text, std::string* out) {
  out->push_back('"');
  for (const char c : text) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out->push_back('\\');
      out->push_back(c);
    } else if (u < 0x20) {
      static const char kHex[] = "0123456789abcdef";
      out->append("\\u00");
      out->push_back(kHex[u >> 4]);
      out->push_back(kHex[u & 15]);
    } else {
      out->push_back(c);
    }
  }
  out->push_back('"');
}

// Shortest text that reads back to the same double; non-finite values never
// reach here (CheckSceneForWriting and the metadata writers reject them).
void AppendJsonNumber(double value, std::string* out) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out->append(buffer, result.ptr);
}

void AppendJsonInt(long value, std::string* out) {
  char buffer[24];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out->append(buffer, result.ptr);
}

void AppendKey(const char* key, bool* first, std::string* out) {
  if (!*first) out->push_back(',');
  *first = false;
  out->push_back('"');
  out->append(key);
  out->append("\":");
}

void AppendNumberArray(const char* key,
                       const std::vector<double>& values,
                       bool* first,
                       std::string* out) {
  AppendKey(key, first, out);
  out->push_back('[');
  for (size_t i = 0; i < values.size(); ++i) {
    if (i) out->push_back(',');
    AppendJsonNumber(values[i], out);
  }
  out->push_back(']');
}

// The node's metadata as a glTF extras object ("" when it has none). A
// number wins over a string of the same key; the typed organ tag wins over
// both, except that a user-defined organ (kOther) keeps the name it has in
// string_metadata["organ"].
void AppendExtras(const SceneNode& node, bool* first, std::string* out) {
  const bool tag =
      node.organ != OrganType::kNone &&
      !(node.organ == OrganType::kOther && node.string_metadata.count("organ"));
  if (!tag && node.string_metadata.empty() && node.number_metadata.empty())
    return;
  AppendKey("extras", first, out);
  out->push_back('{');
  bool first_key = true;
  auto key = [&](const std::string& k) {
    if (!first_key) out->push_back(',');
    first_key = false;
    AppendJsonString(k, out);
    out->push_back(':');
  };
  if (tag) {
    key("organ");
    AppendJsonString(ToString(node.organ), out);
  }
  for (const auto& [k, value] : node.string_metadata) {
    if ((tag && k == "organ") || node.number_metadata.count(k)) continue;
    key(k);
    AppendJsonString(value, out);
  }
  for (const auto& [k, value] : node.number_metadata) {
    if (tag && k == "organ") continue;
    key(k);
    AppendJsonNumber(value, out);
  }
  out->push_back('}');
}

void AppendTransform(const Transform& t, bool* first, std::string* out) {
  if (!t.translation.isZero(0.0)) {
    AppendNumberArray("translation", ToGltfTranslation(t.translation), first,
                      out);
  }
  if (!(t.rotation.w() == 1.0 && t.rotation.vec().isZero(0.0))) {
    AppendNumberArray("rotation", ToGltfRotation(t.rotation), first, out);
  }
  if (t.scale != Eigen::Vector3d::Ones()) {
    AppendNumberArray("scale", ToGltfScale(t.scale), first, out);
  }
}

void AppendChildren(const std::vector<int>& children,
                    bool* first,
                    std::string* out) {
  if (children.empty()) return;
  AppendKey("children", first, out);
  out->push_back('[');
  for (size_t i = 0; i < children.size(); ++i) {
    if (i) out->push_back(',');
    AppendJsonInt(children[i], out);
  }
  out->push_back(']');
}

// What the glTF "nodes" array and the scene's root list become.
struct NodesJson {
  std::string nodes = "[]";
  std::string roots = "[]";
};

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
  out.doubleSided = m.double_sided;
  out.alphaMode = m.base_color[3] < 1.0f ? "BLEND" : "OPAQUE";
  if (m.alpha_mask) {
    out.alphaMode = "MASK";
    out.alphaCutoff = m.alpha_cutoff;
  }
  return out;
}

// Images (embedded in the buffer), one sampler per wrap mode used, one
// texture per image; materials get their baseColorTexture. Nothing is added
// for a scene without textures, so untextured files stay as they were.
void AddTextures(const Scene& scene,
                 const SceneWriteOptions& options,
                 GltfBuilder* builder) {
  tinygltf::Model& model = builder->model();
  if (scene.textures.empty() || !options.write_uvs) return;
  std::vector<bool> used(scene.textures.size(), false);
  for (const Material& m : scene.materials)
    if (m.base_color_texture >= 0) used[m.base_color_texture] = true;
  std::vector<int> gltf_texture(scene.textures.size(), -1);
  int sampler_of[2] = {-1, -1};  // clamp, repeat
  for (size_t k = 0; k < scene.textures.size(); ++k) {
    if (!used[k]) continue;
    const SceneTexture& t = scene.textures[k];
    tinygltf::Image image;
    image.name = t.name;
    image.mimeType = t.mime_type;
    image.bufferView = builder->AddView(t.data.data(), t.data.size(), 0);
    model.images.push_back(std::move(image));
    int& sampler = sampler_of[t.repeat ? 1 : 0];
    if (sampler < 0) {
      tinygltf::Sampler s;
      s.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
      s.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
      s.wrapS = s.wrapT = t.repeat ? TINYGLTF_TEXTURE_WRAP_REPEAT
                                   : TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
      model.samplers.push_back(s);
      sampler = static_cast<int>(model.samplers.size()) - 1;
    }
    tinygltf::Texture texture;
    texture.name = t.name;
    texture.source = static_cast<int>(model.images.size()) - 1;
    texture.sampler = sampler;
    model.textures.push_back(std::move(texture));
    gltf_texture[k] = static_cast<int>(model.textures.size()) - 1;
  }
  for (size_t k = 0; k < scene.materials.size(); ++k) {
    const int t = scene.materials[k].base_color_texture;
    if (t >= 0)
      model.materials[k].pbrMetallicRoughness.baseColorTexture.index =
          gltf_texture[t];
  }
}

// Nodes drawing one glTF mesh under one parent, two or more of them: what
// EXT_mesh_gpu_instancing collapses. A member may have children when they
// are its further parts (a multi-part organ: childless, untagged, mesh drawn
// in the organ's frame with no transform of their own); the members of a
// group then have the same part meshes in the same order, and each part
// becomes an instancing node of its own beside the organ's, with the same
// per-instance transforms (untagged, like the parts).
struct InstanceGroup {
  std::vector<int> members;      // scene nodes, in scene order
  std::vector<int> part_meshes;  // scene meshes of the parts, child order
};

// The part meshes of node k in child order, or false when a child of k is
// not a plain part (see above).
bool PartMeshesOf(const Scene& scene,
                  const std::vector<std::vector<int>>& children_of,
                  const std::vector<int>& gltf_mesh,
                  int k,
                  std::vector<int>* parts) {
  parts->clear();
  for (int c : children_of[k]) {
    const SceneNode& child = scene.nodes[c];
    if (!children_of[c].empty() || child.mesh < 0 ||
        gltf_mesh[child.mesh] < 0 || child.organ != OrganType::kNone ||
        !child.transform.IsIdentity()) {
      return false;
    }
    parts->push_back(child.mesh);
  }
  return true;
}

// Per scene node: the group it belongs to, -1 for none, -2 for a part
// absorbed into its organ's group (written by the group's part nodes).
std::vector<int> InstanceGroups(const Scene& scene,
                                const std::vector<int>& gltf_mesh,
                                std::vector<InstanceGroup>* groups) {
  const int n = static_cast<int>(scene.nodes.size());
  std::vector<std::vector<int>> children_of(n);
  for (int k = 0; k < n; ++k) {
    if (scene.nodes[k].parent >= 0)
      children_of[scene.nodes[k].parent].push_back(k);
  }
  // The one per-organ value a group keeps (in its extras) is an
  // inflorescence's flower count, so only organs with the same count group.
  using Key = std::tuple<int, int, std::vector<int>, double>;
  std::map<Key, std::vector<int>> by_key;
  std::vector<int> parts;
  for (int k = 0; k < n; ++k) {
    const SceneNode& node = scene.nodes[k];
    if (node.mesh < 0 || gltf_mesh[node.mesh] < 0) continue;
    if (!PartMeshesOf(scene, children_of, gltf_mesh, k, &parts)) continue;
    const auto flowers = node.number_metadata.find("flowers");
    by_key[{node.parent, node.mesh, parts,
            flowers == node.number_metadata.end() ? -1.0 : flowers->second}]
        .push_back(k);
  }
  std::vector<int> group_of(n, -1);
  for (auto& [key, members] : by_key) {
    if (members.size() < 2) continue;
    for (int k : members) {
      group_of[k] = static_cast<int>(groups->size());
      for (int c : children_of[k]) group_of[c] = -2;
    }
    groups->push_back({std::move(members), std::get<2>(key)});
  }
  return group_of;
}

// One node carrying every instance of a group (TRS relative to the parent),
// appended to `out` as a JSON object. `part` < 0 draws the organs' own mesh,
// otherwise their part number `part`; a part node's extras say
// "part_of_instances" instead of "instances" and name no organ, so a reader
// counts each organ once.
void AppendInstancingNode(const Scene& scene,
                          const InstanceGroup& group,
                          int part,
                          const std::vector<int>& gltf_mesh,
                          const std::vector<int>& children,
                          GltfBuilder* builder,
                          std::string* out) {
  const std::vector<int>& members = group.members;
  const SceneNode& first = scene.nodes[members.front()];
  const int scene_mesh = part < 0 ? first.mesh : group.part_meshes[part];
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
  const int t_accessor = builder->AddAccessor(
      builder->AddView(translation.data(), translation.size() * 4, 0),
      TINYGLTF_COMPONENT_TYPE_FLOAT, count, TINYGLTF_TYPE_VEC3);
  const int r_accessor = builder->AddAccessor(
      builder->AddView(rotation.data(), rotation.size() * 4, 0),
      TINYGLTF_COMPONENT_TYPE_FLOAT, count, TINYGLTF_TYPE_VEC4);
  const int s_accessor = builder->AddAccessor(
      builder->AddView(scale.data(), scale.size() * 4, 0),
      TINYGLTF_COMPONENT_TYPE_FLOAT, count, TINYGLTF_TYPE_VEC3);
  out->push_back('{');
  bool first_key = true;
  AppendChildren(children, &first_key, out);
  AppendKey("extensions", &first_key, out);
  out->append("{\"EXT_mesh_gpu_instancing\":{\"attributes\":{\"ROTATION\":");
  AppendJsonInt(r_accessor, out);
  out->append(",\"SCALE\":");
  AppendJsonInt(s_accessor, out);
  out->append(",\"TRANSLATION\":");
  AppendJsonInt(t_accessor, out);
  out->append("}}}");
  AppendKey("extras", &first_key, out);
  out->append(part < 0 ? "{\"instances\":" : "{\"part_of_instances\":");
  AppendJsonInt(static_cast<long>(count), out);
  if (part < 0 && first.organ != OrganType::kNone) {
    out->append(",\"organ\":");
    AppendJsonString(ToString(first.organ), out);
    const auto flowers = first.number_metadata.find("flowers");
    if (flowers != first.number_metadata.end()) {
      out->append(",\"flowers\":");
      AppendJsonNumber(flowers->second, out);
    }
  }
  out->push_back('}');
  AppendKey("mesh", &first_key, out);
  AppendJsonInt(gltf_mesh[scene_mesh], out);
  AppendKey("name", &first_key, out);
  AppendJsonString(scene.meshes[scene_mesh].name + "_instances", out);
  out->push_back('}');
}

NodesJson AddHierarchy(const Scene& scene,
                       const SceneWriteOptions& options,
                       GltfBuilder* builder) {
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
  std::vector<InstanceGroup> groups;
  const std::vector<int> group_of =
      options.gpu_instancing ? InstanceGroups(scene, gltf_mesh, &groups)
                             : std::vector<int>(scene.nodes.size(), -1);

  // glTF indices first (an instancing group is one node where its first
  // member is, then one per part), so that a parent can list its children.
  struct Emitted {
    int node;       // scene node written (a group's first member)
    int part = -1;  // for a group: its part drawn (-1: the organ's mesh)
  };
  const size_t n = scene.nodes.size();
  std::vector<int> gltf_node(n, -1);
  std::vector<Emitted> emitted;
  emitted.reserve(n);
  std::vector<bool> group_written(groups.size(), false);
  for (size_t k = 0; k < n; ++k) {
    const int group = group_of[k];
    if (group == -2) continue;  // written by its group's part node
    if (group >= 0) {
      if (group_written[group]) continue;
      group_written[group] = true;
    }
    gltf_node[k] = static_cast<int>(emitted.size());
    emitted.push_back({static_cast<int>(k)});
    if (group < 0) continue;
    for (size_t p = 0; p < groups[group].part_meshes.size(); ++p)
      emitted.push_back({static_cast<int>(k), static_cast<int>(p)});
  }
  std::vector<std::vector<int>> children(emitted.size());
  NodesJson json;
  json.roots = "[";
  for (size_t i = 0; i < emitted.size(); ++i) {
    const int parent = scene.nodes[emitted[i].node].parent;
    if (parent >= 0) {
      children[gltf_node[parent]].push_back(static_cast<int>(i));
    } else {
      if (json.roots.size() > 1) json.roots.push_back(',');
      AppendJsonInt(static_cast<long>(i), &json.roots);
    }
  }
  json.roots.push_back(']');

  json.nodes = "[";
  json.nodes.reserve(200 * emitted.size() + 2);
  for (size_t i = 0; i < emitted.size(); ++i) {
    if (i) json.nodes.push_back(',');
    const SceneNode& node = scene.nodes[emitted[i].node];
    const int group = group_of[emitted[i].node];
    if (group >= 0) {
      AppendInstancingNode(scene, groups[group], emitted[i].part, gltf_mesh,
                           children[i], builder, &json.nodes);
      continue;
    }
    // Keys in the order tinygltf writes them.
    json.nodes.push_back('{');
    bool first = true;
    AppendChildren(children[i], &first, &json.nodes);
    AppendExtras(node, &first, &json.nodes);
    if (node.mesh >= 0 && gltf_mesh[node.mesh] >= 0) {
      AppendKey("mesh", &first, &json.nodes);
      AppendJsonInt(gltf_mesh[node.mesh], &json.nodes);
    }
    if (!node.name.empty()) {
      AppendKey("name", &first, &json.nodes);
      AppendJsonString(node.name, &json.nodes);
    }
    AppendTransform(node.transform, &first, &json.nodes);
    json.nodes.push_back('}');
  }
  json.nodes.push_back(']');
  if (!groups.empty())
    model.extensionsUsed.push_back("EXT_mesh_gpu_instancing");
  return json;
}

NodesJson AddMerged(const Scene& scene, GltfBuilder* builder) {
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
  NodesJson json;
  json.nodes = "[{\"mesh\":0,\"name\":\"plantkit_merged\"}]";
  json.roots = "[0]";
  return json;
}

// Everything but the nodes in `model_out`; the node array and the scene's
// root list as JSON text in `nodes`.
Status BuildModel(const Scene& scene,
                  const SceneWriteOptions& options,
                  tinygltf::Model* model_out,
                  NodesJson* nodes) {
  GltfBuilder builder(options);
  tinygltf::Model& model = builder.model();
  model.asset.version = "2.0";
  model.asset.generator = options.generator;
  for (const Material& m : scene.materials) {
    model.materials.push_back(ToGltfMaterial(m));
  }
  AddTextures(scene, options, &builder);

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
    *nodes = AddHierarchy(scene, options, &builder);
  } else {
    *nodes = AddMerged(scene, &builder);
  }
  model.buffers[0].data.resize((model.buffers[0].data.size() + 3) & ~size_t(3),
                               0);
  model.scenes.push_back(std::move(gltf_scene));
  model.defaultScene = 0;
  *model_out = std::move(model);
  return Status::Ok();
}

// GLB is little endian, as we are.
void AppendU32(std::uint32_t v, std::string* out) {
  out->append(reinterpret_cast<const char*>(&v), 4);
}

// Standard base64 with padding (RFC 4648), as tinygltf encodes buffers.
std::string Base64(const std::vector<unsigned char>& data) {
  static const char kTable[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((data.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < data.size(); i += 3) {
    const std::uint32_t v = (std::uint32_t{data[i]} << 16) |
                            (std::uint32_t{data[i + 1]} << 8) | data[i + 2];
    out.push_back(kTable[(v >> 18) & 63]);
    out.push_back(kTable[(v >> 12) & 63]);
    out.push_back(kTable[(v >> 6) & 63]);
    out.push_back(kTable[v & 63]);
  }
  if (i < data.size()) {
    const bool two = i + 1 < data.size();
    const std::uint32_t v = (std::uint32_t{data[i]} << 16) |
                            (two ? std::uint32_t{data[i + 1]} << 8 : 0);
    out.push_back(kTable[(v >> 18) & 63]);
    out.push_back(kTable[(v >> 12) & 63]);
    out.push_back(two ? kTable[(v >> 6) & 63] : '=');
    out.push_back('=');
  }
  return out;
}

// The value of `key` replaced by `text` in the dumped JSON `json`. The
// placeholder is a string no tinygltf output contains.
bool Splice(const std::string& placeholder,
            const std::string& text,
            std::string* json) {
  const size_t at = json->find(placeholder);
  if (at == std::string::npos) return false;
  json->replace(at, placeholder.size(), text);
  return true;
}

// Placeholders given to tinygltf (see WriteGltf): a node of this name stands
// for the node array, the scene's name for its name and roots.
const char kNodesPlaceholder[] = "\x01plantkit node array\x01";
const char kScenePlaceholder[] = "\x01plantkit scene\x01";

// tinygltf's JSON of the model with the placeholders and its empty buffer
// replaced as text: the streamed node array, the scene's roots, and the
// buffer (its length for a GLB, also its base64 data URI for a .gltf). No
// JSON parser reads the document, which describes every mesh (a parse and
// dump of it was a tenth of writing 10^4 axes), nor a string of tens of
// megabytes.
bool SpliceIntoText(const NodesJson& nodes,
                    const std::string& scene_name,
                    bool binary,
                    const std::vector<unsigned char>& bin,
                    std::string* text) {
  // tinygltf ends its stream with a newline.
  while (!text->empty() &&
         std::isspace(static_cast<unsigned char>(text->back())))
    text->pop_back();
  const std::string empty_buffer =
      "{\"byteLength\":0,\"uri\":\"data:application/octet-stream;base64,\"}";
  std::string buffer = "{\"byteLength\":" + std::to_string(bin.size());
  if (!binary) {
    buffer +=
        ",\"uri\":\"data:application/octet-stream;base64," + Base64(bin) + "\"";
  }
  buffer += "}";
  std::string scene =
      scene_name.empty()
          ? std::string()
          : "\"name\":" + nlohmann::json(scene_name).dump() + ",";
  scene += "\"nodes\":" + nodes.roots;
  return Splice("[{\"name\":" + nlohmann::json(kNodesPlaceholder).dump() + "}]",
                nodes.nodes, text) &&
         Splice("\"name\":" + nlohmann::json(kScenePlaceholder).dump(), scene,
                text) &&
         Splice(empty_buffer, buffer, text);
}

// The .gltf text (pretty printed on request), or a GLB up to the BIN chunk's
// data, which the caller writes after it from `bin` itself: the buffer is
// then never copied (each copy of a 40 MB buffer into fresh memory cost more
// than the rest of the write).
Status AssembleDocument(const std::string& path,
                        std::string text,
                        const SceneWriteOptions& options,
                        bool binary,
                        const std::vector<unsigned char>& bin,
                        std::string* document) {
  if (!binary) {
    *document = options.pretty_json ? nlohmann::json::parse(text).dump(2)
                                    : std::move(text);
    return Status::Ok();
  }
  while (text.size() % 4 != 0) text.push_back(' ');  // JSON chunk padding
  std::string bin_chunk;  // length and type of the BIN chunk
  AppendU32(static_cast<std::uint32_t>(bin.size()), &bin_chunk);
  bin_chunk.append("BIN\0", 4);
  const size_t total = 20 + text.size() + bin_chunk.size() + bin.size();
  if (total > 0xffffffffu) {
    return Status::InvalidInput(path + ": " + std::to_string(total) +
                                " bytes, more than a GLB can hold (4 GiB)");
  }
  document->clear();
  document->reserve(20 + text.size() + bin_chunk.size());
  document->append("glTF", 4);
  AppendU32(2, document);
  AppendU32(static_cast<std::uint32_t>(total), document);
  AppendU32(static_cast<std::uint32_t>(text.size()), document);
  document->append("JSON", 4);
  document->append(text);
  document->append(bin_chunk);
  return Status::Ok();
}

}  // namespace

Status WriteGltf(const std::string& path,
                 const Scene& scene,
                 const SceneWriteOptions& options,
                 bool binary) {
  tinygltf::Model model;
  NodesJson nodes;
  Status status = BuildModel(scene, options, &model, &nodes);
  if (!status.ok()) return status;
  // The buffer leaves the model before tinygltf sees it (tinygltf then writes
  // only the JSON) and goes to the file as it is, or base64-encoded into the
  // .gltf text. The nodes are streamed as text beside the model.
  // CheckSceneForWriting guarantees a triangle, so a node, a root and data.
  if (model.buffers.size() != 1 || model.buffers[0].data.empty() ||
      model.scenes.size() != 1 || !model.nodes.empty() || nodes.nodes == "[]" ||
      nodes.roots == "[]") {
    return Status::IoError(path + ": internal: no buffer, scene or node");
  }
  std::vector<unsigned char> bin;
  bin.swap(model.buffers[0].data);
  tinygltf::Node placeholder;
  placeholder.name = kNodesPlaceholder;
  model.nodes.push_back(placeholder);
  std::string scene_name;
  scene_name.swap(model.scenes[0].name);
  model.scenes[0].name = kScenePlaceholder;
  std::ostringstream serialized;
  tinygltf::TinyGLTF gltf;
  if (!gltf.WriteGltfSceneToStream(&model, serialized, /*prettyPrint=*/false,
                                   /*writeBinary=*/false)) {
    return Status::IoError(path + ": tinygltf could not serialize");
  }
  std::string text = serialized.str();
  if (!SpliceIntoText(nodes, scene_name, binary, bin, &text)) {
    return Status::IoError(path + ": could not place the glTF nodes");
  }
  std::string document;
  status =
      AssembleDocument(path, std::move(text), options, binary, bin, &document);
  if (!binary) bin.clear();  // it is in the document
  if (!status.ok()) return status;
  return WriteFileAtomically(
      path,
      [&](std::ostream& out) {
        out.write(document.data(),
                  static_cast<std::streamsize>(document.size()));
        out.write(reinterpret_cast<const char*>(bin.data()),
                  static_cast<std::streamsize>(bin.size()));
        return Status::Ok();
      },
      /*binary=*/true);
}

}  // namespace internal
}  // namespace plantkit
