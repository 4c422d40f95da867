#include "plantkit/data_formats/scene_io.h"

#include <charconv>
#include <cmath>
#include <cstdint>

#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/data_formats/coordinate_bounds.h"
#include "plantkit/data_formats/enum_names.h"
#include "scene_io_internal.h"

namespace plantkit {

namespace {
constexpr EnumName<GltfNodeLayout> kGltfNodeLayoutNames[] = {
    {GltfNodeLayout::kNodePerSceneNode, "node_per_scene_node"},
    {GltfNodeLayout::kMerged, "merged"}};
constexpr EnumName<ObjUpAxis> kObjUpAxisNames[] = {{ObjUpAxis::kY, "y"},
                                                   {ObjUpAxis::kZ, "z"}};
constexpr EnumName<PlyEncoding> kPlyEncodingNames[] = {
    {PlyEncoding::kBinaryLittleEndian, "binary_little_endian"},
    {PlyEncoding::kAscii, "ascii"}};
}  // namespace

const char* ToString(GltfNodeLayout layout) {
  return NameOf(kGltfNodeLayoutNames, layout);
}

bool FromString(const std::string& text, GltfNodeLayout* layout) {
  return ValueOf(kGltfNodeLayoutNames, text, layout);
}

const char* ToString(ObjUpAxis up) { return NameOf(kObjUpAxisNames, up, "y"); }

bool FromString(const std::string& text, ObjUpAxis* up) {
  return ValueOf(kObjUpAxisNames, text, up);
}

const char* ToString(PlyEncoding encoding) {
  return NameOf(kPlyEncodingNames, encoding);
}

bool FromString(const std::string& text, PlyEncoding* encoding) {
  return ValueOf(kPlyEncodingNames, text, encoding);
}

bool SceneWriteOptions::IsValid(std::string* error) const {
  if (generator.empty()) {
    if (error) *error = "generator: must not be empty";
    return false;
  }
  for (char c : generator) {
    if (static_cast<unsigned char>(c) < 0x20) {
      if (error) {
        *error = "generator: '" + generator +
                 "' contains a control character (must be one line)";
      }
      return false;
    }
  }
  return true;
}

Status WriteScene(const std::string& path,
                  const Scene& scene,
                  const SceneWriteOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) {
    return Status::InvalidInput(path + ": SceneWriteOptions." + error);
  }
  const std::string ext = FileExtension(path);
  if (ext != "glb" && ext != "gltf" && ext != "obj" && ext != "ply") {
    return Status::InvalidInput(path + ": unknown mesh format '" + ext +
                                "' (expected .glb, .gltf, .obj or .ply)");
  }
  Status status = internal::CheckSceneForWriting(path, scene);
  if (!status.ok()) return status;
  if (ext == "glb") return internal::WriteGltf(path, scene, options, true);
  if (ext == "gltf") return internal::WriteGltf(path, scene, options, false);
  if (ext == "obj") return internal::WriteObj(path, scene, options);
  return internal::WritePly(path, scene, options);
}

Status ReadScene(const std::string& path, Scene* scene) {
  const std::string ext = FileExtension(path);
  *scene = Scene();
  Status status;
  if (ext == "glb" || ext == "gltf") {
    status = internal::ReadGltf(path, scene);
  } else if (ext == "obj") {
    status = internal::ReadObj(path, scene);
  } else if (ext == "ply") {
    status = internal::ReadPly(path, scene);
  } else {
    return Status::InvalidInput(path + ": unknown mesh format '" + ext +
                                "' (expected .glb, .gltf, .obj or .ply)");
  }
  // NaN or absurd vertices are bad input in every format (kMaxAbsCoordinate).
  if (status.ok()) status = CheckSceneCoordinates(*scene, path);
  if (!status.ok()) *scene = Scene();
  return status;
}

