// PLY mesh reader: ascii, binary_little_endian and binary_big_endian; vertex
// and face elements, every other element skipped.
#include <cmath>
#include <fstream>
#include <limits>
#include <utility>

#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/data_formats/output_path.h"
#include "ply_reader_internal.h"
#include "scene_io_internal.h"

namespace plantkit {
namespace {

using internal::PlyElement;
using internal::PlyElementData;
using internal::PlyHeader;

int IndexOf(const PlyElement& e, std::initializer_list<const char*> names) {
  for (const char* name : names) {
    for (size_t i = 0; i < e.properties.size(); ++i) {
      if (!e.properties[i].is_list && e.properties[i].name == name) {
        return static_cast<int>(i);
      }
    }
  }
  return -1;
}

Status ParseBody(const PlyHeader& header,
                 const std::string& bytes,
                 const std::string& source,
                 TriangleMesh* mesh) {
  internal::PlyBodyDecoder decoder(bytes, header, source);
  std::int64_t num_vertices = -1;
  PlyElementData data;
  for (const PlyElement& e : header.elements) {
    const bool is_vertex = e.name == "vertex";
    const bool is_face = e.name == "face";
    if (is_vertex && num_vertices >= 0) {
      return Status::InvalidInput(source + ": two vertex elements");
    }
    const int ix = IndexOf(e, {"x"}), iy = IndexOf(e, {"y"}),
              iz = IndexOf(e, {"z"});
    const int inx = IndexOf(e, {"nx"}), iny = IndexOf(e, {"ny"}),
              inz = IndexOf(e, {"nz"});
    const int iu = IndexOf(e, {"texture_u", "s", "u", "texture_s"});
    const int iv = IndexOf(e, {"texture_v", "t", "v", "texture_t"});
    int iface = -1;
    for (size_t i = 0; i < e.properties.size(); ++i) {
      if (e.properties[i].is_list &&
          (e.properties[i].name == "vertex_indices" ||
           e.properties[i].name == "vertex_index")) {
        iface = static_cast<int>(i);
      }
    }
    if (is_vertex) {
      if (ix < 0 || iy < 0 || iz < 0) {
        return Status::InvalidInput(source +
                                    ": vertex element without x, y, z");
      }
      if (e.count > std::int64_t(std::numeric_limits<std::uint32_t>::max())) {
        return Status::InvalidInput(source + ": too many vertices");
      }
    }
    const bool keep = is_vertex || (is_face && iface >= 0);
    Status status = decoder.Decode(e, keep ? &data : nullptr);
    if (!status.ok()) return status;
    if (is_vertex) {
      num_vertices = e.count;
      const auto& c = data.columns;
      mesh->positions.resize(e.count);
      if (inx >= 0 && iny >= 0 && inz >= 0) mesh->normals.resize(e.count);
      if (iu >= 0 && iv >= 0) mesh->uvs.resize(e.count);
      for (std::int64_t k = 0; k < e.count; ++k) {
        mesh->positions[k] =
            Eigen::Vector3d(c[ix][k], c[iy][k], c[iz][k]).cast<float>();
        if (!mesh->normals.empty()) {
          mesh->normals[k] =
              Eigen::Vector3d(c[inx][k], c[iny][k], c[inz][k]).cast<float>();
        }
        if (!mesh->uvs.empty()) {
          mesh->uvs[k] = Eigen::Vector2d(c[iu][k], c[iv][k]).cast<float>();
        }
      }
    } else if (keep) {
      const std::vector<std::int64_t>& offsets = data.list_offsets[iface];
      const std::vector<double>& values = data.list_values[iface];
      for (std::int64_t k = 0; k < e.count; ++k) {
        const std::int64_t begin = offsets[k], end = offsets[k + 1];
        if (end - begin < 3) {
          return Status::InvalidInput(source + ": face " + std::to_string(k) +
                                      " has " + std::to_string(end - begin) +
                                      " vertices (at least 3 needed)");
        }
        for (std::int64_t j = begin; j < end; ++j) {
          const double v = values[j];
          if (v < 0 || v >= 4294967295.0 || v != std::floor(v)) {
            return Status::InvalidInput(source + ": face " + std::to_string(k) +
                                        ": bad index " + std::to_string(v));
          }
        }
        const auto index = [&](std::int64_t j) {
          return static_cast<std::uint32_t>(values[j]);
        };
        for (std::int64_t j = begin + 2; j < end; ++j) {
          mesh->indices.insert(mesh->indices.end(),
                               {index(begin), index(j - 1), index(j)});
        }
      }
    }
  }
  const std::uint64_t n = num_vertices < 0 ? 0 : num_vertices;
  for (size_t i = 0; i < mesh->indices.size(); ++i) {
    if (mesh->indices[i] >= n) {
      return Status::InvalidInput(
          source + ": face " + std::to_string(i / 3) + " refers to vertex " +
          std::to_string(mesh->indices[i]) + " of " + std::to_string(n));
    }
  }
  return Status::Ok();
}

}  // namespace

Status ParsePly(const std::string& bytes,
                const std::string& source,
                Scene* scene) {
  PlyHeader header;
  Status status = internal::ParsePlyHeader(bytes, source, &header);
  if (!status.ok()) return status;
  TriangleMesh mesh;
  status = ParseBody(header, bytes, source, &mesh);
  if (!status.ok()) return status;
  scene->AddMeshNode(internal::StemOf(source), std::move(mesh));
  return Status::Ok();
}

Status ReadPlyHeader(const std::string& path,
                     std::vector<PlyElementInfo>* elements) {
  Status input = CheckInputPath(path);  // never open a FIFO or a device
  if (!input.ok()) return input;
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::NotFound(path + ": cannot open");
  // Headers are small: read until end_header, at most 1 MB.
  std::string text;
  std::string line;
  while (text.size() < (1u << 20) && std::getline(in, line)) {
    text += line;
    text += '\n';
    if (line.rfind("end_header", 0) == 0) break;
  }
  PlyHeader header;
  Status status = internal::ParsePlyHeader(text, path, &header);
  if (!status.ok()) return status;
  elements->clear();
  for (const PlyElement& e : header.elements) {
    PlyElementInfo info;
    info.name = e.name;
    info.count = e.count;
    for (const auto& p : e.properties) info.properties.push_back(p.name);
    elements->push_back(std::move(info));
  }
  return Status::Ok();
}

namespace internal {

Status ReadPly(const std::string& path, Scene* scene) {
  std::string bytes;
  Status status = ReadFileToString(path, &bytes);
  if (!status.ok()) return status;
  return ParsePly(bytes, path, scene);
}

}  // namespace internal
}  // namespace plantkit
