// GLB / glTF reader (tinygltf): glTF Y up back to plantkit Z up, node
// transforms applied, triangle strips and fans expanded.
#include <sys/stat.h>
#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/data_formats/json_depth.h"
#include "plantkit/data_formats/output_path.h"
#include "scene_io_internal.h"

namespace plantkit {
namespace internal {
namespace {

// tinygltf's message as one printable line: no "[json.exception...]" prefix
// (JsonErrorText), no raw bytes of the file echoed, at most 200 characters.
std::string OneLine(std::string text) {
  for (size_t at = text.find("[json.exception."); at != std::string::npos;
       at = text.find("[json.exception.", at)) {
    const size_t close = text.find("] ", at);
    if (close == std::string::npos) break;
    text.erase(at, close + 2 - at);
  }
  for (char& c : text) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (c == '\n' || c == '\r' || c == '\t') {
      c = ' ';
    } else if (u < 0x20 || u >= 0x7f) {
      c = '?';
    }
  }
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return JsonErrorText(text.c_str());
}

class ModelConverter {
 public:
  ModelConverter(const tinygltf::Model& model, const std::string& path)
      : model_(model), path_(path) {}

  Status Convert(Scene* scene) {
    for (const tinygltf::Material& m : model_.materials) {
      Material material;
      material.name = m.name;
      const std::vector<double>& c = m.pbrMetallicRoughness.baseColorFactor;
      if (c.size() == 4) {
        material.base_color = Eigen::Vector4f(c[0], c[1], c[2], c[3]);
      }
      material.roughness =
          static_cast<float>(m.pbrMetallicRoughness.roughnessFactor);
      material.metallic =
          static_cast<float>(m.pbrMetallicRoughness.metallicFactor);
      scene->materials.push_back(material);
    }
    AddStringExtras(model_.asset.extras, &scene->metadata);

    std::vector<int> roots;
    const int scene_index = model_.defaultScene >= 0
                                ? model_.defaultScene
                                : (model_.scenes.empty() ? -1 : 0);
    if (scene_index >= 0) {
      if (scene_index >= static_cast<int>(model_.scenes.size())) {
        return Invalid("default scene " + std::to_string(scene_index) +
                       " does not exist");
      }
      const tinygltf::Scene& s = model_.scenes[scene_index];
      AddStringExtras(s.extras, &scene->metadata);
      roots = s.nodes;
    } else {
      // No scene: every node that is nobody's child.
      std::vector<bool> is_child(model_.nodes.size(), false);
      for (const tinygltf::Node& n : model_.nodes) {
        for (int c : n.children) {
          if (c >= 0 && c < static_cast<int>(is_child.size()))
            is_child[c] = true;
        }
      }
      for (size_t i = 0; i < model_.nodes.size(); ++i) {
        if (!is_child[i]) roots.push_back(static_cast<int>(i));
      }
    }
    return AddNodes(roots, scene);
  }

 private:
  // Preorder walk with an explicit stack (input depth must not become call
  // depth): a parent is added before its children, as Scene requires.
  Status AddNodes(const std::vector<int>& roots, Scene* scene) {
    visited_.assign(model_.nodes.size(), false);
    std::vector<std::pair<int, int>> stack;  // (glTF node, scene parent)
    for (auto it = roots.rbegin(); it != roots.rend(); ++it) {
      stack.emplace_back(*it, -1);
    }
    while (!stack.empty()) {
      const auto [index, parent] = stack.back();
      stack.pop_back();
      int added = -1;
      Status status = AddNode(index, parent, scene, &added);
      if (!status.ok()) return status;
      const std::vector<int>& children = model_.nodes[index].children;
      for (auto it = children.rbegin(); it != children.rend(); ++it) {
        stack.emplace_back(*it, added);
      }
    }
    return Status::Ok();
  }

  Status Invalid(const std::string& message) const {
    return Status::InvalidInput(path_ + ": " + message);
  }

  static void AddStringExtras(const tinygltf::Value& extras,
                              std::map<std::string, std::string>* out) {
    if (!extras.IsObject()) return;
    for (const std::string& key : extras.Keys()) {
      const tinygltf::Value& v = extras.Get(key);
      if (v.IsString()) {
        (*out)[key] = v.Get<std::string>();
      } else if (v.IsNumber()) {
        std::ostringstream s;
        s.imbue(std::locale::classic());
        s.precision(17);
        s << v.GetNumberAsDouble();
        (*out)[key] = s.str();
      }
    }
  }

