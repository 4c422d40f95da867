// GLB / glTF writer (tinygltf). See scene_io.h for the frame and UV
// conventions.
#include <tiny_gltf.h>

#include <cstring>
#include <limits>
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

tinygltf::Value MetadataToExtras(const SceneNode& node) {
  tinygltf::Value::Object object;
  for (const auto& [key, value] : node.string_metadata) {
    object[key] = tinygltf::Value(value);
  }
  for (const auto& [key, value] : node.number_metadata) {
    object[key] = tinygltf::Value(value);
  }
  if (object.empty()) return tinygltf::Value();
  return tinygltf::Value(std::move(object));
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

 private:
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
    for (const SceneNode& node : scene.nodes) {
      tinygltf::Node gltf_node;
      gltf_node.name = node.name;
      gltf_node.extras = MetadataToExtras(node);
      // A node without triangles keeps its name and metadata but no mesh (a
      // glTF mesh needs a non-empty primitive).
      if (!node.mesh.empty()) {
        tinygltf::Mesh mesh;
        mesh.name = node.name;
        mesh.primitives.push_back(
            builder.AddPrimitive(node.mesh, node.material));
        model.meshes.push_back(std::move(mesh));
        gltf_node.mesh = static_cast<int>(model.meshes.size()) - 1;
      }
      model.nodes.push_back(std::move(gltf_node));
      gltf_scene.nodes.push_back(static_cast<int>(model.nodes.size()) - 1);
    }
  } else {
    tinygltf::Mesh mesh;
    mesh.name = "plantkit_merged";
    for (int material = -1; material < static_cast<int>(scene.materials.size());
         ++material) {
      TriangleMesh merged;
      for (const SceneNode& node : scene.nodes) {
        if (node.material == material && !node.mesh.empty()) {
          merged.Append(node.mesh);
        }
      }
      if (merged.empty()) continue;
      mesh.primitives.push_back(builder.AddPrimitive(merged, material));
    }
    model.meshes.push_back(std::move(mesh));
    tinygltf::Node gltf_node;
    gltf_node.name = "plantkit_merged";
    gltf_node.mesh = 0;
    model.nodes.push_back(std::move(gltf_node));
    gltf_scene.nodes.push_back(0);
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
