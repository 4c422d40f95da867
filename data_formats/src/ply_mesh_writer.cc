// PLY mesh writer: the scene merged into one mesh, plantkit frame (metres, Z
// up). Vertex x y z [nx ny nz] [texture_u texture_v] [red green blue] as
// MeshLab (vcglib), CloudCompare and VTK name them; face `list uchar uint
// vertex_indices`.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <ostream>

#include "plantkit/data_formats/atomic_file.h"
#include "scene_io_internal.h"

namespace plantkit {
namespace internal {
namespace {

constexpr size_t kFlushBytes = 1 << 20;

// Little endian whatever the host order.
void AppendLe32(std::uint32_t bits, std::string* out) {
  const char bytes[4] = {static_cast<char>(bits & 0xff),
                         static_cast<char>((bits >> 8) & 0xff),
                         static_cast<char>((bits >> 16) & 0xff),
                         static_cast<char>((bits >> 24) & 0xff)};
  out->append(bytes, 4);
}

void AppendLeFloat(float value, std::string* out) {
  std::uint32_t bits;
  std::memcpy(&bits, &value, 4);
  AppendLe32(bits, out);
}

}  // namespace

Status WritePly(const std::string& path,
                const Scene& scene,
                const SceneWriteOptions& options) {
  const TriangleMesh mesh = scene.Merged();
  // Each vertex's material colour, in Scene::Merged's order (node by node, a
  // node's world mesh has its pool mesh's vertex count).
  std::vector<std::array<unsigned char, 3>> colors;
  if (options.ply_vertex_colors) {
    colors.reserve(mesh.positions.size());
    for (size_t k = 0; k < scene.nodes.size(); ++k) {
      if (scene.nodes[k].mesh < 0) continue;
      const int material = scene.MaterialOf(static_cast<int>(k));
      const Eigen::Vector4f c = material >= 0
                                    ? scene.materials[material].base_color
                                    : Material().base_color;
      std::array<unsigned char, 3> rgb;
      for (int i = 0; i < 3; ++i) {
        rgb[i] = static_cast<unsigned char>(
            std::lround(255.0f * std::min(1.0f, std::max(0.0f, c[i]))));
      }
      colors.resize(
          colors.size() + scene.MeshOf(static_cast<int>(k)).positions.size(),
          rgb);
    }
  }
  const bool rgb = options.ply_vertex_colors;
  const bool normals = options.write_normals && !mesh.normals.empty();
  const bool uvs = options.write_uvs && !mesh.uvs.empty();
  const bool binary = options.ply_encoding == PlyEncoding::kBinaryLittleEndian;
  return WriteFileAtomically(
      path,
      [&](std::ostream& out) {
        std::string text = "ply\nformat ";
        text += ToString(options.ply_encoding);
        text += " 1.0\ncomment generator " + options.generator + "\n";
        text += "comment plantkit frame: metres, Z up\n";
        // Georeferenced meshes: vertices are relative to this origin.
        const auto origin = scene.metadata.find("local_origin_m");
        if (origin != scene.metadata.end() &&
            origin->second.find_first_of("\r\n") == std::string::npos)
          text += "comment local_origin_m " + origin->second + "\n";
        text +=
            "element vertex " + std::to_string(mesh.positions.size()) + "\n";
        text += "property float x\nproperty float y\nproperty float z\n";
        if (normals) {
          text += "property float nx\nproperty float ny\nproperty float nz\n";
        }
        if (uvs) text += "property float texture_u\nproperty float texture_v\n";
        if (rgb) {
          text +=
              "property uchar red\nproperty uchar green\nproperty uchar "
              "blue\n";
        }
        text += "element face " + std::to_string(mesh.num_triangles()) + "\n";
        text += "property list uchar uint vertex_indices\nend_header\n";
        text.reserve(kFlushBytes + 256);
        const auto value = [&](float v, bool last) {
          if (binary) {
            AppendLeFloat(v, &text);
          } else {
            AppendFloat(v, &text);
            text += last ? '\n' : ' ';
          }
        };
        for (size_t i = 0; i < mesh.positions.size(); ++i) {
          const Eigen::Vector3f& p = mesh.positions[i];
          value(p.x(), false);
          value(p.y(), false);
          value(p.z(), !normals && !uvs && !rgb);
          if (normals) {
            const Eigen::Vector3f n = UnitNormal(mesh.normals[i]);
            value(n.x(), false);
            value(n.y(), false);
            value(n.z(), !uvs && !rgb);
          }
          if (uvs) {
            value(mesh.uvs[i].x(), false);
            value(mesh.uvs[i].y(), !rgb);
          }
          if (rgb) {
            for (int c = 0; c < 3; ++c) {
              if (binary) {
                text += static_cast<char>(colors[i][c]);
              } else {
                AppendUint(colors[i][c], &text);
                text += c == 2 ? '\n' : ' ';
              }
            }
          }
          if (text.size() > kFlushBytes) {
            out << text;
            text.clear();
          }
        }
        for (size_t i = 0; i < mesh.indices.size(); i += 3) {
          if (binary) {
            text += static_cast<char>(3);
            for (int c = 0; c < 3; ++c) AppendLe32(mesh.indices[i + c], &text);
          } else {
            text += '3';
            for (int c = 0; c < 3; ++c) {
              text += ' ';
              AppendUint(mesh.indices[i + c], &text);
            }
            text += '\n';
          }
          if (text.size() > kFlushBytes) {
            out << text;
            text.clear();
          }
        }
        out << text;
        return Status::Ok();
      },
      /*binary=*/true);
}

}  // namespace internal
}  // namespace plantkit
