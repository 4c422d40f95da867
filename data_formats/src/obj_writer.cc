// Wavefront OBJ + MTL writer: metres, Y up by default (plantkit x, z, -y) as
// Blender and three.js import it, or plantkit's Z up (ObjUpAxis).
#include <cmath>
#include <cstdio>
#include <ostream>

#include "plantkit/data_formats/atomic_file.h"
#include "scene_io_internal.h"

namespace plantkit {
namespace internal {
namespace {

constexpr size_t kFlushBytes = 1 << 20;

// OBJ/MTL names are single tokens for many readers.
std::string Token(const std::string& name, const std::string& fallback) {
  std::string out = name.empty() ? fallback : name;
  for (char& c : out) {
    if (static_cast<unsigned char>(c) <= ' ') c = '_';
  }
  return out;
}

// Node names may contain spaces (the rest of the line is the name) but not
// line breaks.
std::string OneLineName(const std::string& name, const std::string& fallback) {
  std::string out = name.empty() ? fallback : name;
  for (char& c : out) {
    if (c == '\n' || c == '\r') c = '_';
  }
  return out;
}

// Image file of texture `t` beside the OBJ: "<stem>_<texture name>.png".
std::string TextureFileName(const std::string& obj_path,
                            const Scene& scene,
                            int t) {
  const SceneTexture& texture = scene.textures[t];
  // One file beside the OBJ: a part's name ("organ_cluster/petal") must not
  // name a directory.
  std::string name = Token(texture.name, "texture_" + std::to_string(t));
  for (char& c : name)
    if (c == '/' || c == '\\' || c == ':') c = '_';
  return StemOf(obj_path) + "_" + name +
         (texture.mime_type == "image/jpeg" ? ".jpg" : ".png");
}

void AppendMaterial(const std::string& name,
                    const Material& m,
                    std::string* out,
                    const std::string& texture_file = "") {
  *out += "newmtl " + name + "\n";
  const auto line = [out](const char* key, std::initializer_list<float> v) {
    *out += key;
    for (float x : v) {
      *out += ' ';
      AppendFloat(x, out);
    }
    *out += '\n';
  };
  line("Ka", {0.0f, 0.0f, 0.0f});
  line("Kd", {m.base_color[0], m.base_color[1], m.base_color[2]});
  line("Ks", {0.04f, 0.04f, 0.04f});
  // Blender's mapping between roughness and the Phong exponent.
  line("Ns", {1000.0f * (1.0f - m.roughness) * (1.0f - m.roughness)});
  line("d", {m.base_color[3]});
  *out += "illum 2\n";
  // PBR extension (Blender, tinyobjloader): exact roughness and metallic.
  line("Pr", {m.roughness});
  line("Pm", {m.metallic});
  // The image's alpha cuts the blade out (map_d reads the same file's alpha).
  if (!texture_file.empty()) {
    *out += "map_Kd " + texture_file + "\n";
    if (m.alpha_mask) *out += "map_d " + texture_file + "\n";
  }
  *out += '\n';
}

}  // namespace

Status WriteObj(const std::string& path,
                const Scene& scene,
                const SceneWriteOptions& options) {
  bool uses_default = false;
  for (size_t k = 0; k < scene.nodes.size(); ++k) {
    const int node = static_cast<int>(k);
    if (scene.MaterialOf(node) < 0 && !scene.MeshOf(node).empty()) {
      uses_default = true;
    }
  }
  const bool has_mtl = !scene.materials.empty();
  std::vector<std::string> material_names;
  for (size_t k = 0; k < scene.materials.size(); ++k) {
    material_names.push_back(
        Token(scene.materials[k].name, "material_" + std::to_string(k)));
  }
  const std::string mtl_path = WithoutExtension(path) + ".mtl";
  const std::string mtl_file = StemOf(path) + ".mtl";
  // Textures go beside the MTL as image files, each written once.
  std::vector<std::string> texture_files(scene.materials.size());
  std::vector<std::string> written_images;
  const auto remove_images = [&]() {
    for (const std::string& f : written_images) std::remove(f.c_str());
  };
  const std::string directory = DirectoryOf(path);
  if (options.write_uvs) {
    std::vector<bool> done(scene.textures.size(), false);
    for (size_t k = 0; k < scene.materials.size(); ++k) {
      const int t = scene.materials[k].base_color_texture;
      if (t < 0) continue;
      texture_files[k] = TextureFileName(path, scene, t);
      if (done[t]) continue;
      done[t] = true;
      const std::string image_path = directory + texture_files[k];
      Status status = WriteFileAtomically(
          image_path,
          [&](std::ostream& out) {
            out << scene.textures[t].data;
            return Status::Ok();
          },
          /*binary=*/true);
      if (!status.ok()) {
        remove_images();
        return status;
      }
      written_images.push_back(image_path);
    }
  }
  if (has_mtl) {
    Status status = WriteFileAtomically(mtl_path, [&](std::ostream& out) {
      std::string text = "# " + options.generator + "\n\n";
      for (size_t k = 0; k < scene.materials.size(); ++k) {
        AppendMaterial(material_names[k], scene.materials[k], &text,
                       texture_files[k]);
      }
      // Nodes without a material must not inherit the previous `usemtl`.
      if (uses_default) AppendMaterial("default", Material(), &text);
      out << text;
      return Status::Ok();
    });
    if (!status.ok()) {
      remove_images();
      return status;
    }
  }

  Status status = WriteFileAtomically(
      path,
      [&](std::ostream& out) {
        std::string text;
        text.reserve(kFlushBytes + 4096);
        text += "# " + options.generator + "\n";
        // ReadScene recognizes this line and undoes the frame change.
        const bool y_up = options.obj_up == ObjUpAxis::kY;
        text += y_up ? "# plantkit frame: metres, Y up (x, z, -y)\n"
                     : "# plantkit frame: metres, Z up\n";
        // plantkit Z up -> Y up: (x, y, z) -> (x, z, -y).
        const auto to_file = [y_up](const Eigen::Vector3f& p) {
          return y_up ? Eigen::Vector3f(p.x(), p.z(), -p.y()) : p;
        };
        // Georeferenced meshes: vertices are relative to this origin.
        const auto origin = scene.metadata.find("local_origin_m");
        if (origin != scene.metadata.end() &&
            origin->second.find_first_of("\r\n") == std::string::npos)
          text += "# local_origin_m " + origin->second + "\n";
        if (has_mtl) text += "mtllib " + mtl_file + "\n";
        std::uint64_t base = 1;  // OBJ indices are global and 1-based
        // Instances are expanded: each node's mesh in scene coordinates.
        const std::vector<Eigen::Affine3d> world = scene.WorldTransforms();
        for (size_t k = 0; k < scene.nodes.size(); ++k) {
          const SceneNode& node = scene.nodes[k];
          const int material = scene.MaterialOf(static_cast<int>(k));
          if (scene.MeshOf(static_cast<int>(k)).empty()) continue;
          // No copy for the common untransformed node.
          TriangleMesh moved;
          const TriangleMesh* source = &scene.MeshOf(static_cast<int>(k));
          if (!world[k].matrix().isIdentity(0.0)) {
            moved = scene.WorldMesh(static_cast<int>(k), world);
            source = &moved;
          }
          const TriangleMesh& mesh = *source;
          const bool normals = options.write_normals && !mesh.normals.empty();
          const bool uvs = options.write_uvs && !mesh.uvs.empty();
          text +=
              "o " + OneLineName(node.name, "node_" + std::to_string(k)) + "\n";
          for (const Eigen::Vector3f& position : mesh.positions) {
            const Eigen::Vector3f p = to_file(position);
            text += "v ";
            AppendFloat(p.x(), &text);
            text += ' ';
            AppendFloat(p.y(), &text);
            text += ' ';
            AppendFloat(p.z(), &text);
            text += '\n';
            if (text.size() > kFlushBytes) {
              out << text;
              text.clear();
            }
          }
          if (uvs) {
            for (const Eigen::Vector2f& t : mesh.uvs) {
              text += "vt ";
              AppendFloat(t.x(), &text);
              text += ' ';
              AppendFloat(t.y(), &text);
              text += '\n';
              if (text.size() > kFlushBytes) {
                out << text;
                text.clear();
              }
            }
          }
          if (normals) {
            for (const Eigen::Vector3f& n : mesh.normals) {
              const Eigen::Vector3f u = to_file(UnitNormal(n));
              text += "vn ";
              AppendFloat(u.x(), &text);
              text += ' ';
              AppendFloat(u.y(), &text);
              text += ' ';
              AppendFloat(u.z(), &text);
              text += '\n';
              if (text.size() > kFlushBytes) {
                out << text;
                text.clear();
              }
            }
          }
          if (has_mtl) {
            text += "usemtl ";
            text += material >= 0 ? material_names[material]
                                  : std::string("default");
            text += '\n';
          }
          for (size_t i = 0; i < mesh.indices.size(); i += 3) {
            text += 'f';
            for (int c = 0; c < 3; ++c) {
              const std::uint64_t v = base + mesh.indices[i + c];
              text += ' ';
              AppendUint(v, &text);
              if (uvs || normals) {
                text += '/';
                if (uvs) AppendUint(v, &text);
                if (normals) {
                  text += '/';
                  AppendUint(v, &text);
                }
              }
            }
            text += '\n';
            if (text.size() > kFlushBytes) {
              out << text;
              text.clear();
            }
          }
          base += mesh.positions.size();
        }
        out << text;
        return Status::Ok();
      },
      /*binary=*/true);
  if (!status.ok() && has_mtl) std::remove(mtl_path.c_str());
  if (!status.ok()) remove_images();
  return status;
}

}  // namespace internal
}  // namespace plantkit
