// PLY mesh reader: ascii, binary_little_endian and binary_big_endian; vertex
// and face elements, every other element skipped.
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <string_view>
#include <utility>

#include "plantkit/data_formats/atomic_file.h"
#include "scene_io_internal.h"

namespace plantkit {
namespace {

using std::string_view;

enum class PlyType {
  kInt8,
  kUint8,
  kInt16,
  kUint16,
  kInt32,
  kUint32,
  kFloat32,
  kFloat64
};

bool TypeFromName(string_view name, PlyType* type) {
  static const struct {
    const char* a;
    const char* b;
    PlyType type;
  } kTypes[] = {{"char", "int8", PlyType::kInt8},
                {"uchar", "uint8", PlyType::kUint8},
                {"short", "int16", PlyType::kInt16},
                {"ushort", "uint16", PlyType::kUint16},
                {"int", "int32", PlyType::kInt32},
                {"uint", "uint32", PlyType::kUint32},
                {"float", "float32", PlyType::kFloat32},
                {"double", "float64", PlyType::kFloat64}};
  for (const auto& t : kTypes) {
    if (name == t.a || name == t.b) {
      *type = t.type;
      return true;
    }
  }
  return false;
}

int SizeOf(PlyType type) {
  switch (type) {
    case PlyType::kInt8:
    case PlyType::kUint8:
      return 1;
    case PlyType::kInt16:
    case PlyType::kUint16:
      return 2;
    case PlyType::kInt32:
    case PlyType::kUint32:
    case PlyType::kFloat32:
      return 4;
    case PlyType::kFloat64:
      return 8;
  }
  return 1;
}

struct Property {
  std::string name;
  PlyType type = PlyType::kFloat32;
  bool is_list = false;
  PlyType count_type = PlyType::kUint8;
};

struct Element {
  std::string name;
  std::int64_t count = 0;
  std::vector<Property> properties;
};

enum class Format { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

struct Header {
  Format format = Format::kAscii;
  std::vector<Element> elements;
  size_t body_offset = 0;  // first byte after "end_header\n"
  int body_line = 0;       // line number of the first body line (ascii)
};

string_view NextWord(string_view* rest) {
  size_t i = 0;
  while (i < rest->size() &&
         ((*rest)[i] == ' ' || (*rest)[i] == '\t' || (*rest)[i] == '\r'))
    ++i;
  size_t j = i;
  while (j < rest->size() && (*rest)[j] != ' ' && (*rest)[j] != '\t' &&
         (*rest)[j] != '\r')
    ++j;
  const string_view word = rest->substr(i, j - i);
  rest->remove_prefix(j);
  return word;
}

// Parses the header at the start of `bytes`. `complete` is false when the
// bytes end before end_header (the caller may read more).
Status ParseHeader(string_view bytes,
                   const std::string& source,
                   Header* header,
                   bool* complete) {
  *complete = false;
  size_t start = 0;
  int line = 0;
  while (true) {
    const size_t end = bytes.find('\n', start);
    if (end == string_view::npos) {
      if (line == 0 && bytes.size() >= 3 && bytes.substr(0, 3) != "ply") {
        return Status::InvalidInput(source +
                                    ": not a PLY file (no 'ply' magic)");
      }
      return Status::InvalidInput(source + ": PLY header has no end_header");
    }
    ++line;
    string_view rest = bytes.substr(start, end - start);
    start = end + 1;
    const auto error = [&](const std::string& m) {
      return Status::InvalidInput(FileLineMessage(source, line, m));
    };
    const string_view key = NextWord(&rest);
    if (line == 1) {
      if (key != "ply") return error("not a PLY file (no 'ply' magic)");
      continue;
    }
    if (key == "format") {
      const string_view f = NextWord(&rest);
      if (f == "ascii") {
        header->format = Format::kAscii;
      } else if (f == "binary_little_endian") {
        header->format = Format::kBinaryLittleEndian;
      } else if (f == "binary_big_endian") {
        header->format = Format::kBinaryBigEndian;
      } else {
        return error("unknown format '" + std::string(f) + "'");
      }
    } else if (key == "element") {
      Element e;
      e.name = std::string(NextWord(&rest));
      const string_view count = NextWord(&rest);
      const auto r =
          std::from_chars(count.data(), count.data() + count.size(), e.count);
      if (e.name.empty() || r.ec != std::errc() ||
          r.ptr != count.data() + count.size() || e.count < 0) {
        return error("bad element line (expected 'element NAME COUNT')");
      }
      header->elements.push_back(std::move(e));
    } else if (key == "property") {
      if (header->elements.empty()) return error("property before any element");
      Property p;
      string_view type = NextWord(&rest);
      if (type == "list") {
        p.is_list = true;
        if (!TypeFromName(NextWord(&rest), &p.count_type)) {
          return error("bad list count type");
        }
        if (p.count_type == PlyType::kFloat32 ||
            p.count_type == PlyType::kFloat64) {
          return error("list count type must be an integer type");
        }
        type = NextWord(&rest);
      }
      if (!TypeFromName(type, &p.type)) {
        return error("unknown property type '" + std::string(type) + "'");
      }
      p.name = std::string(NextWord(&rest));
      if (p.name.empty()) return error("property without a name");
      header->elements.back().properties.push_back(std::move(p));
    } else if (key == "end_header") {
      header->body_offset = start;
      header->body_line = line + 1;
      *complete = true;
      return Status::Ok();
    } else if (key == "comment" || key == "obj_info" || key.empty()) {
      continue;
    } else {
      return error("unknown header keyword '" + std::string(key) + "'");
    }
  }
}

// Reads values one at a time from an ascii or binary body.
class BodyReader {
 public:
  BodyReader(string_view body,
             Format format,
             const std::string& source,
             int first_line)
      : body_(body), format_(format), source_(source), line_(first_line) {}