  // glTF Y up -> plantkit Z up for a node's TRS: the inverse conjugation of
  // the writer's (exact: a signed permutation).
  static Transform FromGltfTrs(const Eigen::Vector3d& t,
                               const Eigen::Quaterniond& q,
                               const Eigen::Vector3d& s) {
    Transform out;
    out.translation = Eigen::Vector3d(t.x(), -t.z(), t.y());
    out.rotation = Eigen::Quaterniond(q.w(), q.x(), -q.z(), q.y());
    out.scale = Eigen::Vector3d(s.x(), s.z(), s.y());
    return out;
  }

  Status LocalTransform(const tinygltf::Node& node, Transform* out) const {
    Eigen::Vector3d t = Eigen::Vector3d::Zero();
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    Eigen::Vector3d s = Eigen::Vector3d::Ones();
    if (node.matrix.size() == 16) {
      Eigen::Matrix4d m;
      for (int k = 0; k < 16; ++k) m(k % 4, k / 4) = node.matrix[k];
      if (!m.allFinite()) return Status::InvalidInput("matrix is not finite");
      t = m.topRightCorner<3, 1>();
      Eigen::Matrix3d linear = m.topLeftCorner<3, 3>();
      for (int c = 0; c < 3; ++c) s[c] = linear.col(c).norm();
      if (s.minCoeff() <= 0.0) {
        return Status::InvalidInput("matrix has a zero scale");
      }
      Eigen::Matrix3d r = linear * s.cwiseInverse().asDiagonal();
      if (r.determinant() < 0.0) {
        s.x() = -s.x();
        r.col(0) = -r.col(0);
      }
      if (!(r.transpose() * r).isIdentity(1e-4) ||
          m.row(3) != Eigen::RowVector4d(0, 0, 0, 1)) {
        return Status::InvalidInput(
            "matrix is not a translation, rotation and scale (as glTF "
            "requires)");
      }
      q = Eigen::Quaterniond(r).normalized();
    } else {
      if (node.translation.size() == 3) {
        t = Eigen::Vector3d(node.translation[0], node.translation[1],
                            node.translation[2]);
      }
      if (node.rotation.size() == 4) {
        q = Eigen::Quaterniond(node.rotation[3], node.rotation[0],
                               node.rotation[1], node.rotation[2]);
        if (!(q.norm() > 0.0)) {
          return Status::InvalidInput("rotation is not a unit quaternion");
        }
        q.normalize();
      }
      if (node.scale.size() == 3) {
        s = Eigen::Vector3d(node.scale[0], node.scale[1], node.scale[2]);
      }
    }
    if (!t.allFinite() || !q.coeffs().allFinite() || !s.allFinite() ||
        s.cwiseAbs().minCoeff() == 0.0) {
      return Status::InvalidInput("transform is not finite or has zero scale");
    }
    *out = FromGltfTrs(t, q, s);
    return Status::Ok();
  }

  static void ReadExtras(const tinygltf::Value& extras, SceneNode* node) {
    if (!extras.IsObject()) return;
    for (const std::string& key : extras.Keys()) {
      const tinygltf::Value& v = extras.Get(key);
      if (v.IsString()) {
        node->string_metadata[key] = v.Get<std::string>();
      } else if (v.IsNumber()) {
        node->number_metadata[key] = v.GetNumberAsDouble();
      }
    }
    // The typed tag; an unknown organ name stays a user-defined organ.
    const auto organ = node->string_metadata.find("organ");
    if (organ != node->string_metadata.end()) {
      if (FromString(organ->second, &node->organ) &&
          node->organ != OrganType::kOther) {
        node->string_metadata.erase(organ);
      } else {
        node->organ = OrganType::kOther;
      }
    }
  }

