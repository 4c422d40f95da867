#include "plantkit/data_formats/ply_skeleton.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <sstream>
#include <vector>

#include "plantkit/data_formats/atomic_file.h"

namespace plantkit {
namespace {

bool HostIsLittleEndian() {
  const uint16_t one = 1;
  unsigned char byte;
  std::memcpy(&byte, &one, 1);
  return byte == 1;
}

template <typename T>
void AppendLittleEndian(T value, std::string* out) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if (!HostIsLittleEndian()) std::reverse(bytes, bytes + sizeof(T));
  out->append(bytes, sizeof(T));
}

std::string FormatDouble(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

// ---- reading ---------------------------------------------------------------

enum class ScalarType {
  kInt8,
  kUint8,
  kInt16,
  kUint16,
  kInt32,
  kUint32,
  kFloat32,
  kFloat64
};

bool ParseScalarType(const std::string& name, ScalarType* type) {
  static const struct {
    const char* name;
    ScalarType type;
  } kTypes[] = {
      {"char", ScalarType::kInt8},      {"int8", ScalarType::kInt8},
      {"uchar", ScalarType::kUint8},    {"uint8", ScalarType::kUint8},
      {"short", ScalarType::kInt16},    {"int16", ScalarType::kInt16},
      {"ushort", ScalarType::kUint16},  {"uint16", ScalarType::kUint16},
      {"int", ScalarType::kInt32},      {"int32", ScalarType::kInt32},
      {"uint", ScalarType::kUint32},    {"uint32", ScalarType::kUint32},
      {"float", ScalarType::kFloat32},  {"float32", ScalarType::kFloat32},
      {"double", ScalarType::kFloat64}, {"float64", ScalarType::kFloat64}};
  for (const auto& t : kTypes) {
    if (name == t.name) {
      *type = t.type;
      return true;
    }
  }
  return false;
}

size_t SizeOf(ScalarType t) {
  switch (t) {
    case ScalarType::kInt8:
    case ScalarType::kUint8:
      return 1;
    case ScalarType::kInt16:
    case ScalarType::kUint16:
      return 2;
    case ScalarType::kInt32:
    case ScalarType::kUint32:
    case ScalarType::kFloat32:
      return 4;
    case ScalarType::kFloat64:
      return 8;
  }
  return 1;
}

bool IsIntegral(ScalarType t) {
  return t != ScalarType::kFloat32 && t != ScalarType::kFloat64;
}

struct Property {
  std::string name;
  bool is_list = false;
  ScalarType count_type = ScalarType::kUint8;
  ScalarType type = ScalarType::kFloat64;
};

struct Element {
  std::string name;
  int64_t count = 0;
  std::vector<Property> properties;
  int header_line = 0;
  int Find(const std::string& property) const {
    for (size_t i = 0; i < properties.size(); ++i) {
      if (properties[i].name == property) return static_cast<int>(i);
    }
    return -1;
  }
};

// One element instance: scalars as double, lists as vectors.
struct Row {
  std::vector<double> scalars;             // one per property (lists: count)
  std::vector<std::vector<double>> lists;  // one per property (empty if scalar)
};

enum class Format { kAscii, kBinaryLittle, kBinaryBig };

class DataReader {
 public:
  DataReader(const std::string& data,
             size_t pos,
             int line,
             Format format,
             const std::string& source)
      : data_(data), pos_(pos), line_(line), format_(format), source_(source) {}

  Status ReadRow(const Element& element, Row* row) {
    row->scalars.assign(element.properties.size(), 0.0);
    row->lists.assign(element.properties.size(), {});
    if (format_ == Format::kAscii) return ReadAsciiRow(element, row);
    for (size_t p = 0; p < element.properties.size(); ++p) {
      const Property& prop = element.properties[p];
      if (prop.is_list) {
        double count;
        Status s = ReadBinary(prop.count_type, element, &count);
        if (!s.ok()) return s;
        if (!(count >= 0) || count > 1e6) {
          return Status::InvalidInput(source_ + ": element " + element.name +
                                      ": bad list length");
        }
        row->scalars[p] = count;
        row->lists[p].resize(static_cast<size_t>(count));
        for (double& v : row->lists[p]) {
          s = ReadBinary(prop.type, element, &v);
          if (!s.ok()) return s;
        }
      } else {
        Status s = ReadBinary(prop.type, element, &row->scalars[p]);
        if (!s.ok()) return s;
      }
    }
    return Status::Ok();
  }

  size_t remaining() const { return data_.size() - pos_; }

 private:
  Status ReadBinary(ScalarType type, const Element& element, double* value) {
    const size_t n = SizeOf(type);
    if (pos_ + n > data_.size()) {
      return Status::InvalidInput(source_ + ": file ends inside element '" +
                                  element.name + "'");
    }
    unsigned char bytes[8];
    std::memcpy(bytes, data_.data() + pos_, n);
    pos_ += n;
    const bool file_little = format_ == Format::kBinaryLittle;
    if (file_little != HostIsLittleEndian()) std::reverse(bytes, bytes + n);
    switch (type) {
      case ScalarType::kInt8: {
        int8_t v;
        std::memcpy(&v, bytes, 1);
        *value = v;
        break;
      }
      case ScalarType::kUint8:
        *value = bytes[0];
        break;
      case ScalarType::kInt16: {
        int16_t v;
        std::memcpy(&v, bytes, 2);
        *value = v;
        break;
      }
      case ScalarType::kUint16: {
        uint16_t v;
        std::memcpy(&v, bytes, 2);
        *value = v;
        break;
      }
      case ScalarType::kInt32: {
        int32_t v;
        std::memcpy(&v, bytes, 4);
        *value = v;
        break;
      }
      case ScalarType::kUint32: {
        uint32_t v;
        std::memcpy(&v, bytes, 4);
        *value = v;
        break;
      }
      case ScalarType::kFloat32: {
        float v;
        std::memcpy(&v, bytes, 4);
        *value = v;
        break;
      }
      case ScalarType::kFloat64: {
        double v;
        std::memcpy(&v, bytes, 8);
        *value = v;
        break;
      }
    }
    return Status::Ok();
  }

  Status ReadAsciiRow(const Element& element, Row* row) {
    // One element instance per non-empty line.
    std::vector<std::string> tokens;
    while (tokens.empty()) {
      if (pos_ >= data_.size()) {
        return Status::InvalidInput(source_ + ": file ends inside element '" +
                                    element.name + "'");
      }
      size_t end = data_.find('\n', pos_);
      if (end == std::string::npos) end = data_.size();
      const std::string line = data_.substr(pos_, end - pos_);
      pos_ = end + 1;
      ++line_;
      std::istringstream in(line);
      std::string t;
      while (in >> t) tokens.push_back(t);
    }
    size_t k = 0;
    auto next = [&](double* v) -> Status {
      if (k >= tokens.size()) {
        return Status::InvalidInput(FileLineMessage(
            source_, line_,
            "too few values for element '" + element.name + "'"));
      }
      const std::string& t = tokens[k++];
      const char* first = t.data();
      const char* last = t.data() + t.size();
      if (first < last && *first == '+') ++first;
      const auto r = std::from_chars(first, last, *v);
      if (r.ec != std::errc() || r.ptr != last || first == last) {
        return Status::InvalidInput(FileLineMessage(
            source_, line_, "not a number: '" + t.substr(0, 32) + "'"));
      }
      return Status::Ok();
    };
    for (size_t p = 0; p < element.properties.size(); ++p) {
      const Property& prop = element.properties[p];
      Status s = next(&row->scalars[p]);
      if (!s.ok()) return s;
      if (prop.is_list) {
        const double count = row->scalars[p];
        if (!(count >= 0) || count > 1e6 || count != std::floor(count)) {
          return Status::InvalidInput(
              FileLineMessage(source_, line_, "bad list length"));
        }
        row->lists[p].resize(static_cast<size_t>(count));
        for (double& v : row->lists[p]) {
          s = next(&v);
          if (!s.ok()) return s;
        }
      }
    }
    if (k != tokens.size()) {
      return Status::InvalidInput(
          FileLineMessage(source_, line_,
                          "expected " + std::to_string(k) + " values, got " +
                              std::to_string(tokens.size())));
    }
    return Status::Ok();
  }

  const std::string& data_;
  size_t pos_;
  int line_;
  Format format_;
  const std::string& source_;
};

bool IsValidBranchTypeValue(double v) {
  if (v != std::floor(v)) return false;
  return (v >= 0 && v <= 4) ||
         (v >= static_cast<int>(BranchType::kUserDefined) && v < 1e6);
}

}  // namespace

Status PlySkeletonToString(const PlantGraph& graph,
                           PlyEncoding encoding,
                           std::string* contents) {
  std::string error;
  if (graph.empty())
    return Status::InvalidInput("PLY skeleton: the plant graph is empty");
  if (!graph.IsValid(&error)) {
    return Status::InvalidInput("PLY skeleton: plant graph is not valid: " +
                                error);
  }
  std::string out;
  out += "ply\n";
  out += encoding == PlyEncoding::kAscii ? "format ascii 1.0\n"
                                         : "format binary_little_endian 1.0\n";
  out += "comment plantkit skeleton v1, units m, Z up\n";
  out +=
      "comment edge_type 0 = successor, 1 = branch; branch_type 0 trunk, 1 "
      "main_branch, 2 lateral_branch, 3 leaf_cluster_branch, 4 shoot, >=100 "
      "user\n";
  out += "element vertex " + std::to_string(graph.size()) + "\n";
  out += "property double x\nproperty double y\nproperty double z\n";
  out += "property double radius\nproperty int branch_type\n";
  out += "element edge " + std::to_string(graph.size() - 1) + "\n";
  out +=
      "property int vertex1\nproperty int vertex2\nproperty uchar edge_type\n";
  out += "end_header\n";
  for (const PlantNode& n : graph.nodes()) {
    const int type = static_cast<int>(n.branch_type);
    if (encoding == PlyEncoding::kAscii) {
      out += FormatDouble(n.position.x()) + " " + FormatDouble(n.position.y()) +
             " " + FormatDouble(n.position.z()) + " " + FormatDouble(n.radius) +
             " " + std::to_string(type) + "\n";
    } else {
      AppendLittleEndian(n.position.x(), &out);
      AppendLittleEndian(n.position.y(), &out);
      AppendLittleEndian(n.position.z(), &out);
      AppendLittleEndian(n.radius, &out);
      AppendLittleEndian(static_cast<int32_t>(type), &out);
    }
  }
  for (int i = 1; i < graph.size(); ++i) {
    const PlantNode& n = graph.node(i);
    const int edge_type = n.edge == EdgeType::kSuccessor ? 0 : 1;
    if (encoding == PlyEncoding::kAscii) {
      out += std::to_string(n.parent) + " " + std::to_string(i) + " " +
             std::to_string(edge_type) + "\n";
    } else {
      AppendLittleEndian(static_cast<int32_t>(n.parent), &out);
      AppendLittleEndian(static_cast<int32_t>(i), &out);
      AppendLittleEndian(static_cast<uint8_t>(edge_type), &out);
    }
  }
  *contents = std::move(out);
  return Status::Ok();
}

Status WritePlySkeleton(const std::string& path,
                        const PlantGraph& graph,
                        PlyEncoding encoding) {
  std::string contents;
  Status status = PlySkeletonToString(graph, encoding, &contents);
  if (!status.ok())
    return Status(status.code(), path + ": " + status.message());
  return WriteFileAtomically(
      path,
      [&](std::ostream& out) {
        out.write(contents.data(),
                  static_cast<std::streamsize>(contents.size()));
        return out ? Status::Ok() : Status::IoError(path + ": write failed");
      },
      /*binary=*/true);
}

Status ParsePlySkeleton(const std::string& contents,
                        const std::string& source_name,
                        PlantGraph* graph) {
  // ---- header
  size_t pos = 0;
  int line = 0;
  Format format = Format::kAscii;
  bool have_format = false;
  std::vector<Element> elements;
  bool ended = false;
  while (pos < contents.size()) {
    size_t end = contents.find('\n', pos);
    if (end == std::string::npos) end = contents.size();
    std::string text = contents.substr(pos, end - pos);
    pos = end + 1;
    ++line;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    std::istringstream in(text);
    std::vector<std::string> tokens;
    std::string t;
    while (in >> t) tokens.push_back(t);
    auto bad = [&](const std::string& why) {
      return Status::InvalidInput(FileLineMessage(source_name, line, why));
    };
    if (line == 1) {
      if (tokens.size() != 1 || tokens[0] != "ply")
        return bad("not a PLY file (no 'ply' line)");
      continue;
    }
    if (tokens.empty()) continue;
    const std::string& key = tokens[0];
    if (key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      if (tokens.size() != 3) return bad("bad format line");
      if (tokens[1] == "ascii") {
        format = Format::kAscii;
      } else if (tokens[1] == "binary_little_endian") {
        format = Format::kBinaryLittle;
      } else if (tokens[1] == "binary_big_endian") {
        format = Format::kBinaryBig;
      } else {
        return bad("unknown PLY format '" + tokens[1].substr(0, 32) + "'");
      }
      have_format = true;
    } else if (key == "element") {
      if (tokens.size() != 3) return bad("bad element line");
      Element e;
      e.name = tokens[1];
      e.header_line = line;
      const auto r = std::from_chars(
          tokens[2].data(), tokens[2].data() + tokens[2].size(), e.count);
      if (r.ec != std::errc() || r.ptr != tokens[2].data() + tokens[2].size() ||
          e.count < 0 || e.count > std::numeric_limits<int>::max()) {
        return bad("bad element count '" + tokens[2].substr(0, 32) + "'");
      }
      elements.push_back(e);
    } else if (key == "property") {
      if (elements.empty()) return bad("property before any element");
      Property p;
      if (tokens.size() == 5 && tokens[1] == "list") {
        p.is_list = true;
        if (!ParseScalarType(tokens[2], &p.count_type) ||
            !IsIntegral(p.count_type) || !ParseScalarType(tokens[3], &p.type)) {
          return bad("bad list property types");
        }
        p.name = tokens[4];
      } else if (tokens.size() == 3) {
        if (!ParseScalarType(tokens[1], &p.type)) {
          return bad("unknown property type '" + tokens[1].substr(0, 32) + "'");
        }
        p.name = tokens[2];
      } else {
        return bad("bad property line");
      }
      elements.back().properties.push_back(p);
    } else if (key == "end_header") {
      ended = true;
      break;
    } else {
      return bad("unknown header keyword '" + key.substr(0, 32) + "'");
    }
  }
  if (!ended)
    return Status::InvalidInput(source_name + ": PLY header has no end_header");
  if (!have_format)
    return Status::InvalidInput(source_name +
                                ": PLY header has no format line");

  const Element* vertex = nullptr;
  const Element* edge = nullptr;
  for (const Element& e : elements) {
    if (e.name == "vertex" && !vertex) vertex = &e;
    if (e.name == "edge" && !edge) edge = &e;
  }
  if (!vertex)
    return Status::InvalidInput(source_name + ": no 'element vertex'");
  const int ix = vertex->Find("x"), iy = vertex->Find("y"),
            iz = vertex->Find("z");
  if (ix < 0 || iy < 0 || iz < 0) {
    return Status::InvalidInput(FileLineMessage(
        source_name, vertex->header_line, "element vertex needs x, y and z"));
  }
  const int iradius = vertex->Find("radius");
  const int itype = vertex->Find("branch_type");
  int iv1 = -1, iv2 = -1, ilist = -1, iedge_type = -1;
  if (edge) {
    iv1 = edge->Find("vertex1");
    iv2 = edge->Find("vertex2");
    ilist = edge->Find("vertex_indices");
    iedge_type = edge->Find("edge_type");
    if ((iv1 < 0 || iv2 < 0) &&
        (ilist < 0 || !edge->properties[ilist].is_list)) {
      return Status::InvalidInput(FileLineMessage(
          source_name, edge->header_line,
          "element edge needs vertex1 and vertex2, or a list vertex_indices"));
    }
  }
  if (format != Format::kAscii) {
    // Cheap guard against absurd counts before allocating.
    for (const Element& e : elements) {
      size_t min_size = 0;
      for (const Property& p : e.properties)
        min_size += SizeOf(p.is_list ? p.count_type : p.type);
      if (min_size > 0 && static_cast<uint64_t>(e.count) >
                              (contents.size() - pos) / min_size + 1) {
        return Status::InvalidInput(source_name + ": element '" + e.name +
                                    "' count larger than the file");
      }
    }
  }

  // ---- data
  const int n = static_cast<int>(vertex->count);
  std::vector<Eigen::Vector3d> positions;
  std::vector<double> radii;
  std::vector<double> types;
  std::vector<std::pair<int, int>> edges;
  std::vector<int> edge_types;
  DataReader reader(contents, pos, line, format, source_name);
  Row row;
  for (const Element& e : elements) {
    for (int64_t r = 0; r < e.count; ++r) {
      Status s = reader.ReadRow(e, &row);
      if (!s.ok()) return s;
      if (&e == vertex) {
        Eigen::Vector3d p(row.scalars[ix], row.scalars[iy], row.scalars[iz]);
        if (!p.allFinite()) {
          return Status::InvalidInput(source_name + ": vertex " +
                                      std::to_string(r) +
                                      " has a non-finite position");
        }
        positions.push_back(p);
        const double radius = iradius >= 0 ? row.scalars[iradius] : 0.0;
        if (!std::isfinite(radius) || radius < 0) {
          return Status::InvalidInput(source_name + ": vertex " +
                                      std::to_string(r) + " has radius " +
                                      FormatDouble(radius) + " (must be >= 0)");
        }
        radii.push_back(radius);
        if (itype >= 0) {
          const double t = row.scalars[itype];
          if (!IsValidBranchTypeValue(t)) {
            return Status::InvalidInput(
                source_name + ": vertex " + std::to_string(r) +
                " has an unknown branch_type " + FormatDouble(t));
          }
          types.push_back(t);
        }
      } else if (&e == edge) {
        double a, b;
        if (iv1 >= 0 && iv2 >= 0) {
          a = row.scalars[iv1];
          b = row.scalars[iv2];
        } else {
          if (row.lists[ilist].size() != 2) {
            return Status::InvalidInput(source_name + ": edge " +
                                        std::to_string(r) +
                                        " does not have 2 vertices");
          }
          a = row.lists[ilist][0];
          b = row.lists[ilist][1];
        }
        if (!(a >= 0 && a < n && b >= 0 && b < n) || a != std::floor(a) ||
            b != std::floor(b) || a == b) {
          return Status::InvalidInput(
              source_name + ": edge " + std::to_string(r) +
              " has bad vertex indices " + FormatDouble(a) + " " +
              FormatDouble(b) + " (" + std::to_string(n) + " vertices)");
        }
        edges.emplace_back(static_cast<int>(a), static_cast<int>(b));
        int et = -1;
        if (iedge_type >= 0) {
          const double v = row.scalars[iedge_type];
          if (v != 0 && v != 1) {
            return Status::InvalidInput(source_name + ": edge " +
                                        std::to_string(r) + " has edge_type " +
                                        FormatDouble(v) +
                                        " (0 successor or 1 branch)");
          }
          et = static_cast<int>(v);
        }
        edge_types.push_back(et);
      }
    }
  }

  // ---- tree
  if (n == 0) return Status::InvalidInput(source_name + ": no vertices");
  std::vector<int> parent(n, -1), parent_edge(n, -1);
  std::vector<std::vector<int>> children(n);
  for (size_t k = 0; k < edges.size(); ++k) {
    const auto [a, b] = edges[k];
    if (parent[b] >= 0) {
      return Status::InvalidInput(
          source_name + ": vertex " + std::to_string(b) + " has two parents (" +
          std::to_string(parent[b]) + " and " + std::to_string(a) +
          "); a skeleton is a tree");
    }
    parent[b] = a;
    parent_edge[b] = static_cast<int>(k);
    children[a].push_back(b);
  }
  int root = -1;
  for (int i = 0; i < n; ++i) {
    if (parent[i] < 0) {
      if (root >= 0) {
        return Status::InvalidInput(
            source_name + ": vertices " + std::to_string(root) + " and " +
            std::to_string(i) +
            " both have no parent; a skeleton has one root");
      }
      root = i;
    }
  }
  if (root < 0)
    return Status::InvalidInput(source_name +
                                ": the edges form a cycle (no root)");
  // Edge types: explicit, or the first edge out of a vertex is its successor.
  std::vector<EdgeType> edge_of(n, EdgeType::kSuccessor);
  for (int a = 0; a < n; ++a) {
    int successors = 0;
    for (size_t c = 0; c < children[a].size(); ++c) {
      const int b = children[a][c];
      const int et = edge_types[parent_edge[b]];
      const bool successor = et >= 0 ? et == 0 : c == 0;
      edge_of[b] = successor ? EdgeType::kSuccessor : EdgeType::kBranch;
      if (successor && ++successors > 1) {
        return Status::InvalidInput(source_name + ": vertex " +
                                    std::to_string(a) +
                                    " has two successor edges");
      }
    }
  }
  // Keep the file's order when it is parent-first, else renumber depth-first.
  std::vector<int> order;
  bool topological = root == 0;
  for (int i = 0; i < n && topological; ++i) topological = parent[i] < i;
  if (topological) {
    for (int i = 0; i < n; ++i) order.push_back(i);
  } else {
    std::vector<int> stack = {root};
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      order.push_back(v);
      for (auto it = children[v].rbegin(); it != children[v].rend(); ++it)
        stack.push_back(*it);
    }
    if (static_cast<int>(order.size()) != n) {
      return Status::InvalidInput(
          source_name +
          ": the edges do not connect every vertex to the root "
          "(a cycle or a separate piece)");
    }
  }
  std::vector<int> new_index(n, -1);
  PlantGraph out;
  for (int v : order) {
    const BranchType type =
        itype >= 0 ? static_cast<BranchType>(static_cast<int>(types[v]))
                   : BranchType::kTrunk;
    if (v == root) {
      new_index[v] = out.AddRoot(positions[v], radii[v], type);
    } else {
      new_index[v] = out.AddNode(new_index[parent[v]], edge_of[v], positions[v],
                                 radii[v], type);
    }
  }
  if (itype < 0) {
    const std::vector<int> orders = out.BranchOrders();
    for (int i = 0; i < out.size(); ++i) {
      out.mutable_node(i).branch_type = DefaultBranchTypeForOrder(orders[i]);
    }
  }
  *graph = std::move(out);
  return Status::Ok();
}

Status ReadPlySkeleton(const std::string& path, PlantGraph* graph) {
  std::string contents;
  Status status = ReadFileToString(path, &contents);
  if (!status.ok()) return status;
  return ParsePlySkeleton(contents, path, graph);
}

}  // namespace plantkit