namespace internal {

namespace {

Status CheckMesh(const std::string& where, const TriangleMesh& mesh) {
  const size_t n = mesh.positions.size();
  if (!mesh.normals.empty() && mesh.normals.size() != n) {
    return Status::InvalidInput(where + std::to_string(mesh.normals.size()) +
                                " normals for " + std::to_string(n) +
                                " vertices");
  }
  if (!mesh.uvs.empty() && mesh.uvs.size() != n) {
    return Status::InvalidInput(where + std::to_string(mesh.uvs.size()) +
                                " uvs for " + std::to_string(n) + " vertices");
  }
  if (mesh.indices.size() % 3 != 0) {
    return Status::InvalidInput(where + std::to_string(mesh.indices.size()) +
                                " indices is not a multiple of 3");
  }
  for (size_t i = 0; i < mesh.indices.size(); ++i) {
    if (mesh.indices[i] >= n) {
      return Status::InvalidInput(where + "index " + std::to_string(i) + " = " +
                                  std::to_string(mesh.indices[i]) +
                                  " out of range (" + std::to_string(n) +
                                  " vertices)");
    }
  }
  for (size_t i = 0; i < n; ++i) {
    if (!mesh.positions[i].allFinite()) {
      return Status::InvalidInput(where + "position " + std::to_string(i) +
                                  " is not finite");
    }
  }
  for (size_t i = 0; i < mesh.uvs.size(); ++i) {
    if (!mesh.uvs[i].allFinite()) {
      return Status::InvalidInput(where + "uv " + std::to_string(i) +
                                  " is not finite");
    }
  }
  return Status::Ok();
}

}  // namespace

Status CheckSceneForWriting(const std::string& path, const Scene& scene) {
  const int num_materials = static_cast<int>(scene.materials.size());
  for (int k = 0; k < num_materials; ++k) {
    const Material& m = scene.materials[k];
    const auto in_unit = [](float v) { return v >= 0.0f && v <= 1.0f; };
    if (!in_unit(m.base_color[0]) || !in_unit(m.base_color[1]) ||
        !in_unit(m.base_color[2]) || !in_unit(m.base_color[3]) ||
        !in_unit(m.roughness) || !in_unit(m.metallic)) {
      return Status::InvalidInput(
          path + ": material " + std::to_string(k) + " '" + m.name +
          "': base_color, roughness and metallic must be in [0, 1]");
    }
  }
  for (int k = 0; k < num_materials; ++k) {
    const Material& m = scene.materials[k];
    const int t = m.base_color_texture;
    if (t < -1 || t >= static_cast<int>(scene.textures.size()) ||
        !(m.alpha_cutoff >= 0.0f && m.alpha_cutoff <= 1.0f))
      return Status::InvalidInput(
          path + ": material " + std::to_string(k) + " '" + m.name +
          "': base_color_texture out of range or alpha_cutoff not in [0, 1]");
  }
  for (size_t k = 0; k < scene.textures.size(); ++k) {
    const SceneTexture& t = scene.textures[k];
    if (t.data.empty() ||
        (t.mime_type != "image/png" && t.mime_type != "image/jpeg"))
      return Status::InvalidInput(path + ": texture " + std::to_string(k) +
                                  " '" + t.name + "': no PNG or JPEG data");
  }
  const int num_meshes = static_cast<int>(scene.meshes.size());
  for (int k = 0; k < num_meshes; ++k) {
    const SceneMesh& mesh = scene.meshes[k];
    const std::string where =
        path + ": mesh " + std::to_string(k) + " '" + mesh.name + "': ";
    if (mesh.material < -1 || mesh.material >= num_materials) {
      return Status::InvalidInput(
          where + "material " + std::to_string(mesh.material) +
          " out of range (" + std::to_string(num_materials) + " materials)");
    }
    Status status = CheckMesh(where, mesh.geometry);
    if (!status.ok()) return status;
  }
  for (size_t k = 0; k < scene.nodes.size(); ++k) {
    const SceneNode& node = scene.nodes[k];
    const std::string where =
        path + ": node " + std::to_string(k) + " '" + node.name + "': ";
    if (node.mesh < -1 || node.mesh >= num_meshes) {
      return Status::InvalidInput(where + "mesh " + std::to_string(node.mesh) +
                                  " out of range (" +
                                  std::to_string(num_meshes) + " meshes)");
    }
    if (node.parent < -1 || node.parent >= static_cast<int>(k)) {
      return Status::InvalidInput(
          where + "parent " + std::to_string(node.parent) +
          " must be -1 or the index of an earlier node");
    }
    const Transform& t = node.transform;
    if (!t.translation.allFinite() || !t.rotation.coeffs().allFinite() ||
        !t.scale.allFinite()) {
      return Status::InvalidInput(where + "transform is not finite");
    }
    if (std::abs(t.rotation.norm() - 1.0) > 1e-6) {
      return Status::InvalidInput(where + "rotation is not a unit quaternion");
    }
    if (t.scale.cwiseAbs().minCoeff() == 0.0) {
      return Status::InvalidInput(where + "scale has a zero component");
    }
  }
  if (scene.num_triangles() == 0) {
    return Status::InvalidInput(path +
                                ": nothing to write: the scene has no "
                                "triangles (" +
                                std::to_string(scene.nodes.size()) + " nodes)");
  }
  return Status::Ok();
}

void AppendFloat(float value, std::string* out) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out->append(buffer, result.ptr);
}

void AppendUint(std::uint64_t value, std::string* out) {
  char buffer[24];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out->append(buffer, result.ptr);
}

std::string WithoutExtension(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
    return path;
  return path.substr(0, dot);
}

std::string StemOf(const std::string& path) {
  const std::string base = WithoutExtension(path);
  const size_t slash = base.find_last_of('/');
  return slash == std::string::npos ? base : base.substr(slash + 1);
}

std::string DirectoryOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? "" : path.substr(0, slash + 1);
}

}  // namespace internal
}  // namespace plantkit
