// MTG FORM-A writer for a PlantGraph, laid out as OpenAlea's write_mtg does:
// one entity per line, an axis in one column with '^<' continuations, its
// branches one column to the right; an axis tip's biggest branch takes the
// tip's column ('^+'). OpenAlea's reader needs that: it returns to a node
// only after a '+' or '/' line one column right, never after a '<' one.
// Where that would need more than kMaxOpenAleaColumns columns (deep orders of
// axes going on after their branches), the columns do not grow with the
// branch order: of the children of a node, the one whose subtree needs the
// most columns is written last, in the node's own column ('^<' or '^+'), the
// others one column to the right, so at most log2(tips) + 1 columns and the
// file stays linear in the plant (a branch order of 1000 used to pad every
// line with 1000 TABs); plantkit reads that layout, OpenAlea does not.
//
// Coarser scales (PlantGraph::complexes(): axes, growth units ...) are
// written as OpenAlea reads them: a node that enters complexes is preceded
// by their lines in its own column ("+D94" or "^<B95", then "^/E1"), each
// with its XX YY ZZ, diameter and features; a complex no node enters is
// written from its parent's line ("<U3"), or into its complex ("/U3"). This
// adds one line per complex and at most a few columns, never one per order.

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
  auto check = [](const std::map<std::string, std::string>& features,
                  const std::string& what) {
    for (const auto& kv : features) {
      const std::string& name = kv.first;
      bool ok = !name.empty() && name[0] != '^' && name[0] != '*';
      for (char c : name) ok = ok && !IsBadChar(c) && c != ' ';
      if (!ok) {
        return Status::InvalidInput(what + ": feature name '" + Sanitize(name) +
                                    "' cannot be written to MTG");
      }
      for (char c : kv.second) {
        if (IsBadChar(c)) {
          return Status::InvalidInput(
              what + ": feature " + name + " value '" + Sanitize(kv.second) +
              "' holds a TAB, line break or '#', which MTG cannot hold");
        }
      }
    }
    return Status::Ok();
  };
  for (int i = 0; i < graph.size(); ++i) {
    Status s = check(graph.node(i).features, "node " + std::to_string(i));
    if (!s.ok()) return s;
  }
  for (size_t c = 0; c < graph.complexes().size(); ++c) {
    Status s = check(graph.complexes()[c].features,
                     "complex " + graph.complexes()[c].label);
    if (!s.ok()) return s;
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

namespace {

// A label written as it is: letters, then at most 9 digits ("P1", "U94").
bool IsWritableLabel(const std::string& label) {
  size_t i = 0;
  while (i < label.size() && ((label[i] >= 'a' && label[i] <= 'z') ||
                              (label[i] >= 'A' && label[i] <= 'Z'))) {
    ++i;
  }
  if (i == 0 || label.size() - i > 9) return false;
  for (size_t j = i; j < label.size(); ++j) {
    if (label[j] < '0' || label[j] > '9') return false;
  }
  return true;
}

std::string LabelSymbol(const std::string& label) {
  size_t i = 0;
  while (i < label.size() && ((label[i] >= 'a' && label[i] <= 'z') ||
                              (label[i] >= 'A' && label[i] <= 'Z'))) {
    ++i;
  }
  return label.substr(0, i);
}

// How the coarser scales (PlantGraph::complexes()) are written: each node's
// line is preceded by the lines of the complexes it enters (those of its
// chain that are not its parent node's), "<U2" or "+U2" then "^/E1" as
// OpenAlea reads it; a complex no node enters is written from an anchor (a
// node of its parent or complex, or that complex's own line).
struct MultiscaleLayout {
  bool ok = false;
  std::string why;  // when !ok
  int plant = -1;   // the scale-1 complex
  int node_scale = 2;
  // Per node: the complexes it enters, coarsest first.
  std::vector<std::vector<int>> enters;
  // Per complex: the node entering it, -1 for an empty complex.
  std::vector<int> entered_by;
  // Complexes no node enters, written after a node's line / a complex's.
  std::map<int, std::vector<int>> after_node, after_complex;
  // An empty complex following the unit of an axis tip ("E2<U3", nothing
  // after): written as that node's last line ('^<U3' in its column).
  std::map<int, int> tail;
  std::vector<std::pair<std::string, int>> classes;  // symbol, scale
};

MultiscaleLayout PlanMultiscale(const PlantGraph& graph,
                                const std::vector<std::string>& node_symbols) {
  MultiscaleLayout L;
  const std::vector<PlantComplex>& cx = graph.complexes();
  const int m = static_cast<int>(cx.size());
  auto fail = [&](const std::string& why) {
    L.ok = false;
    L.why = why;
    return L;
  };
  int max_scale = 0;
  std::map<std::string, int> scale_of_symbol;
  for (int c = 0; c < m; ++c) {
    const PlantComplex& x = cx[c];
    const std::string at = "complex " + std::to_string(c) + " ";
    if (!IsWritableLabel(x.label)) return fail(at + "label '" + x.label + "'");
    // Earlier indices only: no cycle, and a complex is written before what
    // refers to it.
    if (x.scale < 1 || (x.scale == 1) != (x.complex < 0) ||
        (x.complex >= 0 &&
         (x.complex >= c || cx[x.complex].scale != x.scale - 1))) {
      return fail(at + x.label + ": complex one scale up missing");
    }
    if (x.parent >= 0 && (x.parent >= c || cx[x.parent].scale != x.scale)) {
      return fail(at + x.label +
                  ": parent not an earlier complex of its scale");
    }
    if (x.scale == 1) {
      if (L.plant >= 0) return fail("more than one plant (scale-1 complex)");
      L.plant = c;
    }
    const std::string symbol = LabelSymbol(x.label);
    const auto it = scale_of_symbol.find(symbol);
    if (it == scale_of_symbol.end()) {
      scale_of_symbol[symbol] = x.scale;
      L.classes.push_back({symbol, x.scale});
    } else if (it->second != x.scale) {
      return fail("class " + symbol + " at two scales");
    }
    max_scale = std::max(max_scale, x.scale);
  }
  if (L.plant < 0) return fail("no plant (scale-1 complex)");
  L.node_scale = max_scale + 1;
  for (const std::string& s : node_symbols) {
    if (scale_of_symbol.count(s)) return fail("class " + s + " at two scales");
  }
  const int n = graph.size();
  for (int k = 1; k < n; ++k) {
    const int c = graph.node(k).complex;
    if (c < 0 || cx[c].scale != max_scale) {
      return fail("node " + std::to_string(k) + " has no complex of scale " +
                  std::to_string(max_scale));
    }
  }
  // Entered complexes: chains of a node and its parent differ below the
  // coarsest scale where they meet (the root belongs to the plant alone).
  L.enters.assign(n, {});
  L.entered_by.assign(m, -1);
  for (int k = 1; k < n; ++k) {
    const int p = graph.node(k).parent;
    int a = graph.node(k).complex;
    int b = p > 0 ? graph.node(p).complex : -1;
    std::vector<int>& e = L.enters[k];
    // Every chain ends at the one plant (scale 1 has no complex).
    while (a != b && a != L.plant) {
      e.push_back(a);
      a = cx[a].complex;
      if (b >= 0) b = cx[b].complex;
    }
    std::reverse(e.begin(), e.end());
    for (int c : e) {
      if (L.entered_by[c] >= 0) {
        return fail("complex " + cx[c].label +
                    " is entered twice (its components are not connected)");
      }
      L.entered_by[c] = k;
    }
  }
  for (int c = 0; c < m; ++c) {
    if (c == L.plant || L.entered_by[c] >= 0) continue;
    const PlantComplex& x = cx[c];
    // From its parent's line (a same-scale edge), else into its complex:
    // from the line of the node entering it (that complex's first
    // component is written by then, so no cross-scale edge is pending on
    // it), or from its own line when nothing enters it or it is the plant.
    if (x.parent >= 0 && x.edge == EdgeType::kSuccessor &&
        L.entered_by[x.parent] >= 0) {
      // OpenAlea's reader never returns after a '<' line, so "<U3" goes
      // where nothing follows: after the tip of its parent's nodes.
      int t = L.entered_by[x.parent];
      auto in_parent = [&](int k) {
        int a = graph.node(k).complex;
        while (a >= 0 && cx[a].scale > x.scale) a = cx[a].complex;
        return a == x.parent;
      };
      while (graph.Successor(t) >= 0 && in_parent(graph.Successor(t))) {
        t = graph.Successor(t);
      }
      if (graph.Successor(t) < 0 && !L.tail.count(t)) {
        L.tail[t] = c;
      } else {
        L.after_complex[x.parent].push_back(c);
      }
    } else if (x.parent >= 0) {
      L.after_complex[x.parent].push_back(c);
    } else if (x.complex != L.plant && L.entered_by[x.complex] >= 0) {
      L.after_node[L.entered_by[x.complex]].push_back(c);
    } else {
      L.after_complex[x.complex].push_back(c);
    }
  }
  L.ok = true;
  return L;
}

// One line of the code section, before its cells are written.
struct Row {
  enum Kind { kPlant, kNode, kComplex, kOrgan } kind;
  int column;
  std::string code;
  int index;  // node, complex or organ id
};

}  // namespace

std::string MtgToString(const PlantGraph& graph,
                        const MtgWriteOptions& options) {
  const double scale = UnitsPerMetre(options.length_unit) > 0.0
                           ? UnitsPerMetre(options.length_unit)
                           : 1000.0;
  const int precision = std::clamp(options.precision, 0, 12);
  const int n = graph.size();
  const std::vector<Axis> axes = graph.Axes();
  const std::vector<PlantComplex>& cx = graph.complexes();

  // Entity labels: keep "E12"-like labels, otherwise number along the axis.
  std::vector<std::string> symbol(n);
  std::vector<int> index(n, 0);
  std::vector<std::string> classes;
  std::string plant_symbol = options.plant_symbol;
  for (const PlantComplex& c : cx) {
    if (c.scale == 1) plant_symbol = LabelSymbol(c.label);
  }
  for (const Axis& axis : axes) {
    int position = 0;
    for (int k : axis.nodes) {
      if (k == 0) continue;
      ++position;
      std::string s;
      int idx = 0;
      if (SplitLabel(graph.node(k).label, &s, &idx) && s != plant_symbol) {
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

  // The coarser scales when the graph has them and they can be written;
  // otherwise the plant and its nodes only, as before complexes existed.
  MultiscaleLayout ms;
  if (!cx.empty()) ms = PlanMultiscale(graph, classes);
  const bool multiscale = ms.ok;
  const int node_scale = multiscale ? ms.node_scale : 2;
  if (!multiscale) plant_symbol = options.plant_symbol;
  std::set<std::string> taken(classes.begin(), classes.end());
  taken.insert(plant_symbol);
  for (const auto& c : ms.classes) taken.insert(c.first);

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
    while (taken.count(sym)) sym = "O" + sym;  // a class has this symbol
    taken.insert(sym);
    organ_symbol[type] = sym;
    organ_classes.push_back(sym);
  }

  // Node and complex features: union of names, typed INT/REAL/STRING by
  // their values.
  std::map<std::string, std::string> feature_type;
  auto add_types = [&](const std::map<std::string, std::string>& fs) {
    for (const auto& kv : fs) {
      const std::string name = Sanitize(kv.first);
      if (IsOwnFeature(name) || name.empty()) continue;
      std::string type = IsInt(kv.second)    ? "INT"
                         : IsReal(kv.second) ? "REAL"
                                             : "STRING";
      auto it = feature_type.find(name);
      if (it == feature_type.end()) {
        feature_type[name] = type;
      } else if (it->second != type) {
        it->second =
            (it->second != "STRING" && type != "STRING") ? "REAL" : "STRING";
      }
    }
  };
  if (options.write_node_features) {
    for (int i = 0; i < n; ++i) add_types(graph.node(i).features);
    if (multiscale) {
      for (const PlantComplex& c : cx) add_types(c.features);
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
  for (const auto& kv : feature_type) features.push_back(kv);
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
      << plant_symbol << "\t1\tCONNECTED\tFREE\tEXPLICIT\n";
  for (const auto& c : ms.classes) {
    if (multiscale && c.second > 1) {
      out << c.first << "\t" << c.second << "\tFREE\tFREE\tEXPLICIT\n";
    }
  }
  for (const std::string& c : classes) {
    out << c << "\t" << node_scale << "\tNONE\tFREE\tEXPLICIT\n";
  }
  for (const std::string& c : organ_classes) {
    out << c << "\t" << node_scale << "\tNONE\tFREE\tEXPLICIT\n";
  }
  out << "\nDESCRIPTION:\nLEFT\tRIGHT\tRELTYPE\tMAX\n";
  if (multiscale) {
    // Same-scale edges between the complexes' classes.
    for (int s = 2; s < node_scale; ++s) {
      std::string all;
      for (const auto& c : ms.classes) {
        if (c.second == s) all += (all.empty() ? "" : ",") + c.first;
      }
      for (const auto& c : ms.classes) {
        if (c.second != s) continue;
        out << c.first << "\t" << all << "\t<\t1\n"
            << c.first << "\t" << all << "\t+\t?\n";
      }
    }
  }
  std::string all;
  for (const std::string& c : classes) all += (all.empty() ? "" : ",") + c;
  std::string all_plus = all;
  for (const std::string& c : organ_classes) all_plus += "," + c;
  for (const std::string& c : classes) {
    out << c << "\t" << all << "\t<\t1\n"
        << c << "\t" << all_plus << "\t+\t?\n";
  }
  out << "\nFEATURES:\nNAME\tTYPE\n";
  for (const auto& f : features) out << f.first << "\t" << f.second << "\n";

  // Topology columns each subtree needs, bottom-up (PlantGraph order has
  // parents before children), in two layouts. OpenAlea's reader returns to
  // a node only after a '+' or '/' line one column right (it brackets
  // those, never a '<' line), so its layout writes a successor last in the
  // node's column and the branches one column right; only a node without
  // successor puts its biggest branch in its column ('^+'). That needs as
  // many columns as the orders of axes that go on after a branch; past
  // kMaxOpenAleaColumns the compact layout (the child needing the most
  // columns takes the node's column, see the file comment) keeps the file
  // linear. plantkit reads both.
  constexpr int kMaxOpenAleaColumns = 48;
  std::vector<int> need_oa(n, 1), need_compact(n, 1);
  std::vector<int> in_column_oa(n, -1), in_column_compact(n, -1);
  for (int k = n - 1; k >= 0; --k) {
    const int successor = graph.Successor(k);
    const bool has_tail = multiscale && ms.tail.count(k) > 0;
    const std::vector<int> children = graph.Children(k);
    auto layout = [&](const std::vector<int>& need, bool successor_last,
                      int* in_column) {
      int best = -1;
      if (!has_tail) {
        if (successor_last && successor >= 0) {
          best = successor;
        } else {
          for (int c : children) {
            // Ties go to the successor: the axis in one column.
            if (best < 0 || need[c] > need[best] ||
                (need[c] == need[best] && c == successor)) {
              best = c;
            }
          }
        }
      }
      *in_column = best;
      int d = best >= 0 ? need[best] : 1;
      for (int c : children) {
        if (c != best) d = std::max(d, need[c] + 1);
      }
      return d;
    };
    need_oa[k] = layout(need_oa, true, &in_column_oa[k]);
    need_compact[k] = layout(need_compact, false, &in_column_compact[k]);
  }
  const std::vector<int> root_children = graph.Children(0);
  int columns_oa = 1;
  for (int c : root_children) columns_oa = std::max(columns_oa, need_oa[c]);
  const std::vector<int>& last_child =
      columns_oa <= kMaxOpenAleaColumns ? in_column_oa : in_column_compact;

  // The rows, depth first: a node's line (after the complexes it enters),
  // its organs and the empty complexes anchored on it, then the whole of
  // each branch it bears, then its successor (a '^<' line in the same
  // column).
  std::vector<Row> rows;
  rows.reserve(n + organ_ids.size() + cx.size() + 1);
  std::map<OrganType, int> organ_count;
  // Empty complexes: a successor in its parent's column ('^<', written
  // last), the others one column right.
  // `prefix` (if not empty) replaces the relation of the first ones.
  auto add_empty_complexes = [&](int column, const std::vector<int>& first,
                                 const std::string& prefix = std::string()) {
    struct E {
      int complex;
      int column;
      std::string prefix;
    };
    std::vector<E> stack;
    auto relation = [&](int c, bool caret) {
      const PlantComplex& x = cx[c];
      std::string r =
          x.parent >= 0 ? (x.edge == EdgeType::kSuccessor ? "<" : "+") : "/";
      return caret ? "^" + r : r;
    };
    for (auto it = first.rbegin(); it != first.rend(); ++it) {
      stack.push_back(
          {*it, column + 1, prefix.empty() ? relation(*it, false) : prefix});
    }
    while (!stack.empty()) {
      const E e = stack.back();
      stack.pop_back();
      rows.push_back(
          {Row::kComplex, e.column, e.prefix + cx[e.complex].label, e.complex});
      const auto it = ms.after_complex.find(e.complex);
      if (it == ms.after_complex.end()) continue;
      int same = -1;
      for (int c : it->second) {
        if (same < 0 && cx[c].parent == e.complex &&
            cx[c].edge == EdgeType::kSuccessor) {
          same = c;
        }
      }
      if (same >= 0) stack.push_back({same, e.column, relation(same, true)});
      for (auto c = it->second.rbegin(); c != it->second.rend(); ++c) {
        if (*c != same)
          stack.push_back({*c, e.column + 1, relation(*c, false)});
      }
    }
  };
  auto add_node_rows = [&](int column, const std::string& prefix, int k) {
    std::string p = prefix;
    if (multiscale) {
      for (int c : ms.enters[k]) {
        rows.push_back({Row::kComplex, column, p + cx[c].label, c});
        p = "^/";
        const auto it = ms.after_complex.find(c);
        if (it != ms.after_complex.end()) {
          add_empty_complexes(column, it->second);
        }
      }
    }
    rows.push_back(
        {Row::kNode, column, p + symbol[k] + std::to_string(index[k]), k});
    if (!organ_ids.empty()) {
      for (int o : graph.organs_of(graph.id_of(k))) {
        const Organ& organ = graph.organ(OrganId(o));
        rows.push_back({Row::kOrgan, column + 1,
                        "+" + organ_symbol[organ.type] +
                            std::to_string(++organ_count[organ.type]),
                        o});
      }
    }
    if (multiscale) {
      const auto it = ms.after_node.find(k);
      if (it != ms.after_node.end()) add_empty_complexes(column, it->second);
    }
  };

  rows.push_back({Row::kPlant, 0, "/" + plant_symbol + "1", 0});
  if (multiscale) {
    rows.back().code = "/" + cx[ms.plant].label;
    const auto it = ms.after_complex.find(ms.plant);
    if (it != ms.after_complex.end()) add_empty_complexes(0, it->second);
  }
  struct Item {
    int node;
    int column;
    std::string prefix;
  };
  std::vector<Item> stack;
  for (auto it = root_children.rbegin(); it != root_children.rend(); ++it) {
    stack.push_back({*it, 0, "^/"});
  }
  while (!stack.empty()) {
    const Item item = stack.back();
    stack.pop_back();
    if (item.node < 0) {  // a tail complex (see MultiscaleLayout::tail)
      add_empty_complexes(item.column - 1, {-1 - item.node}, item.prefix);
      continue;
    }
    const int k = item.node;
    add_node_rows(item.column, item.prefix, k);
    const int successor = graph.Successor(k);
    auto relation = [&](int child) { return child == successor ? "<" : "+"; };
    // Popped last: the same column, continuing k with '^'.
    if (multiscale && ms.tail.count(k)) {
      stack.push_back({-1 - ms.tail.at(k), item.column, "^<"});
    } else if (last_child[k] >= 0) {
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
  int columns = 1;
  for (const Row& r : rows) columns = std::max(columns, r.column + 1);
  out << "\nMTG:\nENTITY-CODE";
  for (int c = 1; c < columns; ++c) out << "\t";
  for (const auto& f : features) out << "\t" << f.first;
  out << "\n";

  auto point = [&](const Eigen::Vector3d& p) {
    return FormatNumber(p.x() * scale, precision) + "\t" +
           FormatNumber(p.y() * scale, precision) + "\t" +
           FormatNumber(p.z() * scale, precision);
  };
  auto diameter = [&](double radius) {
    return radius > 0.0 ? FormatNumber(2.0 * radius * scale, precision)
                        : std::string();
  };
  auto other_features = [&](const std::map<std::string, std::string>& fs) {
    for (const auto& kv : feature_type) {
      out << "\t";
      const auto it = fs.find(kv.first);
      if (it != fs.end()) out << Sanitize(it->second);
    }
    for (size_t f = first_organ_feature; f < features.size(); ++f) out << "\t";
  };
  // Where the reader puts the root when the plant line has no XX YY ZZ: the
  // nearest complex of the trunk with a point (else the origin), with its
  // diameter (else the trunk's first radius).
  Eigen::Vector3d implied_root = Eigen::Vector3d::Zero();
  double implied_radius = 0.0;
  if (multiscale && !root_children.empty()) {
    for (int c = graph.node(root_children.front()).complex; c >= 0;
         c = cx[c].complex) {
      if (!cx[c].position) continue;
      implied_root = *cx[c].position;
      implied_radius = cx[c].radius;
      break;
    }
    if (implied_radius <= 0.0) {
      implied_radius = graph.node(root_children.front()).radius;
    }
  }
  const PlantNode& root = graph.node(0);

  for (const Row& r : rows) {
    for (int c = 0; c < r.column; ++c) out << "\t";
    out << r.code;
    for (int c = r.column + 1; c < columns; ++c) out << "\t";
    if (r.kind == Row::kPlant) {
      if (!multiscale) {
        // The root: the plant's XX YY ZZ and BottomDiameter.
        out << "\t" << point(root.position) << "\t\t" << diameter(root.radius)
            << "\t\t";
        other_features(root.features);
      } else {
        // The plant's own point and diameter; the root only when the
        // reader would not find it again from the complexes.
        const PlantComplex& p = cx[ms.plant];
        const bool root_moved = (root.position - implied_root).norm() > 1e-9;
        const auto bottom = p.features.find("BottomDiameter");
        out << "\t"
            << (p.position   ? point(*p.position)
                : root_moved ? point(root.position)
                             : "\t\t")
            << "\t" << diameter(p.radius) << "\t"
            << (bottom != p.features.end() ? Sanitize(bottom->second)
                : std::abs(root.radius - implied_radius) > 1e-12
                    ? diameter(root.radius)
                    : std::string())
            << "\t\t";
        other_features(p.features);
      }
    } else if (r.kind == Row::kComplex) {
      const PlantComplex& x = cx[r.index];
      const auto bottom = x.features.find("BottomDiameter");
      out << "\t" << (x.position ? point(*x.position) : "\t\t") << "\t"
          << diameter(x.radius) << "\t"
          << (bottom != x.features.end() ? Sanitize(bottom->second) : "")
          << "\t\t";
      other_features(x.features);
    } else if (r.kind == Row::kNode) {
      const PlantNode& nd = graph.node(r.index);
      // Positions a reader placed by a rule are not written back as
      // measurements: their XX YY ZZ stay empty and a reader places them
      // again.
      const bool placed_by_rule =
          nd.position_source == PositionSource::kInterpolated ||
          nd.position_source == PositionSource::kExtrapolated ||
          nd.position_source == PositionSource::kUnplaced;
      out << "\t" << (placed_by_rule ? "\t\t" : point(nd.position)) << "\t"
          << diameter(nd.radius) << "\t\t";
      const bool axis_start = nd.parent == 0 || nd.edge == EdgeType::kBranch;
      if (axis_start) out << ToString(nd.branch_type);
      out << "\t";
      if (nd.position_source != PositionSource::kMeasured) {
        out << ToString(nd.position_source);
      }
      other_features(nd.features);
    } else {
      const Organ& organ = graph.organ(OrganId(r.index));
      const Eigen::Vector3d top = organ.tip ? *organ.tip : organ.position;
      out << "\t" << point(top) << "\t\t\t";
      for (size_t f = 6; f < first_organ_feature; ++f) out << "\t";
      constexpr double kDeg = 180.0 / 3.14159265358979323846;
      auto angle = [&](const std::optional<double>& a) {
        return a ? FormatNumber(*a * kDeg, 6) : std::string();
      };
      out << "\t" << point(organ.position) << "\t"
          << (organ.length > 0 ? FormatNumber(organ.length * scale, precision)
                               : "")
          << "\t"
          << (organ.width > 0 ? FormatNumber(organ.width * scale, precision)
                              : "")
          << "\t" << angle(organ.inclination) << "\t" << angle(organ.azimuth)
          << "\t" << angle(organ.roll);
    }
    out << "\n";
  }
  return out.str();
}

std::string MtgComplexesNotWritten(const PlantGraph& graph,
                                   const MtgWriteOptions& options) {
  if (graph.complexes().empty() || graph.empty()) return "";
  // The node classes as MtgToString names them.
  std::vector<std::string> classes;
  std::string plant_symbol = options.plant_symbol;
  for (const PlantComplex& c : graph.complexes()) {
    if (c.scale == 1) plant_symbol = LabelSymbol(c.label);
  }
  for (int k = 1; k < graph.size(); ++k) {
    std::string s;
    int idx = 0;
    if (!SplitLabel(graph.node(k).label, &s, &idx) || s == plant_symbol) {
      s = options.node_symbol;
    }
    if (std::find(classes.begin(), classes.end(), s) == classes.end()) {
      classes.push_back(s);
    }
  }
  const MultiscaleLayout layout = PlanMultiscale(graph, classes);
  return layout.ok ? "" : layout.why;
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
