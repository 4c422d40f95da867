// GLB / glTF reader (tinygltf): glTF Y up back to plantkit Z up, node
// transforms applied, triangle strips and fans expanded.
#include <sys/stat.h>
#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <cstring>
#include <fstream>
#include <sstream>

#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/data_formats/json_depth.h"
#include "plantkit/data_formats/output_path.h"
#include "scene_io_internal.h"

namespace plantkit {
namespace internal {
namespace {

// glTF Y up -> plantkit Z up: (X, Y, Z) -> (X, -Z, Y), the inverse of the
// writer's map.
Eigen::Vector3f FromGltfFrame(const Eigen::Vector3d& p) {
  return Eigen::Vector3f(static_cast<float>(p.x()), static_cast<float>(-p.z()),
                         static_cast<float>(p.y()));
}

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
    visited_.assign(model_.nodes.size(), false);
    for (int root : roots) {
      Status status = VisitTree(root, scene);
      if (!status.ok()) return status;
    }
    return Status::Ok();
  }

 private:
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

  static Eigen::Matrix4d LocalTransform(const tinygltf::Node& node) {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    if (node.matrix.size() == 16) {
      for (int k = 0; k < 16; ++k) m(k % 4, k / 4) = node.matrix[k];
      return m;
    }
    Eigen::Affine3d t = Eigen::Affine3d::Identity();
    if (node.translation.size() == 3) {
      t.translate(Eigen::Vector3d(node.translation[0], node.translation[1],
                                  node.translation[2]));
    }
    if (node.rotation.size() == 4) {
      Eigen::Quaterniond q(node.rotation[3], node.rotation[0], node.rotation[1],
                           node.rotation[2]);
      if (q.norm() > 0) t.rotate(q.normalized());
    }
    if (node.scale.size() == 3) {
      t.scale(Eigen::Vector3d(node.scale[0], node.scale[1], node.scale[2]));
    }
    return t.matrix();
  }

  // Depth-first, pre-order, with an explicit stack: a hostile file may chain
  // millions of nodes through "children".
  Status VisitTree(int root, Scene* scene) {
    struct Pending {
      int index;
      Eigen::Matrix4d parent;
    };
    std::vector<Pending> stack;
    stack.push_back({root, Eigen::Matrix4d::Identity()});
    while (!stack.empty()) {
      const Pending top = stack.back();
      stack.pop_back();
      Eigen::Matrix4d world;
      Status status = VisitNode(top.index, top.parent, scene, &world);
      if (!status.ok()) return status;
      const std::vector<int>& children = model_.nodes[top.index].children;
      for (auto it = children.rbegin(); it != children.rend(); ++it) {
        stack.push_back({*it, world});
      }
    }
    return Status::Ok();
  }

  // One node (not its children); *world receives its world transform.
  Status VisitNode(int index,
                   const Eigen::Matrix4d& parent,
                   Scene* scene,
                   Eigen::Matrix4d* world_out) {
    if (index < 0 || index >= static_cast<int>(model_.nodes.size())) {
      return Invalid("node " + std::to_string(index) + " does not exist");
    }
    if (visited_[index]) {
      return Invalid("node " + std::to_string(index) +
                     " is reached twice (the node hierarchy is not a tree)");
    }
    visited_[index] = true;
    const tinygltf::Node& node = model_.nodes[index];
    const Eigen::Matrix4d world = parent * LocalTransform(node);
    *world_out = world;

    SceneNode base;
    base.name = node.name;
    if (node.extras.IsObject()) {
      for (const std::string& key : node.extras.Keys()) {
        const tinygltf::Value& v = node.extras.Get(key);
        if (v.IsString()) {
          base.string_metadata[key] = v.Get<std::string>();
        } else if (v.IsNumber()) {
          base.number_metadata[key] = v.GetNumberAsDouble();
        }
      }
    }
    if (node.mesh >= 0) {
      if (node.mesh >= static_cast<int>(model_.meshes.size())) {
        return Invalid("node " + std::to_string(index) + ": mesh " +
                       std::to_string(node.mesh) + " does not exist");
      }
      const tinygltf::Mesh& mesh = model_.meshes[node.mesh];
      if (base.name.empty()) base.name = mesh.name;
      if (base.name.empty()) base.name = "node_" + std::to_string(index);
      int added = 0;
      for (size_t p = 0; p < mesh.primitives.size(); ++p) {
        SceneNode out = base;
        bool is_triangles = false;
        Status status =
            ReadPrimitive(mesh.primitives[p], world, &out, &is_triangles);
        if (!status.ok()) {
          return Invalid("mesh " + std::to_string(node.mesh) + " primitive " +
                         std::to_string(p) + ": " + status.message());
        }
        if (!is_triangles) continue;  // points and lines are not surfaces
        if (mesh.primitives.size() > 1) out.name += "_" + std::to_string(p);
        scene->nodes.push_back(std::move(out));
        ++added;
      }
      (void)added;
    } else if (node.children.empty()) {
      // A leaf without geometry (what the writer makes of an empty SceneNode).
      scene->nodes.push_back(std::move(base));
    }
    return Status::Ok();
  }