  // The scene mesh of triangle primitive `p` of glTF mesh `m` (-1 when the
  // primitive is points or lines), read on first use only.
  Status MeshFor(int m, int p, Scene* scene, int* out) {
    const auto found = mesh_of_primitive_.find({m, p});
    if (found != mesh_of_primitive_.end()) {
      *out = found->second;
      return Status::Ok();
    }
    const tinygltf::Mesh& mesh = model_.meshes[m];
    SceneMesh scene_mesh;
    scene_mesh.name = mesh.name;
    if (mesh.primitives.size() > 1) scene_mesh.name += "_" + std::to_string(p);
    bool is_triangles = false;
    Status status = ReadPrimitive(mesh.primitives[p], &scene_mesh.geometry,
                                  &scene_mesh.material, &is_triangles);
    if (!status.ok()) {
      return Invalid("mesh " + std::to_string(m) + " primitive " +
                     std::to_string(p) + ": " + status.message());
    }
    *out = -1;
    if (is_triangles) {
      scene->meshes.push_back(std::move(scene_mesh));
      *out = static_cast<int>(scene->meshes.size()) - 1;
    }
    mesh_of_primitive_[{m, p}] = *out;
    return Status::Ok();
  }

  Status AddNode(int index, int parent, Scene* scene, int* added) {
    if (index < 0 || index >= static_cast<int>(model_.nodes.size())) {
      return Invalid("node " + std::to_string(index) + " does not exist");
    }
    if (visited_[index]) {
      return Invalid("node " + std::to_string(index) +
                     " is reached twice (the node hierarchy is not a tree)");
    }
    visited_[index] = true;
    const tinygltf::Node& node = model_.nodes[index];
    const std::string where = "node " + std::to_string(index);
    SceneNode out;
    out.name = node.name;
    out.parent = parent;
    Status status = LocalTransform(node, &out.transform);
    if (!status.ok()) return Invalid(where + ": " + status.message());
    ReadExtras(node.extras, &out);
    std::vector<int> meshes;  // the scene meshes of the node's primitives
    if (node.mesh >= 0) {
      if (node.mesh >= static_cast<int>(model_.meshes.size())) {
        return Invalid(where + ": mesh " + std::to_string(node.mesh) +
                       " does not exist");
      }
      const tinygltf::Mesh& mesh = model_.meshes[node.mesh];
      if (out.name.empty()) out.name = mesh.name;
      for (size_t p = 0; p < mesh.primitives.size(); ++p) {
        int m = -1;
        status = MeshFor(node.mesh, static_cast<int>(p), scene, &m);
        if (!status.ok()) return status;
        if (m >= 0) meshes.push_back(m);
      }
    }
    if (out.name.empty()) out.name = "node_" + std::to_string(index);
    std::vector<Transform> instances;
    status = ReadInstances(node, &instances);
    if (!status.ok()) return Invalid(where + ": " + status.message());
    if (!meshes.empty() && instances.empty()) out.mesh = meshes[0];
    const std::string name = out.name;
    const OrganType organ = out.organ;
    *added = static_cast<int>(scene->nodes.size());
    scene->nodes.push_back(std::move(out));
    for (size_t p = 1; instances.empty() && p < meshes.size(); ++p) {
      SceneNode extra;
      extra.name = name + "_" + std::to_string(p);
      extra.parent = *added;
      extra.mesh = meshes[p];
      scene->nodes.push_back(std::move(extra));
    }
    // EXT_mesh_gpu_instancing: one child per instance (and per primitive),
    // each the organ the group stands for, with the group's extras; the
    // group node itself is then no organ, so every organ counts once.
    if (!instances.empty()) scene->nodes[*added].organ = OrganType::kNone;
    for (size_t i = 0; i < instances.size(); ++i) {
      for (size_t p = 0; p < meshes.size(); ++p) {
        SceneNode instance;
        instance.name = name + "_" + std::to_string(i);
        instance.parent = *added;
        instance.transform = instances[i];
        instance.mesh = meshes[p];
        if (p == 0) {
          instance.organ = organ;
          instance.string_metadata = scene->nodes[*added].string_metadata;
          instance.number_metadata = scene->nodes[*added].number_metadata;
          instance.number_metadata.erase("instances");
          instance.number_metadata.erase("part_of_instances");
        }
        scene->nodes.push_back(std::move(instance));
      }
    }
    return Status::Ok();
  }

