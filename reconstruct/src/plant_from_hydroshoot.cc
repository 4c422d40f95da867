#include "plantkit/reconstruct/plant_from_hydroshoot.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <optional>
#include <string_view>
#include <vector>

#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/data_formats/text_scan.h"

namespace plantkit {
namespace {

constexpr double kCm = 0.01;  // the file's unit, in metres

using text::Lower;
using text::Trim;

std::vector<std::string_view> Split(std::string_view line, char sep) {
  std::vector<std::string_view> out;
  size_t start = 0;
  while (true) {
    const size_t k = line.find(sep, start);
    out.push_back(
        Trim(line.substr(start, k == std::string_view::npos ? k : k - start)));
    if (k == std::string_view::npos) break;
    start = k + 1;
  }
  return out;
}

bool ParseDouble(std::string_view s, double* v) {
  return text::ParseFiniteDouble(s, v);
}

std::string Vec(const Eigen::Vector3d& v) {
  char buf[96];
  std::snprintf(buf, sizeof(buf), "%.17g %.17g %.17g", v.x(), v.y(), v.z());
  return buf;
}

struct LeafRows {
  NodeId node;
  int line = 0;
  Eigen::Vector3d petiole_tip = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector3d> lobes[5];
};

Status FinishLeaf(const LeafRows& rows,
                  const std::string& source_name,
                  PlantGraph* graph) {
  for (int k = 0; k < 5; ++k) {
    if (!rows.lobes[k]) {
      return Status::InvalidInput(FileLineMessage(
          source_name, rows.line,
          "leaf without its lobe tip F" + std::to_string(k + 1) +
              " (a p row is followed by F1..F5)"));
    }
  }
  const Eigen::Vector3d base = rows.petiole_tip;
  const Eigen::Vector3d tip = *rows.lobes[2];
  const Eigen::Vector3d midrib = tip - base;
  const double length = midrib.norm();
  if (!(length > 0.0)) {
    return Status::InvalidInput(FileLineMessage(
        source_name, rows.line,
        "leaf with a midrib of zero length (F3 on the petiole tip)"));
  }
  const Eigen::Vector3d axis = midrib / length;
  // Width: lobe tips projected on the plane perpendicular to the midrib.
  double width = 0.0;
  int widest = 0;
  double farthest = -1.0;
  for (int a = 0; a < 5; ++a) {
    const Eigen::Vector3d pa = *rows.lobes[a] - base;
    const Eigen::Vector3d qa = pa - pa.dot(axis) * axis;
    if (qa.norm() > farthest) {
      farthest = qa.norm();
      widest = a;
    }
    for (int b = a + 1; b < 5; ++b) {
      const Eigen::Vector3d pb = *rows.lobes[b] - base;
      const Eigen::Vector3d qb = pb - pb.dot(axis) * axis;
      width = std::max(width, (qa - qb).norm());
    }
  }
  Organ leaf;
  leaf.type = OrganType::kLeaf;
  leaf.node = rows.node;
  leaf.position = base;
  leaf.tip = tip;
  leaf.width_point = *rows.lobes[widest];
  leaf.length = length;
  leaf.width = width;
  leaf.size_source = ValueSource::kMeasured;
  leaf.inclination = std::asin(std::clamp(axis.z(), -1.0, 1.0));
  leaf.azimuth = std::atan2(axis.y(), axis.x());
  Eigen::Vector3d normal = axis.cross(*rows.lobes[4] - *rows.lobes[0]);
  if (normal.norm() > 1e-12 * length * length) {
    normal.normalize();
    if (normal.z() < 0.0) normal = -normal;
    leaf.normal = normal;
    const Eigen::Vector3d y = normal.cross(axis);
    Eigen::Matrix3d frame;
    frame << axis, y, normal;
    leaf.orientation = Eigen::Quaterniond(frame);
    leaf.pose_source = ValueSource::kMeasured;
  }
  leaf.features["petiole_base"] = Vec(graph->node(rows.node).position);
  for (int k = 0; k < 5; ++k) {
    leaf.features["F" + std::to_string(k + 1)] = Vec(*rows.lobes[k]);
  }
  graph->AddOrgan(leaf);
  return Status::Ok();
}

}  // namespace

bool LooksLikeHydroShootCsv(const std::string& text) {
  std::string_view head(text);
  if (head.substr(0, 3) == "\xEF\xBB\xBF") head.remove_prefix(3);
  head = head.substr(0, head.find('\n'));
  return Lower(head).rfind("plant;tronc;elmnt;sar;ram;rang", 0) == 0 ||
         Lower(head).rfind("plant,tronc,elmnt,sar,ram,rang", 0) == 0;
}

Status ParseHydroShootCsv(const std::string& text,
                          const std::string& source_name,
                          const PlantFromHydroShootOptions& options,
                          PlantGraph* graph) {
  text::LineScanner lines(text);
  int line_number = 0;
  auto next_line = [&](std::string_view* line) {
    const bool ok = lines.Next(line);
    line_number = lines.line_number();
    return ok;
  };
  std::string_view header_line;
  if (!next_line(&header_line)) {
    return Status::InvalidInput(source_name + ": empty file");
  }
  const char sep = header_line.find(';') != std::string_view::npos ? ';' : ',';
  const std::vector<std::string_view> header = Split(header_line, sep);
  std::map<std::string, int> column;
  for (size_t c = 0; c < header.size(); ++c)
    column[Lower(header[c])] = static_cast<int>(c);
  const char* const kNames[] = {"plant", "tronc", "elmnt", "sar",  "ram",
                                "rang",  "xabs",  "yabs",  "zabs", "diam"};
  int col[10];
  for (int k = 0; k < 10; ++k) {
    const auto it = column.find(kNames[k]);
    if (it == column.end() && k < 9) {
      return Status::InvalidInput(
          FileLineMessage(source_name, 1,
                          std::string("no column '") + kNames[k] +
                              "' (a HydroShoot file has Plant;TRONC;ELMNT;SAR;"
                              "RAM;RANG;Xabs;Yabs;Zabs;DIAM)"));
    }
    col[k] = it == column.end() ? -1 : it->second;
  }
  PlantGraph out;
  std::string plant = options.plant;
  std::map<std::string, NodeId> last_element;           // ELMNT -> its last row
  NodeId last_trunk;                                    // last element row
  std::map<std::string, NodeId> cane;                   // ELMNT/SAR -> cane row
  std::map<std::string, std::pair<NodeId, int>> shoot;  // key -> tip, rank
  NodeId last_node;
  std::optional<LeafRows> leaf;
  std::string_view line;
  while (next_line(&line)) {
    if (Trim(line).empty()) continue;
    const std::vector<std::string_view> cells = Split(line, sep);
    auto cell = [&](int k) {
      return col[k] >= 0 && col[k] < static_cast<int>(cells.size())
                 ? cells[col[k]]
                 : std::string_view();
    };
    auto bad = [&](const std::string& why) {
      return Status::InvalidInput(
          FileLineMessage(source_name, line_number, why));
    };
    const std::string this_plant(cell(0));
    if (plant.empty()) plant = this_plant;
    if (this_plant != plant) {
      if (!options.plant.empty()) continue;
      return bad("a second plant '" + this_plant + "' (the file's first is '" +
                 plant + "'; choose one)");
    }
    Eigen::Vector3d p;
    for (int k = 0; k < 3; ++k) {
      if (!ParseDouble(cell(6 + k), &p[k])) {
        return bad(std::string("column ") + std::string(header[col[6 + k]]) +
                   ": '" + std::string(cell(6 + k)) +
                   "' is not a finite number");
      }
    }
    p *= kCm;
    const std::string ram = Lower(cell(4));
    if (ram == "p" ||
        (ram.size() == 2 && ram[0] == 'f' && ram[1] >= '1' && ram[1] <= '5')) {
      if (ram == "p") {
        if (leaf) {
          Status s = FinishLeaf(*leaf, source_name, &out);
          if (!s.ok()) return s;
        }
        if (!last_node.valid()) return bad("a leaf (p row) before any node");
        leaf = LeafRows();
        leaf->node = last_node;
        leaf->line = line_number;
        leaf->petiole_tip = p;
      } else {
        if (!leaf)
          return bad("lobe tip " + std::string(cell(4)) +
                     " without its petiole tip (p row)");
        const int k = ram[1] - '1';
        if (leaf->lobes[k])
          return bad("lobe tip " + std::string(cell(4)) +
                     " twice for one leaf");
        leaf->lobes[k] = p;
      }
      continue;
    }
    if (leaf) {
      Status s = FinishLeaf(*leaf, source_name, &out);
      if (!s.ok()) return s;
      leaf.reset();
    }
    PlantNode data;
    data.position = p;
    double diam = 0.0;
    if (col[9] >= 0 && !cell(9).empty()) {
      if (!ParseDouble(cell(9), &diam) || diam < 0.0)
        return bad("DIAM '" + std::string(cell(9)) + "' is not a number >= 0");
    }
    data.radius = 0.5 * diam * kCm;
    if (data.radius > 0.0) data.radius_source = ValueSource::kMeasured;
    data.features["hydroshoot_line"] = std::to_string(line_number);
    const std::string tronc = Lower(cell(1));
    const std::string elmnt(cell(2));
    const std::string sar(cell(3));
    double rang_value = 0.0;
    if (!ParseDouble(cell(5), &rang_value) || rang_value < 0 ||
        rang_value != std::floor(rang_value) || rang_value > 1e6)
      return bad("RANG '" + std::string(cell(5)) +
                 "' is not a rank (0, 1, ...)");
    const int rang = static_cast<int>(rang_value);
    if (tronc == "base") {
      if (!out.empty()) return bad("a second base row");
      data.branch_type = BranchType::kTrunk;
      last_node = last_trunk =
          out.AddNode(NodeId(), EdgeType::kSuccessor, data).added[0];
      continue;
    }
    if (out.empty()) return bad("a node before the base row");
    const bool is_shoot = ram != "0" && !ram.empty();
    const bool is_cane = !is_shoot && sar != "0" && !sar.empty();
    if (!is_shoot && !is_cane) {  // a trunk or arm element
      data.label = "ELMNT" + elmnt;
      data.branch_type = BranchType::kTrunk;
      const EdgeType edge = out.successor(last_trunk).valid()
                                ? EdgeType::kBranch
                                : EdgeType::kSuccessor;
      last_node = last_trunk = out.AddNode(last_trunk, edge, data).added[0];
      last_element[elmnt] = last_trunk;
      continue;
    }
    const std::string cane_key = elmnt + "/" + sar;
    if (is_cane) {
      const auto it = last_element.find(elmnt);
      if (it == last_element.end())
        return bad("cane on element '" + elmnt + "' before that element");
      data.label = "SAR" + sar;
      data.branch_type = BranchType::kMainBranch;
      last_node = cane[cane_key] =
          out.AddNode(it->second, EdgeType::kBranch, data).added[0];
      continue;
    }
    const std::string shoot_key = cane_key + "/" + ram;
    data.label = "RAM" + ram + "." + std::to_string(rang);
    data.branch_type = BranchType::kShoot;
    data.features["rank_from_base"] = std::to_string(rang);
    const auto it = shoot.find(shoot_key);
    if (it == shoot.end()) {
      const auto c = cane.find(cane_key);
      if (c == cane.end())
        return bad("shoot " + ram + " before its cane " + sar);
      if (rang != 0)
        return bad("shoot " + ram + " starts at RANG " + std::to_string(rang) +
                   " (expected 0)");
      last_node = out.AddNode(c->second, EdgeType::kBranch, data).added[0];
      shoot[shoot_key] = {last_node, 0};
    } else {
      if (rang != it->second.second + 1)
        return bad("shoot " + ram + ": RANG " + std::to_string(rang) +
                   " after " + std::to_string(it->second.second) +
                   " (ranks follow each other)");
      last_node =
          out.AddNode(it->second.first, EdgeType::kSuccessor, data).added[0];
      it->second = {last_node, rang};
    }
  }
  if (leaf) {
    Status s = FinishLeaf(*leaf, source_name, &out);
    if (!s.ok()) return s;
  }
  if (out.empty()) return Status::InvalidInput(source_name + ": no base row");
  *graph = std::move(out);
  return Status::Ok();
}

Status ReadHydroShootCsv(const std::string& path,
                         const PlantFromHydroShootOptions& options,
                         PlantGraph* graph) {
  std::string text;
  Status status = ReadFileToString(path, &text);
  if (!status.ok()) return status;
  return ParseHydroShootCsv(text, path, options, graph);
}

}  // namespace plantkit