  // Reads `count` elements of `components` floats each; float or normalized
  // unsigned byte/short components. Message has no path prefix.
  Status ReadFloats(int accessor_index,
                    int components,
                    std::vector<float>* out,
                    size_t* count) const {
    const tinygltf::Accessor* accessor;
    const unsigned char* data;
    size_t stride;
    Status status = Locate(accessor_index, &accessor, &data, &stride);
    if (!status.ok()) return status;
    const int type_components =
        tinygltf::GetNumComponentsInType(static_cast<uint32_t>(accessor->type));
    if (type_components != components) {
      return Status::InvalidInput("accessor " + std::to_string(accessor_index) +
                                  " has " + std::to_string(type_components) +
                                  " components, expected " +
                                  std::to_string(components));
    }
    *count = accessor->count;
    out->resize(accessor->count * components);
    const int ct = accessor->componentType;
    for (size_t i = 0; i < accessor->count; ++i) {
      const unsigned char* e = data + i * stride;
      for (int c = 0; c < components; ++c) {
        float v;
        if (ct == TINYGLTF_COMPONENT_TYPE_FLOAT) {
          std::memcpy(&v, e + 4 * c, 4);
        } else if (ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) {
          v = e[c] / 255.0f;
        } else if (ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
          std::uint16_t s;
          std::memcpy(&s, e + 2 * c, 2);
          v = s / 65535.0f;
        } else {
          return Status::InvalidInput(
              "accessor " + std::to_string(accessor_index) +
              ": unsupported component type " + std::to_string(ct));
        }
        (*out)[i * components + c] = v;
      }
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
    out->resize(accessor->count);
    for (size_t i = 0; i < accessor->count; ++i) {
      const unsigned char* e = data + i * stride;
      switch (accessor->componentType) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
          (*out)[i] = e[0];
          break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
          std::uint16_t s;
          std::memcpy(&s, e, 2);
          (*out)[i] = s;
          break;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
          std::memcpy(&(*out)[i], e, 4);
          break;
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
                       const Eigen::Matrix4d& world,
                       SceneNode* out,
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
    out->material = primitive.material < 0 ? -1 : primitive.material;
    const auto position = primitive.attributes.find("POSITION");
    if (position == primitive.attributes.end()) {
      return Status::InvalidInput("no POSITION attribute");
    }
    std::vector<float> values;
    size_t n = 0;
    Status status = ReadFloats(position->second, 3, &values, &n);
    if (!status.ok()) return status;
    TriangleMesh& mesh = out->mesh;
    const Eigen::Matrix3d linear = world.topLeftCorner<3, 3>();
    const Eigen::Vector3d translation = world.topRightCorner<3, 1>();
    mesh.positions.resize(n);
    for (size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d p(values[3 * i], values[3 * i + 1],
                              values[3 * i + 2]);
      mesh.positions[i] = FromGltfFrame(linear * p + translation);
    }
    const auto normal = primitive.attributes.find("NORMAL");
    if (normal != primitive.attributes.end()) {
      size_t count = 0;
      status = ReadFloats(normal->second, 3, &values, &count);
      if (!status.ok()) return status;
      if (count != n)
        return Status::InvalidInput("NORMAL count differs from POSITION");
      const Eigen::Matrix3d normal_matrix = linear.inverse().transpose();
      mesh.normals.resize(n);
      for (size_t i = 0; i < n; ++i) {
        const Eigen::Vector3d v(values[3 * i], values[3 * i + 1],
                                values[3 * i + 2]);
        mesh.normals[i] = UnitNormal(FromGltfFrame(normal_matrix * v));
      }
    }
    const auto uv = primitive.attributes.find("TEXCOORD_0");
    if (uv != primitive.attributes.end()) {
      size_t count = 0;
      status = ReadFloats(uv->second, 2, &values, &count);
      if (!status.ok()) return status;
      if (count != n) {
        return Status::InvalidInput("TEXCOORD_0 count differs from POSITION");
      }
      mesh.uvs.resize(n);
      for (size_t i = 0; i < n; ++i) {
        mesh.uvs[i] = Eigen::Vector2f(values[2 * i], 1.0f - values[2 * i + 1]);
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
    for (std::uint32_t i : indices) {
      if (i >= n) {
        return Status::InvalidInput("index " + std::to_string(i) +
                                    " out of range (" + std::to_string(n) +
                                    " vertices)");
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
  return ModelConverter(model, path).Convert(scene);
}

}  // namespace internal
}  // namespace plantkit