  // The instance transforms of an EXT_mesh_gpu_instancing node (empty when
  // the node has none). Message has no path prefix.
  Status ReadInstances(const tinygltf::Node& node,
                       std::vector<Transform>* out) const {
    const auto ext = node.extensions.find("EXT_mesh_gpu_instancing");
    if (ext == node.extensions.end()) return Status::Ok();
    const tinygltf::Value& attributes = ext->second.Get("attributes");
    if (!attributes.IsObject()) {
      return Status::InvalidInput("EXT_mesh_gpu_instancing has no attributes");
    }
    std::vector<std::array<float, 4>> t, r, s;
    size_t count = 0;
    bool have_count = false;
    const auto read = [&](const char* name, int components,
                          std::vector<std::array<float, 4>>* values) -> Status {
      const tinygltf::Value& a = attributes.Get(name);
      if (!a.IsNumber()) return Status::Ok();
      Status status = ReadFloats(
          a.GetNumberAsInt(), components, values, [](const float* v) {
            return std::array<float, 4>{v[0], v[1], v[2], v[3]};
          });
      if (!status.ok()) return status;
      const size_t n = values->size();
      if (have_count && n != count) {
        return Status::InvalidInput(std::string("EXT_mesh_gpu_instancing ") +
                                    name +
                                    " count differs from the other attributes");
      }
      count = n;
      have_count = true;
      return Status::Ok();
    };
    Status status = read("TRANSLATION", 3, &t);
    if (status.ok()) status = read("ROTATION", 4, &r);
    if (status.ok()) status = read("SCALE", 3, &s);
    if (!status.ok()) return status;
    out->resize(count);
    for (size_t i = 0; i < count; ++i) {
      Eigen::Vector3d tv = Eigen::Vector3d::Zero();
      Eigen::Quaterniond qv = Eigen::Quaterniond::Identity();
      Eigen::Vector3d sv = Eigen::Vector3d::Ones();
      if (!t.empty()) tv = Eigen::Vector3d(t[i][0], t[i][1], t[i][2]);
      if (!r.empty())
        qv = Eigen::Quaterniond(r[i][3], r[i][0], r[i][1], r[i][2]);
      if (!s.empty()) sv = Eigen::Vector3d(s[i][0], s[i][1], s[i][2]);
      if (!tv.allFinite() || !qv.coeffs().allFinite() || !(qv.norm() > 0.0) ||
          !sv.allFinite() || sv.cwiseAbs().minCoeff() == 0.0) {
        return Status::InvalidInput("instance " + std::to_string(i) +
                                    ": transform is not finite, not a "
                                    "rotation or has zero scale");
      }
      (*out)[i] = FromGltfTrs(tv, qv.normalized(), sv);
    }
    return Status::Ok();
  }

  // Reads the elements of `components` floats each (float, or normalized
  // unsigned byte/short components) into *out, each through convert(const
  // float*) straight into its slot: no temporary array (a mesh's attributes
  // were a tenth of the read time in copies and zero-fills). Message has no
  // path prefix.
  template <typename T, typename Convert>
  Status ReadFloats(int accessor_index,
                    int components,
                    std::vector<T>* out,
                    Convert convert) const {
    const tinygltf::Accessor* accessor;
    const unsigned char* data;
    size_t stride;
    Status status = Locate(accessor_index, &accessor, &data, &stride);
    if (!status.ok()) return status;
    const int type_components =
        tinygltf::GetNumComponentsInType(static_cast<uint32_t>(accessor->type));
    if (type_components != components || components > 4) {
      return Status::InvalidInput("accessor " + std::to_string(accessor_index) +
                                  " has " + std::to_string(type_components) +
                                  " components, expected " +
                                  std::to_string(components));
    }
    const int ct = accessor->componentType;
    if (accessor->count > 0 && ct != TINYGLTF_COMPONENT_TYPE_FLOAT &&
        ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
      return Status::InvalidInput("accessor " + std::to_string(accessor_index) +
                                  ": unsupported component type " +
                                  std::to_string(ct));
    }
    // resize does not zero Eigen vectors (their default constructor leaves
    // them uninitialised), and the component type is resolved once.
    out->resize(accessor->count);
    T* slot = out->data();
    const size_t count = accessor->count;
    const auto fill = [&](auto load) {
      float v[4] = {0.0f, 0.0f, 0.0f, 0.0f};
      for (size_t i = 0; i < count; ++i) {
        load(data + i * stride, v);
        slot[i] = convert(v);
      }
    };
    if (ct == TINYGLTF_COMPONENT_TYPE_FLOAT) {
      const size_t bytes = 4 * static_cast<size_t>(components);
      fill([bytes](const unsigned char* e, float* v) {
        std::memcpy(v, e, bytes);
      });
    } else if (ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) {
      fill([components](const unsigned char* e, float* v) {
        for (int c = 0; c < components; ++c) v[c] = e[c] / 255.0f;
      });
    } else {
      fill([components](const unsigned char* e, float* v) {
        for (int c = 0; c < components; ++c) {
          std::uint16_t s;
          std::memcpy(&s, e + 2 * c, 2);
          v[c] = s / 65535.0f;
        }
      });
    }
    return Status::Ok();
  }

