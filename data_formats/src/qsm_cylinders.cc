#include "plantkit/data_formats/qsm_cylinders.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <ostream>

#include "plantkit/data_formats/atomic_file.h"

namespace plantkit {
namespace {

constexpr int kMaxCylinders = 50000000;

std::string Lower(std::string s) {
  for (char& c : s)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string Trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

// Splits on blanks, tabs, commas or semicolons.
std::vector<std::string> Fields(const std::string& line, bool csv) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    const bool sep = csv ? (c == ',' || c == ';')
                         : (c == ' ' || c == '\t' || c == ',' || c == ';');
    if (sep) {
      if (csv || !cur.empty()) out.push_back(Trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (csv || !Trim(cur).empty()) out.push_back(Trim(cur));
  return out;
}

bool ToDouble(const std::string& s, double* v) {
  if (s.empty()) return false;
  const char* b = s.data() + (s[0] == '+' ? 1 : 0);
  const auto r = std::from_chars(b, s.data() + s.size(), *v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() &&
         std::isfinite(*v);
}

bool ToIndex(double v, int* i) {
  if (!(v >= -1e9 && v <= 1e9) || v != std::floor(v)) return false;
  *i = static_cast<int>(v);
  return true;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  size_t pos = 0;
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) pos = 3;
  while (pos <= text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
    pos = end + 1;
  }
  return lines;
}

// TreeQSM 2.3 text (aRchi's Tree_1_TreeQSM.txt; read_QSM's "old format"):
// 15 columns radius, length, start, axis, parent, extension, added (0 or 1),
// UnmodRadius [m], branch, BranchOrder, PositionInBranch. TreeQSM 2.4 puts
// branch, order and position right after the extension. A 15-column row is
// 2.3 when its 11th number is 0 or 1 and its 12th (UnmodRadius) is not an
// integer; the first data row decides for the file.
bool IsTreeQsm23Row(const double* v, size_t n) {
  return n == 15 && (v[10] == 0 || v[10] == 1) && v[11] != std::floor(v[11]) &&
         v[12] == std::floor(v[12]) && v[13] == std::floor(v[13]) &&
         v[14] == std::floor(v[14]);
}

Status ParseTreeQsm(const std::vector<std::string>& lines,
                    const std::string& src,
                    std::vector<QsmCylinder>* out) {
  std::vector<QsmCylinder> cyl;
  bool v23 = false;  // the TreeQSM 2.3 column order
  for (size_t ln = 0; ln < lines.size(); ++ln) {
    const std::string line = Trim(lines[ln]);
    if (line.empty() || line[0] == '#' || line[0] == '%') continue;
    if (std::isalpha(static_cast<unsigned char>(line[0]))) {
      if (!cyl.empty()) {
        return Status::InvalidInput(FileLineMessage(
            src, static_cast<int>(ln + 1), "text after the first cylinder"));
      }
      continue;  // the header line
    }
    const std::vector<std::string> f = Fields(line, false);
    if (f.size() < 14 || f.size() > 17) {
      return Status::InvalidInput(FileLineMessage(
          src, static_cast<int>(ln + 1),
          "expected 14 to 17 numbers (TreeQSM cylinder row), got " +
              std::to_string(f.size())));
    }
    double v[17];
    for (size_t k = 0; k < f.size(); ++k) {
      if (!ToDouble(f[k], &v[k])) {
        return Status::InvalidInput(
            FileLineMessage(src, static_cast<int>(ln + 1),
                            "column " + std::to_string(k + 1) + ": '" + f[k] +
                                "' is not a finite number"));
      }
    }
    if (cyl.empty()) v23 = IsTreeQsm23Row(v, f.size());
    if (v23 && f.size() != 15) {
      return Status::InvalidInput(FileLineMessage(
          src, static_cast<int>(ln + 1),
          "expected 15 numbers like the first row (TreeQSM 2.3 columns), "
          "got " + std::to_string(f.size())));
    }
    QsmCylinder c;
    c.radius = v[0];
    c.length = v[1];
    c.start = Eigen::Vector3d(v[2], v[3], v[4]);
    c.axis = Eigen::Vector3d(v[5], v[6], v[7]);
    int parent, ext, branch, order, pos;
    const int at = v23 ? 12 : 10;  // branch, order, position_in_branch
    if (!ToIndex(v[8], &parent) || !ToIndex(v[9], &ext) ||
        !ToIndex(v[at], &branch) || !ToIndex(v[at + 1], &order) ||
        !ToIndex(v[at + 2], &pos) || parent < 0 || ext < 0 || branch < 0 ||
        order < 0 || pos < 0) {
      return Status::InvalidInput(FileLineMessage(
          src, static_cast<int>(ln + 1),
          std::string("parent, extension, branch, branch_order and "
                      "position_in_branch (columns 9, 10, ") +
              (v23 ? "13, 14, 15 in TreeQSM 2.3 order" : "11, 12, 13") +
              ") must be non-negative integers"));
    }
    if (!(c.radius >= 0) || !(c.length >= 0) || !(c.axis.norm() > 0)) {
      return Status::InvalidInput(FileLineMessage(
          src, static_cast<int>(ln + 1),
          "radius and length must be >= 0 and the axis non-zero"));
    }
    c.axis.normalize();
    c.parent = parent - 1;
    c.extension = ext - 1;
    c.branch = std::max(0, branch - 1);
    c.order = order;
    c.position_in_branch = std::max(0, pos - 1);
    cyl.push_back(c);
    if (cyl.size() > static_cast<size_t>(kMaxCylinders)) {
      return Status::InvalidInput(src + ": more than " +
                                  std::to_string(kMaxCylinders) + " cylinders");
    }
  }
  for (size_t i = 0; i < cyl.size(); ++i) {
    if (cyl[i].parent >= static_cast<int>(cyl.size()) ||
        cyl[i].extension >= static_cast<int>(cyl.size()) ||
        cyl[i].parent == static_cast<int>(i)) {
      return Status::InvalidInput(src + ": cylinder " + std::to_string(i + 1) +
                                  ": parent or extension out of range");
    }
  }
  *out = std::move(cyl);
  return Status::Ok();
}

Status ParseSimpleForest(const std::vector<std::string>& lines,
                         const std::string& src,
                         std::vector<QsmCylinder>* out) {
  const std::vector<std::string> head = Fields(lines[0], true);
  std::map<std::string, int> col;
  for (size_t k = 0; k < head.size(); ++k)
    col[Lower(head[k])] = static_cast<int>(k);
  for (const char* need : {"id", "parentid", "startx", "starty", "startz",
                           "endx", "endy", "endz", "radius"}) {
    if (!col.count(need)) {
      return Status::InvalidInput(FileLineMessage(
          src, 1, std::string("missing column '") + need + "'"));
    }
  }
  const auto get = [&](const std::vector<std::string>& f, const char* name,
                       double* v) {
    auto it = col.find(name);
    return it != col.end() && it->second < static_cast<int>(f.size()) &&
           ToDouble(f[it->second], v);
  };
  struct Row {
    int id, parent;
    QsmCylinder c;
    double branch_id;
  };
  std::vector<Row> rows;
  std::map<int, int> index_of;
  for (size_t ln = 1; ln < lines.size(); ++ln) {
    if (Trim(lines[ln]).empty()) continue;
    const std::vector<std::string> f = Fields(lines[ln], true);
    double id, parent, sx, sy, sz, ex, ey, ez, r;
    if (!get(f, "id", &id) || !get(f, "parentid", &parent) ||
        !get(f, "startx", &sx) || !get(f, "starty", &sy) ||
        !get(f, "startz", &sz) || !get(f, "endx", &ex) ||
        !get(f, "endy", &ey) || !get(f, "endz", &ez) || !get(f, "radius", &r)) {
      return Status::InvalidInput(FileLineMessage(
          src, static_cast<int>(ln + 1),
          "ID, parentID, start, end and radius must be finite numbers"));
    }
    Row row;
    if (!ToIndex(id, &row.id) || !ToIndex(parent, &row.parent) || row.id < 0 ||
        !(r >= 0)) {
      return Status::InvalidInput(
          FileLineMessage(src, static_cast<int>(ln + 1),
                          "ID must be a non-negative integer, parentID an "
                          "integer, radius >= 0"));
    }
    const Eigen::Vector3d s(sx, sy, sz), e(ex, ey, ez);
    row.c.radius = r;
    row.c.start = s;
    row.c.length = (e - s).norm();
    row.c.axis = row.c.length > 0 ? Eigen::Vector3d((e - s) / row.c.length)
                                  : Eigen::Vector3d::UnitZ();
    double order = 0, branch = 0;
    get(f, "branchorder", &order);
    get(f, "branchid", &branch);
    row.c.order = ToIndex(order, &row.c.order) ? std::max(0, row.c.order) : 0;
    row.branch_id = branch;
    if (index_of.count(row.id)) {
      return Status::InvalidInput(
          FileLineMessage(src, static_cast<int>(ln + 1),
                          "duplicate ID " + std::to_string(row.id)));
    }
    index_of[row.id] = static_cast<int>(rows.size());
    rows.push_back(row);
    if (rows.size() > static_cast<size_t>(kMaxCylinders)) {
      return Status::InvalidInput(src + ": too many cylinders");
    }
  }
  std::vector<QsmCylinder> cyl;
  std::map<double, int> branch_index;
  for (const Row& row : rows) {
    QsmCylinder c = row.c;
    if (row.parent >= 0) {
      auto it = index_of.find(row.parent);
      if (it == index_of.end()) {
        return Status::InvalidInput(src + ": cylinder ID " +
                                    std::to_string(row.id) + ": parentID " +
                                    std::to_string(row.parent) + " not found");
      }
      c.parent = it->second;
    }
    auto b = branch_index.emplace(row.branch_id,
                                  static_cast<int>(branch_index.size()));
    c.branch = b.first->second;
    cyl.push_back(c);
  }
  // Extension: the child on the same branch.
  for (size_t i = 0; i < cyl.size(); ++i) {
    const int p = cyl[i].parent;
    if (p >= 0 && cyl[p].extension < 0 && cyl[p].branch == cyl[i].branch) {
      cyl[p].extension = static_cast<int>(i);
    }
  }
  *out = std::move(cyl);
  return Status::Ok();
}

}  // namespace

std::vector<QsmCylinder> CylindersFromPlantGraph(
    const PlantGraph& graph, const Eigen::Vector3d& origin) {
  std::vector<QsmCylinder> out;
  if (graph.size() < 2) return out;
  const std::vector<Axis> axes = graph.Axes();
  std::vector<int> cylinder_of(graph.size(), -1);  // cylinder ending at a node
  for (int i = 1; i < graph.size(); ++i) {
    cylinder_of[i] = i - 1;
  }
  std::vector<int> axis_of = graph.AxisOfNodes();
  std::vector<int> pos(graph.size(), 0);
  for (const Axis& a : axes) {
    int k = 0;
    for (int n : a.nodes) {
      if (n > 0) pos[n] = k++;
    }
  }
  for (int i = 1; i < graph.size(); ++i) {
    const PlantNode& n = graph.node(i);
    const PlantNode& p = graph.node(n.parent);
    QsmCylinder c;
    const Eigen::Vector3d d = n.position - p.position;
    c.length = d.norm();
    c.axis =
        c.length > 0 ? Eigen::Vector3d(d / c.length) : Eigen::Vector3d::UnitZ();
    c.start = p.position + origin;
    c.radius = std::sqrt(
        (p.radius * p.radius + p.radius * n.radius + n.radius * n.radius) /
        3.0);
    c.parent = n.parent > 0 ? cylinder_of[n.parent] : -1;
    const int succ = graph.Successor(i);
    c.extension = succ >= 0 ? cylinder_of[succ] : -1;
    c.branch = axis_of[i];
    c.order = axes[axis_of[i]].order;
    c.position_in_branch = pos[i];
    out.push_back(c);
  }
  return out;
}

Status PlantGraphFromCylinders(const std::vector<QsmCylinder>& cyl,
                               PlantGraph* graph) {
  const int n = static_cast<int>(cyl.size());
  if (n == 0) return Status::InvalidInput("no cylinders");
  std::vector<std::vector<int>> kids(n);
  int root = -1;
  for (int i = 0; i < n; ++i) {
    if (cyl[i].parent < 0) {
      if (root < 0) root = i;
      continue;
    }
    if (cyl[i].parent >= n) return Status::InvalidInput("parent out of range");
    kids[cyl[i].parent].push_back(i);
  }
  if (root < 0) return Status::InvalidInput("no cylinder without a parent");
  PlantGraph g;
  g.AddRoot(cyl[root].start, cyl[root].radius);
  std::vector<int> node_of(n, -1);
  std::vector<int> stack{root};
  int visited = 0;
  while (!stack.empty()) {
    const int c = stack.back();
    stack.pop_back();
    ++visited;
    const int p = cyl[c].parent;
    const int parent_node = p < 0 ? 0 : node_of[p];
    bool successor = p < 0 || cyl[p].extension == c;
    if (p >= 0 && cyl[p].extension < 0 && cyl[p].branch == cyl[c].branch &&
        g.Successor(parent_node) < 0) {
      successor = true;
    }
    if (successor && g.Successor(parent_node) >= 0) successor = false;
    BranchType type = cyl[c].order == 0   ? BranchType::kTrunk
                      : cyl[c].order == 1 ? BranchType::kMainBranch
                                          : BranchType::kLateralBranch;
    node_of[c] = g.AddNode(
        parent_node, successor ? EdgeType::kSuccessor : EdgeType::kBranch,
        cyl[c].start + cyl[c].axis * cyl[c].length, cyl[c].radius, type);
    for (auto it = kids[c].rbegin(); it != kids[c].rend(); ++it) {
      stack.push_back(*it);
    }
  }
  int parentless = 0;
  for (const QsmCylinder& c : cyl) parentless += c.parent < 0;
  if (visited != n) {
    return Status::InvalidInput(
        std::to_string(n - visited) + " of " + std::to_string(n) +
        " cylinders are not connected to the first stem cylinder (" +
        std::to_string(parentless) + " without a parent, or a parent cycle)");
  }
  *graph = std::move(g);
  return Status::Ok();
}

QsmFigures ComputeQsmFigures(const std::vector<QsmCylinder>& cyl) {
  QsmFigures f;
  if (cyl.empty()) return f;
  double zmin = cyl[0].start.z();
  for (const QsmCylinder& c : cyl) zmin = std::min(zmin, c.start.z());
  const double zb = zmin + 1.3;
  double stem_r = -1, any_r = -1;
  for (const QsmCylinder& c : cyl) {
    f.volume += M_PI * c.radius * c.radius * c.length;
    f.length += c.length;
    const double z0 = c.start.z(), z1 = (c.start + c.axis * c.length).z();
    if ((z0 - zb) * (z1 - zb) > 0 || z0 == z1) continue;
    if (c.order == 0) stem_r = std::max(stem_r, c.radius);
    any_r = std::max(any_r, c.radius);
  }
  const double r = stem_r > 0 ? stem_r : any_r;
  if (r > 0) {
    f.has_dbh = true;
    f.dbh = 2 * r;
  }
  return f;
}

Status WriteTreeQsmCylinders(const std::string& path,
                             const std::vector<QsmCylinder>& cylinders) {
  return WriteFileAtomically(path, [&](std::ostream& out) {
    out << "radius (m)\tlength (m)\tstart_point\taxis_direction\tparent\t"
           "extension\tbranch\tbranch_order\tposition_in_branch\tmad\tSurfCov\t"
           "added\tUnmodRadius (m)\n";
    char buf[512];
    for (const QsmCylinder& c : cylinders) {
      std::snprintf(
          buf, sizeof(buf),
          "%.9g\t%.9g\t%.10g\t%.10g\t%.10g\t%.9g\t%.9g\t%.9g\t%d\t%d\t"
          "%d\t%d\t%d\t0\t0\t0\t%.9g\n",
          c.radius, c.length, c.start.x(), c.start.y(), c.start.z(), c.axis.x(),
          c.axis.y(), c.axis.z(), c.parent + 1, c.extension + 1, c.branch + 1,
          c.order, c.position_in_branch + 1, c.radius);
      out << buf;
    }
    return out ? Status::Ok() : Status::IoError(path + ": write failed");
  });
}

Status ParseQsmCylinders(const std::string& text,
                         const std::string& src,
                         std::vector<QsmCylinder>* cylinders) {
  const std::vector<std::string> lines = Lines(text);
  size_t first = 0;
  while (first < lines.size() && Trim(lines[first]).empty()) ++first;
  if (first == lines.size()) return Status::InvalidInput(src + ": empty file");
  const std::string head = Lower(lines[first]);
  if (head.find("parentid") != std::string::npos &&
      head.find("startx") != std::string::npos) {
    if (first > 0)
      return Status::InvalidInput(src + ": blank lines before the header");
    return ParseSimpleForest(lines, src, cylinders);
  }
  return ParseTreeQsm(lines, src, cylinders);
}

Status ReadQsmCylinders(const std::string& path,
                        std::vector<QsmCylinder>* cylinders) {
  std::string text;
  Status s = ReadFileToString(path, &text);
  if (!s.ok()) return s;
  return ParseQsmCylinders(text, path, cylinders);
}

}  // namespace plantkit