  size_t remaining() const { return body_.size() - pos_; }

  Status Read(PlyType type, double* value) {
    if (format_ == Format::kAscii) return ReadAscii(type, value);
    const int size = SizeOf(type);
    if (remaining() < static_cast<size_t>(size)) {
      return Status::InvalidInput(source_ + ": file ends inside the data (" +
                                  std::to_string(body_.size()) +
                                  " bytes after the header)");
    }
    unsigned char b[8];
    std::memcpy(b, body_.data() + pos_, size);
    pos_ += size;
    if (format_ == Format::kBinaryBigEndian) {
      for (int i = 0; i < size / 2; ++i) std::swap(b[i], b[size - 1 - i]);
    }
    switch (type) {
      case PlyType::kInt8:
        *value = static_cast<std::int8_t>(b[0]);
        break;
      case PlyType::kUint8:
        *value = b[0];
        break;
      case PlyType::kInt16: {
        std::int16_t v;
        std::memcpy(&v, b, 2);
        *value = v;
        break;
      }
      case PlyType::kUint16: {
        std::uint16_t v;
        std::memcpy(&v, b, 2);
        *value = v;
        break;
      }
      case PlyType::kInt32: {
        std::int32_t v;
        std::memcpy(&v, b, 4);
        *value = v;
        break;
      }
      case PlyType::kUint32: {
        std::uint32_t v;
        std::memcpy(&v, b, 4);
        *value = v;
        break;
      }
      case PlyType::kFloat32: {
        float v;
        std::memcpy(&v, b, 4);
        *value = v;
        break;
      }
      case PlyType::kFloat64:
        std::memcpy(value, b, 8);
        break;
    }
    return Status::Ok();
  }

  // "file:line" for ascii, "file" for binary.
  std::string Where() const {
    return format_ == Format::kAscii ? source_ + ":" + std::to_string(line_)
                                     : source_;
  }

 private:
  Status ReadAscii(PlyType type, double* value) {
    while (pos_ < body_.size()) {
      const char c = body_[pos_];
      if (c == '\n') {
        ++line_;
      } else if (c != ' ' && c != '\t' && c != '\r') {
        break;
      }
      ++pos_;
    }
    size_t end = pos_;
    while (end < body_.size() && body_[end] != ' ' && body_[end] != '\t' &&
           body_[end] != '\r' && body_[end] != '\n')
      ++end;
    if (end == pos_) {
      return Status::InvalidInput(Where() + ": file ends inside the data");
    }
    const char* first = body_.data() + pos_;
    const char* last = body_.data() + end;
    if (*first == '+') ++first;
    const auto r = std::from_chars(first, last, *value);
    if (r.ec != std::errc() || r.ptr != last) {
      return Status::InvalidInput(Where() + ": bad number '" +
                                  std::string(body_.substr(pos_, end - pos_)) +
                                  "'");
    }
    if (type != PlyType::kFloat32 && type != PlyType::kFloat64 &&
        *value != std::floor(*value)) {
      return Status::InvalidInput(Where() + ": integer expected, got '" +
                                  std::string(body_.substr(pos_, end - pos_)) +
                                  "'");
    }
    pos_ = end;
    return Status::Ok();
  }