  Status ReadIndices(int accessor_index,
                     std::vector<std::uint32_t>* out) const {
    const tinygltf::Accessor* accessor;
    const unsigned char* data;
    size_t stride;
    Status status = Locate(accessor_index, &accessor, &data, &stride);
    if (!status.ok()) return status;
    if (accessor->type != TINYGLTF_TYPE_SCALAR) {
      return Status::InvalidInput("index accessor " +
                                  std::to_string(accessor_index) +
                                  " is not SCALAR");
    }
    out->clear();
    // Tightly packed aligned indices (what writers emit): one converting copy
    // each, which vectorizes and does not zero-fill first.
    const int ct = accessor->componentType;
    const auto aligned = [&](size_t size) {
      return stride == size &&
             reinterpret_cast<std::uintptr_t>(data) % size == 0;
    };
    if (ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT && aligned(4)) {
      const auto* first = reinterpret_cast<const std::uint32_t*>(data);
      out->assign(first, first + accessor->count);
      return Status::Ok();
    }
    if (ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT && aligned(2)) {
      const auto* first = reinterpret_cast<const std::uint16_t*>(data);
      out->assign(first, first + accessor->count);
      return Status::Ok();
    }
    if (ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && stride == 1) {
      out->assign(data, data + accessor->count);
      return Status::Ok();
    }
    out->reserve(accessor->count);
    for (size_t i = 0; i < accessor->count; ++i) {
      const unsigned char* e = data + i * stride;
      switch (accessor->componentType) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
          out->push_back(e[0]);
          break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
          std::uint16_t s;
          std::memcpy(&s, e, 2);
          out->push_back(s);
          break;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
          std::uint32_t u;
          std::memcpy(&u, e, 4);
          out->push_back(u);
          break;
        }
        default:
          return Status::InvalidInput(
              "index accessor " + std::to_string(accessor_index) +
              ": component type " + std::to_string(accessor->componentType) +
              " is not unsigned");
      }
    }
    return Status::Ok();
  }

  // Bounds-checked start and stride of an accessor's elements.
  Status Locate(int index,
                const tinygltf::Accessor** accessor_out,
                const unsigned char** data,
                size_t* stride) const {
    const std::string what = "accessor " + std::to_string(index);
    if (index < 0 || index >= static_cast<int>(model_.accessors.size())) {
      return Status::InvalidInput(what + " does not exist");
    }
    const tinygltf::Accessor& accessor = model_.accessors[index];
    *accessor_out = &accessor;
    if (accessor.sparse.isSparse) {
      return Status::InvalidInput(what +
                                  ": sparse accessors are not supported");
    }
    const int component_size =
        tinygltf::GetComponentSizeInBytes(accessor.componentType);
    const int components =
        tinygltf::GetNumComponentsInType(static_cast<uint32_t>(accessor.type));
    if (component_size <= 0 || components <= 0) {
      return Status::InvalidInput(what + ": bad component type or type");
    }
    const size_t element_size = size_t(component_size) * components;
    if (accessor.bufferView < 0 ||
        accessor.bufferView >= static_cast<int>(model_.bufferViews.size())) {
      return Status::InvalidInput(what + ": no buffer view");
    }
    const tinygltf::BufferView& view = model_.bufferViews[accessor.bufferView];
    if (view.buffer < 0 ||
        view.buffer >= static_cast<int>(model_.buffers.size())) {
      return Status::InvalidInput(what + ": buffer view points to no buffer");
    }
    const std::vector<unsigned char>& buffer = model_.buffers[view.buffer].data;
    *stride = view.byteStride > 0 ? view.byteStride : element_size;
    if (*stride < element_size) {
      return Status::InvalidInput(what +
                                  ": byteStride smaller than an element");
    }
    if (view.byteOffset > buffer.size() ||
        view.byteLength > buffer.size() - view.byteOffset) {
      return Status::InvalidInput(what + ": buffer view exceeds its buffer");
    }
    if (accessor.count > 0) {
      const size_t last = accessor.count - 1;
      if (last > (view.byteLength / *stride) + 1 ||
          accessor.byteOffset > view.byteLength ||
          last * *stride + element_size >
              view.byteLength - accessor.byteOffset) {
        return Status::InvalidInput(what + ": elements exceed the buffer view");
      }
    }
    *data = buffer.data() + view.byteOffset + accessor.byteOffset;
    return Status::Ok();
  }

