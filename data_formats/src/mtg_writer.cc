// MTG FORM-A writer for a PlantGraph, laid out as OpenAlea's write_mtg does:
// one entity per line, an axis in one column with '^<' continuations, its
// branches one column to the right. Unlike write_mtg, the columns do not grow
// with the branch order: of the children of a node, the one whose subtree
// needs the most columns is written last, in the node's own column ('^<' or
// '^+'), the others one column to the right. So a plant needs at most
// log2(tips) + 1 topology columns and the file stays linear in the plant
// (a branch order of 1000 used to pad every line with 1000 TABs).

#include <algorithm>
#include <cstdio>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/data_formats/mtg.h"

namespace plantkit {
namespace {

// Features this writer owns; a node feature of the same name is not written.
const char* const kOwnFeatures[] = {"XX",          "YY",
                                    "ZZ",          "Diameter",
                                    "BranchType",  "BottomDiameter",
                                    "branch_type", "TopDia",
                                    "TopDiameter", "PositionSource"};

bool IsOwnFeature(const std::string& name) {
  for (const char* f : kOwnFeatures) {
    if (name == f) return true;
  }
  return false;
}

double UnitsPerMetre(const std::string& unit) {
  if (unit == "m") return 1.0;
  if (unit == "cm") return 100.0;
  if (unit == "mm") return 1000.0;
  return 0.0;
}

bool IsAlpha(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s) {
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'))) return false;
  }
  return true;
}

// A character that would break the TAB/line/comment structure.
bool IsBadChar(char c) {
  return c == '\t' || c == '\n' || c == '\r' || c == '#';
}

std::string Sanitize(const std::string& s) {
  std::string out = s;
  for (char& c : out) {
    if (IsBadChar(c)) c = '_';
  }
  return out;
}

std::string FormatNumber(double value, int precision) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", precision, value);
  std::string s = buffer;
  if (s.find('.') != std::string::npos) {
    while (!s.empty() && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

bool IsInt(const std::string& s) {
  size_t i = (!s.empty() && (s[0] == '-' || s[0] == '+')) ? 1 : 0;
  if (i >= s.size() || s.size() > 18) return false;
  for (; i < s.size(); ++i) {
    if (s[i] < '0' || s[i] > '9') return false;
  }
  return true;
}

bool IsReal(const std::string& s) {
  if (s.empty()) return false;
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() &&
         s.find_first_of("nNiI") == std::string::npos;
}

// Symbol and index of a label such as "E12"; false if it is not one.
bool SplitLabel(const std::string& label, std::string* symbol, int* index) {
  size_t i = 0;
  while (i < label.size() && ((label[i] >= 'a' && label[i] <= 'z') ||
                              (label[i] >= 'A' && label[i] <= 'Z'))) {
    ++i;
  }
  if (i == 0 || i == label.size() || label.size() - i > 9) return false;
  for (size_t j = i; j < label.size(); ++j) {
    if (label[j] < '0' || label[j] > '9') return false;
  }
  *symbol = label.substr(0, i);
  *index = std::stoi(label.substr(i));
  return true;
}

std::string OrganClassSymbol(OrganType type) {
  switch (type) {
    case OrganType::kLeaf:
      return "L";
    case OrganType::kLeaflet:
      return "Lf";
    case OrganType::kBud:
      return "Bd";
    case OrganType::kFlower:
      return "Fl";
    case OrganType::kFruit:
      return "Fr";
    case OrganType::kInflorescence:
      return "In";
    case OrganType::kOther:
    case OrganType::kNone:  // scene-only tags: not PlantGraph organs
    case OrganType::kBranch:
      return "Or";
  }
  return "Or";
}

// "# plantkit: organ_classes=L:leaf,Fl:flower\n" (empty without organs):
// the reader maps these classes back to organs.
std::string OrganClassesComment(
    const std::map<OrganType, std::string>& symbols) {
  if (symbols.empty()) return "";
  std::string out = "# plantkit: organ_classes=";
  bool first = true;
  for (const auto& [type, symbol] : symbols) {
    out += (first ? "" : ",") + symbol + ":" + ToString(type);
    first = false;
  }
  return out + "\n";
}

Status CheckWritable(const PlantGraph& graph, const MtgWriteOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) {
    return Status::InvalidInput("MtgWriteOptions: " + why);
  }
  if (graph.empty()) return Status::InvalidInput("the plant graph is empty");
  if (!graph.IsValid(&why)) {
    return Status::InvalidInput("invalid plant graph: " + why);
  }
  if (!options.write_node_features) return Status::Ok();
  for (int i = 0; i < graph.size(); ++i) {
    for (const auto& kv : graph.node(i).features) {
      const std::string& name = kv.first;
      bool ok = !name.empty() && name[0] != '^' && name[0] != '*';
      for (char c : name) ok = ok && !IsBadChar(c) && c != ' ';
      if (!ok) {
        return Status::InvalidInput("node " + std::to_string(i) +
                                    ": feature name '" + Sanitize(name) +
                                    "' cannot be written to MTG");
      }
      for (char c : kv.second) {
        if (IsBadChar(c)) {
          return Status::InvalidInput(
              "node " + std::to_string(i) + ": feature " + name + " value '" +
              Sanitize(kv.second) +
              "' holds a TAB, line break or '#', which MTG cannot hold");
        }
      }
    }
  }
  return Status::Ok();
}

}  // namespace

bool MtgWriteOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (UnitsPerMetre(length_unit) == 0.0) {
    return fail("length_unit = '" + length_unit + "' (must be mm, cm or m)");
  }
  if (precision < 0 || precision > 12) {
    return fail("precision = " + std::to_string(precision) +
                " (must be in [0, 12])");
  }
  if (!IsAlpha(plant_symbol)) {
    return fail("plant_symbol = '" + plant_symbol + "' (letters only)");
  }
  if (!IsAlpha(node_symbol) || node_symbol == plant_symbol) {
    return fail("node_symbol = '" + node_symbol +
                "' (letters only, different from plant_symbol)");
  }
  return true;
}