  string_view body_;
  Format format_;
  const std::string& source_;
  size_t pos_ = 0;
  int line_;
};

int IndexOf(const Element& e, std::initializer_list<const char*> names) {
  for (const char* name : names) {
    for (size_t i = 0; i < e.properties.size(); ++i) {
      if (!e.properties[i].is_list && e.properties[i].name == name) {
        return static_cast<int>(i);
      }
    }
  }
  return -1;
}

Status ParseBody(const Header& header,
                 string_view body,
                 const std::string& source,
                 TriangleMesh* mesh) {
  BodyReader reader(body, header.format, source, header.body_line);
  const bool binary = header.format != Format::kAscii;
  std::int64_t num_vertices = -1;
  for (const Element& e : header.elements) {
    // Every instance takes at least one byte (ascii) or its fixed size
    // (binary): a count the file cannot hold is refused before allocating.
    size_t min_size = 0;
    for (const Property& p : e.properties) {
      min_size += binary ? SizeOf(p.is_list ? p.count_type : p.type) : 2;
    }
    // (ascii: the last value may have no separator after it)
    const size_t room = reader.remaining() + (binary ? 0 : 1);
    if (min_size > 0 && static_cast<std::uint64_t>(e.count) > room / min_size) {
      return Status::InvalidInput(source + ": header declares " +
                                  std::to_string(e.count) + " " + e.name +
                                  " but the file is too short for them");
    }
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
      num_vertices = e.count;
      mesh->positions.resize(e.count);
      if (inx >= 0 && iny >= 0 && inz >= 0) mesh->normals.resize(e.count);
      if (iu >= 0 && iv >= 0) mesh->uvs.resize(e.count);
    }
    std::vector<double> values(e.properties.size(), 0.0);
    std::vector<std::uint32_t> polygon;
    for (std::int64_t k = 0; k < e.count; ++k) {
      for (size_t i = 0; i < e.properties.size(); ++i) {
        const Property& p = e.properties[i];
        double v;
        if (!p.is_list) {
          Status status = reader.Read(p.type, &v);
          if (!status.ok()) return status;
          values[i] = v;
          continue;
        }
        double count;
        Status status = reader.Read(p.count_type, &count);
        if (!status.ok()) return status;
        if (count < 0 || count > static_cast<double>(reader.remaining())) {
          return Status::InvalidInput(reader.Where() + ": " + e.name + " " +
                                      std::to_string(k) + ": bad list length " +
                                      std::to_string(count));
        }
        const bool keep = is_face && static_cast<int>(i) == iface;
        if (keep) polygon.clear();
        for (std::int64_t j = 0; j < static_cast<std::int64_t>(count); ++j) {
          status = reader.Read(p.type, &v);
          if (!status.ok()) return status;
          if (!keep) continue;
          if (v < 0 || v >= 4294967295.0 || v != std::floor(v)) {
            return Status::InvalidInput(reader.Where() + ": face " +
                                        std::to_string(k) + ": bad index " +
                                        std::to_string(v));
          }
          polygon.push_back(static_cast<std::uint32_t>(v));
        }
        if (keep) {
          if (polygon.size() < 3) {
            return Status::InvalidInput(reader.Where() + ": face " +
                                        std::to_string(k) + " has " +
                                        std::to_string(polygon.size()) +
                                        " vertices (at least 3 needed)");
          }
          for (size_t j = 2; j < polygon.size(); ++j) {
            mesh->indices.insert(mesh->indices.end(),
                                 {polygon[0], polygon[j - 1], polygon[j]});
          }
        }
      }
      if (is_vertex) {
        mesh->positions[k] =
            Eigen::Vector3d(values[ix], values[iy], values[iz]).cast<float>();
        if (!mesh->normals.empty()) {
          mesh->normals[k] =
              Eigen::Vector3d(values[inx], values[iny], values[inz])
                  .cast<float>();
        }
        if (!mesh->uvs.empty()) {
          mesh->uvs[k] = Eigen::Vector2d(values[iu], values[iv]).cast<float>();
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
  Header header;
  bool complete = false;
  Status status = ParseHeader(bytes, source, &header, &complete);
  if (!status.ok()) return status;
  SceneNode node;
  node.name = internal::StemOf(source);
  status = ParseBody(header, string_view(bytes).substr(header.body_offset),
                     source, &node.mesh);
  if (!status.ok()) return status;
  scene->nodes.push_back(std::move(node));
  return Status::Ok();
}

Status ReadPlyHeader(const std::string& path,
                     std::vector<PlyElementInfo>* elements) {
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
  Header header;
  bool complete = false;
  Status status = ParseHeader(text, path, &header, &complete);
  if (!status.ok()) return status;
  elements->clear();
  for (const Element& e : header.elements) {
    PlyElementInfo info;
    info.name = e.name;
    info.count = e.count;
    for (const Property& p : e.properties) info.properties.push_back(p.name);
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