  Status ReadPrimitive(const tinygltf::Primitive& primitive,
                       TriangleMesh* out,
                       int* material,
                       bool* is_triangles) const {
    const int mode =
        primitive.mode < 0 ? TINYGLTF_MODE_TRIANGLES : primitive.mode;
    *is_triangles = mode == TINYGLTF_MODE_TRIANGLES ||
                    mode == TINYGLTF_MODE_TRIANGLE_STRIP ||
                    mode == TINYGLTF_MODE_TRIANGLE_FAN;
    if (!*is_triangles) return Status::Ok();
    if (primitive.material >= static_cast<int>(model_.materials.size())) {
      return Status::InvalidInput(
          "material " + std::to_string(primitive.material) + " does not exist");
    }
    *material = primitive.material < 0 ? -1 : primitive.material;
    const auto position = primitive.attributes.find("POSITION");
    if (position == primitive.attributes.end()) {
      return Status::InvalidInput("no POSITION attribute");
    }
    TriangleMesh& mesh = *out;
    // glTF is Y up; plantkit is Z up.
    Status status = ReadFloats(
        position->second, 3, &mesh.positions,
        [](const float* v) { return Eigen::Vector3f(v[0], -v[2], v[1]); });
    if (!status.ok()) return status;
    const size_t n = mesh.positions.size();
    const auto normal = primitive.attributes.find("NORMAL");
    if (normal != primitive.attributes.end()) {
      status = ReadFloats(normal->second, 3, &mesh.normals, [](const float* v) {
        return UnitNormal(Eigen::Vector3f(v[0], -v[2], v[1]));
      });
      if (!status.ok()) return status;
      if (mesh.normals.size() != n)
        return Status::InvalidInput("NORMAL count differs from POSITION");
    }
    const auto uv = primitive.attributes.find("TEXCOORD_0");
    if (uv != primitive.attributes.end()) {
      status = ReadFloats(uv->second, 2, &mesh.uvs, [](const float* v) {
        return Eigen::Vector2f(v[0], 1.0f - v[1]);
      });
      if (!status.ok()) return status;
      if (mesh.uvs.size() != n) {
        return Status::InvalidInput("TEXCOORD_0 count differs from POSITION");
      }
    }
    std::vector<std::uint32_t> indices;
    if (primitive.indices >= 0) {
      status = ReadIndices(primitive.indices, &indices);
      if (!status.ok()) return status;
    } else {
      indices.resize(n);
      for (size_t i = 0; i < n; ++i) indices[i] = static_cast<std::uint32_t>(i);
    }
    // The largest index first (a loop without an exit vectorizes), the
    // offending one only when it is out of range.
    std::uint32_t largest = 0;
    for (std::uint32_t i : indices) largest = std::max(largest, i);
    if (!indices.empty() && largest >= n) {
      for (std::uint32_t i : indices) {
        if (i >= n) {
          return Status::InvalidInput("index " + std::to_string(i) +
                                      " out of range (" + std::to_string(n) +
                                      " vertices)");
        }
      }
    }
    if (mode == TINYGLTF_MODE_TRIANGLES) {
      indices.resize(indices.size() / 3 * 3);
      mesh.indices = std::move(indices);
    } else {
      for (size_t k = 2; k < indices.size(); ++k) {
        if (mode == TINYGLTF_MODE_TRIANGLE_FAN) {
          mesh.indices.insert(mesh.indices.end(),
                              {indices[0], indices[k - 1], indices[k]});
        } else if (k % 2 == 0) {
          mesh.indices.insert(mesh.indices.end(),
                              {indices[k - 2], indices[k - 1], indices[k]});
        } else {
          mesh.indices.insert(mesh.indices.end(),
                              {indices[k - 1], indices[k - 2], indices[k]});
        }
      }
    }
    return Status::Ok();
  }