std::string MtgToString(const PlantGraph& graph,
                        const MtgWriteOptions& options) {
  const double scale = UnitsPerMetre(options.length_unit) > 0.0
                           ? UnitsPerMetre(options.length_unit)
                           : 1000.0;
  const int precision = std::clamp(options.precision, 0, 12);
  const int n = graph.size();
  const std::vector<int> orders = graph.BranchOrders();
  const std::vector<Axis> axes = graph.Axes();
  const std::vector<int> axis_of = graph.AxisOfNodes();

  // Entity labels: keep "E12"-like labels, otherwise number along the axis.
  std::vector<std::string> symbol(n);
  std::vector<int> index(n, 0);
  std::vector<std::string> classes;
  for (const Axis& axis : axes) {
    int position = 0;
    for (int k : axis.nodes) {
      if (k == 0) continue;
      ++position;
      std::string s;
      int idx = 0;
      if (SplitLabel(graph.node(k).label, &s, &idx) &&
          s != options.plant_symbol) {
        symbol[k] = s;
        index[k] = idx;
      } else {
        symbol[k] = options.node_symbol;
        index[k] = position;
      }
      if (std::find(classes.begin(), classes.end(), symbol[k]) ==
          classes.end()) {
        classes.push_back(symbol[k]);
      }
    }
  }
  if (classes.empty()) classes.push_back(options.node_symbol);

  // Organs: one class per organ type present (L leaf, Lf leaflet, Bd bud,
  // Fl flower, Fr fruit, In inflorescence, Or other), each organ an entity
  // borne ('+') by its node. Written only when the plant has organs.
  const std::vector<OrganId> organ_ids = graph.organ_ids();
  std::vector<std::string> organ_classes;
  std::map<OrganType, std::string> organ_symbol;
  for (OrganId id : organ_ids) {
    const OrganType type = graph.organ(id).type;
    if (organ_symbol.count(type)) continue;
    std::string sym = OrganClassSymbol(type);
    while (std::find(classes.begin(), classes.end(), sym) != classes.end() ||
           sym == options.plant_symbol) {
      sym = "O" + sym;  // a node class already has this symbol
    }
    organ_symbol[type] = sym;
    organ_classes.push_back(sym);
  }

  // Node features: union of names, typed INT/REAL/STRING by their values.
  std::map<std::string, std::string> node_feature_type;
  if (options.write_node_features) {
    for (int i = 0; i < n; ++i) {
      for (const auto& kv : graph.node(i).features) {
        const std::string name = Sanitize(kv.first);
        if (IsOwnFeature(name) || name.empty()) continue;
        std::string type = IsInt(kv.second)    ? "INT"
                           : IsReal(kv.second) ? "REAL"
                                               : "STRING";
        auto it = node_feature_type.find(name);
        if (it == node_feature_type.end()) {
          node_feature_type[name] = type;
        } else if (it->second != type) {
          it->second =
              (it->second != "STRING" && type != "STRING") ? "REAL" : "STRING";
        }
      }
    }
  }
  std::vector<std::pair<std::string, std::string>> features = {
      {"XX", "REAL"},
      {"YY", "REAL"},
      {"ZZ", "REAL"},
      {"Diameter", "REAL"},
      {"BottomDiameter", "REAL"},
      {"BranchType", "STRING"},
      {"PositionSource", "STRING"}};
  for (const auto& kv : node_feature_type) features.push_back(kv);
  const size_t first_organ_feature = features.size();
  if (!organ_ids.empty()) {
    for (const char* name : {"BaseXX", "BaseYY", "BaseZZ", "Length", "Width",
                             "Inclination", "Azimuth", "Roll"}) {
      features.push_back({name, "REAL"});
    }
  }

  std::ostringstream out;
  out << "# plantkit MTG export: length_unit=" << options.length_unit
      << " diameter_unit=" << options.length_unit
      << " diameter_feature=Diameter\n"
      << "# XX YY ZZ = top of each internode (PlantFrame); the plant's XX YY "
         "ZZ and BottomDiameter = base of the trunk\n"
      << OrganClassesComment(organ_symbol) << "CODE:\tFORM-A\n\n"
      << "CLASSES:\n"
      << "SYMBOL\tSCALE\tDECOMPOSITION\tINDEXATION\tDEFINITION\n"
      << "$\t0\tFREE\tFREE\tIMPLICIT\n"
      << options.plant_symbol << "\t1\tCONNECTED\tFREE\tEXPLICIT\n";
  for (const std::string& c : classes) {
    out << c << "\t2\tNONE\tFREE\tEXPLICIT\n";
  }
  for (const std::string& c : organ_classes) {
    out << c << "\t2\tNONE\tFREE\tEXPLICIT\n";
  }
  std::string all;
  for (const std::string& c : classes) all += (all.empty() ? "" : ",") + c;
  std::string all_plus = all;
  for (const std::string& c : organ_classes) all_plus += "," + c;
  out << "\nDESCRIPTION:\nLEFT\tRIGHT\tRELTYPE\tMAX\n";
  for (const std::string& c : classes) {
    out << c << "\t" << all << "\t<\t1\n"
        << c << "\t" << all_plus << "\t+\t?\n";
  }
  out << "\nFEATURES:\nNAME\tTYPE\n";
  for (const auto& f : features) out << f.first << "\t" << f.second << "\n";

  // Topology columns each subtree needs (see the file comment), bottom-up:
  // PlantGraph order has parents before children.
  std::vector<int> need(n, 1);
  std::vector<int> last_child(n, -1);  // the child written in the same column
  for (int k = n - 1; k >= 0; --k) {
    const int successor = graph.Successor(k);
    int best = -1;
    for (int c : graph.Children(k)) {
      // Ties go to the successor: the usual layout (axis in one column).
      if (best < 0 || need[c] > need[best] ||
          (need[c] == need[best] && c == successor)) {
        best = c;
      }
    }
    if (best < 0) continue;
    last_child[k] = best;
    int d = need[best];
    for (int c : graph.Children(k)) {
      if (c != best) d = std::max(d, need[c] + 1);
    }
    need[k] = std::max(1, d);
  }
  (void)orders;
  // The root's children all start in column 0 ('^/'), each its own subtree.
  int columns = 1;
  for (int c : graph.Children(0)) columns = std::max(columns, need[c]);
  // Organs go one column right of the node bearing them.
  if (!organ_ids.empty()) ++columns;
  out << "\nMTG:\nENTITY-CODE";
  for (int c = 1; c < columns; ++c) out << "\t";
  for (const auto& f : features) out << "\t" << f.first;
  out << "\n";

  std::map<OrganType, int> organ_count;
  auto write_line = [&](int column, const std::string& code, int node) {
    for (int c = 0; c < column; ++c) out << "\t";
    out << code;
    for (int c = column + 1; c < columns; ++c) out << "\t";
    const PlantNode& nd = graph.node(node);
    // Positions a reader placed by PlantFrame's rule are not written back as
    // measurements: their XX YY ZZ stay empty and a reader places them again.
    const bool placed_by_rule =
        node != 0 && (nd.position_source == PositionSource::kInterpolated ||
                      nd.position_source == PositionSource::kExtrapolated);
    if (placed_by_rule) {
      out << "\t\t\t";
    } else {
      out << "\t" << FormatNumber(nd.position.x() * scale, precision) << "\t"
          << FormatNumber(nd.position.y() * scale, precision) << "\t"
          << FormatNumber(nd.position.z() * scale, precision);
    }
    const std::string diameter =
        nd.radius > 0.0 ? FormatNumber(2.0 * nd.radius * scale, precision) : "";
    // The root's diameter is the plant's BottomDiameter.
    out << "\t" << (node == 0 ? "" : diameter) << "\t"
        << (node == 0 ? diameter : "") << "\t";
    const bool axis_start =
        node != 0 && (nd.parent == 0 || nd.edge == EdgeType::kBranch);
    if (axis_start) out << ToString(nd.branch_type);
    out << "\t";
    if (nd.position_source != PositionSource::kMeasured) {
      out << ToString(nd.position_source);
    }
    for (const auto& kv : node_feature_type) {
      out << "\t";
      const auto it = nd.features.find(kv.first);
      if (it != nd.features.end()) out << Sanitize(it->second);
    }
    for (size_t f = first_organ_feature; f < features.size(); ++f) out << "\t";
    out << "\n";
    // The node's organs, each borne by it, one column to the right.
    if (organ_ids.empty()) return;
    for (int o : graph.organs_of(graph.id_of(node))) {
      const Organ& organ = graph.organ(OrganId(o));
      const int c = column + 1;
      for (int k = 0; k < c; ++k) out << "\t";
      out << "+" << organ_symbol[organ.type] << ++organ_count[organ.type];
      for (int k = c + 1; k < columns; ++k) out << "\t";
      const Eigen::Vector3d top = organ.tip ? *organ.tip : organ.position;
      out << "\t" << FormatNumber(top.x() * scale, precision) << "\t"
          << FormatNumber(top.y() * scale, precision) << "\t"
          << FormatNumber(top.z() * scale, precision) << "\t\t\t";
      for (size_t f = 6; f < first_organ_feature; ++f) out << "\t";
      constexpr double kDeg = 180.0 / 3.14159265358979323846;
      auto angle = [&](const std::optional<double>& a) {
        return a ? FormatNumber(*a * kDeg, 6) : std::string();
      };
      out << "\t" << FormatNumber(organ.position.x() * scale, precision) << "\t"
          << FormatNumber(organ.position.y() * scale, precision) << "\t"
          << FormatNumber(organ.position.z() * scale, precision) << "\t"
          << (organ.length > 0 ? FormatNumber(organ.length * scale, precision)
                               : "")
          << "\t"
          << (organ.width > 0 ? FormatNumber(organ.width * scale, precision)
                              : "")
          << "\t" << angle(organ.inclination) << "\t" << angle(organ.azimuth)
          << "\t" << angle(organ.roll) << "\n";
    }
  };

  write_line(0, "/" + options.plant_symbol + "1", 0);
  // Depth first: a node's line, then the whole of each branch it bears, then
  // its successor (a '^<' line in the same column).
  struct Item {
    int node;
    int column;
    std::string prefix;
  };
  std::vector<Item> stack;
  const std::vector<int> root_children = graph.Children(0);
  for (auto it = root_children.rbegin(); it != root_children.rend(); ++it) {
    stack.push_back({*it, 0, "^/"});
  }
  while (!stack.empty()) {
    const Item item = stack.back();
    stack.pop_back();
    const int k = item.node;
    write_line(item.column, item.prefix + symbol[k] + std::to_string(index[k]),
               k);
    const int successor = graph.Successor(k);
    auto relation = [&](int child) { return child == successor ? "<" : "+"; };
    // Popped last: the same column, continuing k with '^'.
    if (last_child[k] >= 0) {
      stack.push_back({last_child[k], item.column,
                       std::string("^") + relation(last_child[k])});
    }
    // The others one column right: a code without '^' continues the latest
    // code of the column to its left, which is k while they are written.
    const std::vector<int> children = graph.Children(k);
    for (auto it = children.rbegin(); it != children.rend(); ++it) {
      if (*it == last_child[k]) continue;
      stack.push_back({*it, item.column + 1, relation(*it)});
    }
  }
  (void)axis_of;
  return out.str();
}

Status WriteMtg(const std::string& path,
                const PlantGraph& graph,
                const MtgWriteOptions& options) {
  Status status = CheckWritable(graph, options);
  if (!status.ok()) return Status::InvalidInput(path + ": " + status.message());
  const std::string text = MtgToString(graph, options);
  return WriteFileAtomically(path, [&](std::ostream& out) {
    out << text;
    return Status::Ok();
  });
}

}  // namespace plantkit
