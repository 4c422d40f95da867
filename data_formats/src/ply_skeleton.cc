#include "plantkit/data_formats/ply_skeleton.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <limits>
#include <vector>

#include "plantkit/data_formats/atomic_file.h"
#include "ply_reader_internal.h"

namespace plantkit {
namespace {

// The organ_type codes of the file (0 = leaf ... 6 = other), fixed by the
// format and independent of OrganType's values.
constexpr OrganType kOrganCodes[] = {
    OrganType::kLeaf,   OrganType::kLeaflet, OrganType::kBud,
    OrganType::kFlower, OrganType::kFruit,   OrganType::kInflorescence,
    OrganType::kOther};

int OrganTypeCode(OrganType type) {
  for (size_t c = 0; c < std::size(kOrganCodes); ++c) {
    if (kOrganCodes[c] == type) return static_cast<int>(c);
  }
  return 6;  // scene-only tags never reach a PlantGraph organ
}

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

using internal::PlyElement;
using internal::PlyElementData;
using internal::PlyHeader;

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
  {
    // The unit the plant was read in (ReadPlant's root features), which PLY
    // cannot carry as a property.
    const auto& f = graph.node(0).features;
    const auto unit = f.find("source_units");
    if (unit != f.end()) {
      std::string text = unit->second;
      const auto from = f.find("source_units_from");
      if (from != f.end()) text += " (" + from->second + ")";
      for (char& c : text) {
        if (c == '\n' || c == '\r') c = ' ';
      }
      out += "comment source_units " + text + "\n";
    }
  }
  out += "element vertex " + std::to_string(graph.size()) + "\n";
  out += "property double x\nproperty double y\nproperty double z\n";
  out += "property double radius\nproperty int branch_type\n";
  out += "element edge " + std::to_string(graph.size() - 1) + "\n";
  out +=
      "property int vertex1\nproperty int vertex2\nproperty uchar edge_type\n";
  const std::vector<OrganId> organs = graph.organ_ids();
  if (!organs.empty()) {
    // Only when there are organs, so a plain skeleton is written as before.
    out += "element organ " + std::to_string(organs.size()) + "\n";
    out += "property int vertex\nproperty uchar organ_type\n";
    out += "property double x\nproperty double y\nproperty double z\n";
    out +=
        "property double qw\nproperty double qx\nproperty double qy\n"
        "property double qz\n";
    out += "property double length\nproperty double width\n";
  }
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
  for (OrganId id : organs) {
    const Organ& o = graph.organ(id);
    const double values[] = {
        o.position.x(),    o.position.y(),    o.position.z(),
        o.orientation.w(), o.orientation.x(), o.orientation.y(),
        o.orientation.z(), o.length,          o.width};
    const int vertex = graph.index_of(o.node);
    const int type = OrganTypeCode(o.type);
    if (encoding == PlyEncoding::kAscii) {
      out += std::to_string(vertex) + " " + std::to_string(type);
      for (double v : values) out += " " + FormatDouble(v);
      out += "\n";
    } else {
      AppendLittleEndian(static_cast<int32_t>(vertex), &out);
      AppendLittleEndian(static_cast<uint8_t>(type), &out);
      for (double v : values) AppendLittleEndian(v, &out);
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
  PlyHeader header;
  Status header_status =
      internal::ParsePlyHeader(contents, source_name, &header);
  if (!header_status.ok()) return header_status;
  const std::vector<PlyElement>& elements = header.elements;
  for (const PlyElement& e : elements) {
    if (e.count > std::numeric_limits<int>::max()) {
      return Status::InvalidInput(FileLineMessage(
          source_name, e.header_line,
          "bad element count '" + std::to_string(e.count) + "'"));
    }
  }

  const PlyElement* vertex = nullptr;
  const PlyElement* edge = nullptr;
  const PlyElement* organ = nullptr;
  for (const PlyElement& e : elements) {
    if (e.name == "vertex" && !vertex) vertex = &e;
    if (e.name == "edge" && !edge) edge = &e;
    if (e.name == "organ" && !organ) organ = &e;
  }
  static const char* const kOrganProperties[] = {
      "vertex", "organ_type", "x",  "y",      "z",    "qw",
      "qx",     "qy",         "qz", "length", "width"};
  int organ_column[11];
  if (organ) {
    for (int k = 0; k < 11; ++k) {
      organ_column[k] = organ->Find(kOrganProperties[k]);
      if (organ_column[k] < 0 || organ->properties[organ_column[k]].is_list) {
        return Status::InvalidInput(
            FileLineMessage(source_name, organ->header_line,
                            std::string("element organ needs the property ") +
                                kOrganProperties[k]));
      }
    }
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
  // ---- data
  const int n = static_cast<int>(vertex->count);
  std::vector<Eigen::Vector3d> positions;
  std::vector<double> radii;
  std::vector<double> types;
  std::vector<std::pair<int, int>> edges;
  std::vector<int> edge_types;
  std::vector<std::pair<int, Organ>> organ_records;  // file vertex, organ
  internal::PlyBodyDecoder decoder(contents, header, source_name);
  PlyElementData data;
  for (const PlyElement& e : elements) {
    const bool keep = &e == vertex || &e == edge || &e == organ;
    Status s = decoder.Decode(e, keep ? &data : nullptr);
    if (!s.ok()) return s;
    if (!keep) continue;
    const auto& c = data.columns;
    for (int64_t r = 0; r < e.count; ++r) {
      if (&e == organ) {
        double v[11];
        for (int k = 0; k < 11; ++k) v[k] = c[organ_column[k]][r];
        const std::string where = source_name + ": organ " + std::to_string(r);
        if (!(v[0] >= 0 && v[0] < static_cast<double>(vertex->count)) ||
            v[0] != std::floor(v[0])) {
          return Status::InvalidInput(where + " has a bad vertex index " +
                                      FormatDouble(v[0]));
        }
        if (!(v[1] >= 0 &&
              v[1] < static_cast<double>(std::size(kOrganCodes))) ||
            v[1] != std::floor(v[1])) {
          return Status::InvalidInput(where + " has an unknown organ_type " +
                                      FormatDouble(v[1]));
        }
        Organ o;
        o.type = kOrganCodes[static_cast<int>(v[1])];
        o.position = Eigen::Vector3d(v[2], v[3], v[4]);
        o.orientation = Eigen::Quaterniond(v[5], v[6], v[7], v[8]);
        o.length = v[9];
        o.width = v[10];
        bool finite = o.position.allFinite() &&
                      o.orientation.coeffs().allFinite() &&
                      std::isfinite(o.length) && std::isfinite(o.width);
        if (!finite || o.length < 0 || o.width < 0 ||
            std::abs(o.orientation.norm() - 1.0) > 1e-6) {
          return Status::InvalidInput(
              where +
              " has a non-finite value, a negative size or a non-unit "
              "quaternion");
        }
        organ_records.emplace_back(static_cast<int>(v[0]), o);
        continue;
      }
      if (&e == vertex) {
        Eigen::Vector3d p(c[ix][r], c[iy][r], c[iz][r]);
        if (!p.allFinite()) {
          return Status::InvalidInput(source_name + ": vertex " +
                                      std::to_string(r) +
                                      " has a non-finite position");
        }
        positions.push_back(p);
        const double radius = iradius >= 0 ? c[iradius][r] : 0.0;
        if (!std::isfinite(radius) || radius < 0) {
          return Status::InvalidInput(source_name + ": vertex " +
                                      std::to_string(r) + " has radius " +
                                      FormatDouble(radius) + " (must be >= 0)");
        }
        radii.push_back(radius);
        if (itype >= 0) {
          const double t = c[itype][r];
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
          a = c[iv1][r];
          b = c[iv2][r];
        } else {
          const int64_t begin = data.list_offsets[ilist][r];
          if (data.list_offsets[ilist][r + 1] - begin != 2) {
            return Status::InvalidInput(source_name + ": edge " +
                                        std::to_string(r) +
                                        " does not have 2 vertices");
          }
          a = data.list_values[ilist][begin];
          b = data.list_values[ilist][begin + 1];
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
          const double v = c[iedge_type][r];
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
  for (auto& [v, o] : organ_records) {
    o.node = out.id_of(new_index[v]);
    out.AddOrgan(o);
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