  const tinygltf::Model& model_;
  const std::string& path_;
  std::vector<bool> visited_;
  std::map<std::pair<int, int>, int> mesh_of_primitive_;
};

}  // namespace

namespace {

// tinygltf reads buffer and image URIs through this: the same input policy as
// every reader (a URI naming a FIFO, device or directory is refused instead of
// blocking or reading forever).
bool ReadWholeFileChecked(std::vector<unsigned char>* out,
                          std::string* err,
                          const std::string& filepath,
                          void*) {
  std::string bytes;
  Status s = ReadFileToString(filepath, &bytes);
  if (!s.ok()) {
    if (err) *err += s.message() + "\n";
    return false;
  }
  out->assign(bytes.begin(), bytes.end());
  return true;
}

// tinygltf's own FileExists opens the file, which blocks on a FIFO: stat it.
bool FileExistsWithoutOpening(const std::string& path, void*) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

// The JSON part of a .gltf text or a GLB container (chunk 0), for the depth
// check; empty when the container is malformed (tinygltf then says why).
std::pair<const char*, size_t> GltfJsonPart(const std::string& bytes,
                                            bool binary) {
  if (!binary) return {bytes.data(), bytes.size()};
  if (bytes.size() < 20) return {nullptr, 0};
  uint32_t length = 0;
  std::memcpy(&length, bytes.data() + 12, 4);
  if (length > bytes.size() - 20) return {nullptr, 0};
  return {bytes.data() + 20, length};
}

}  // namespace

Status ReadGltf(const std::string& path, Scene* scene) {
  std::string bytes;
  Status read = ReadFileToString(path, &bytes);
  if (!read.ok()) return read;
  const bool binary = FileExtension(path) == "glb";
  // tinygltf converts "extras" recursively: bound the nesting first.
  const auto json_part = GltfJsonPart(bytes, binary);
  Status depth = CheckJsonDepth(json_part.first, json_part.second, path);
  if (!depth.ok()) return depth;
  tinygltf::TinyGLTF loader;
  tinygltf::FsCallbacks fs;
  fs.FileExists = &FileExistsWithoutOpening;
  fs.ExpandFilePath = &tinygltf::ExpandFilePath;
  fs.ReadWholeFile = &ReadWholeFileChecked;
  fs.WriteWholeFile = &tinygltf::WriteWholeFile;
  fs.user_data = nullptr;
  loader.SetFsCallbacks(fs);
  tinygltf::Model model;
  std::string err;
  std::string warn;
  const size_t slash = path.find_last_of('/');
  const std::string base_dir =
      slash == std::string::npos ? "." : path.substr(0, slash);
  const bool ok =
      binary ? loader.LoadBinaryFromMemory(
                   &model, &err, &warn,
                   reinterpret_cast<const unsigned char*>(bytes.data()),
                   static_cast<unsigned int>(bytes.size()), base_dir)
             : loader.LoadASCIIFromString(
                   &model, &err, &warn, bytes.data(),
                   static_cast<unsigned int>(bytes.size()), base_dir);
  if (!ok) {
    return Status::InvalidInput(path + ": not a readable glTF file: " +
                                OneLine(err.empty() ? warn : err));
  }
  // tinygltf holds its own copy of the buffer: the file's bytes go before the
  // scene is built, so its meshes reuse their memory (peak memory one buffer
  // lower, and a process reading many files does not grow its heap past the
  // allocator's trim threshold and re-fault every page on each read).
  std::string().swap(bytes);
  return ModelConverter(model, path).Convert(scene);
}

}  // namespace internal
}  // namespace plantkit
