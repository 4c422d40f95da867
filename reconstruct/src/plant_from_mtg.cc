#include "plantkit/reconstruct/plant_from_mtg.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <iterator>
#include <optional>
#include <sstream>

#include "plantkit/data_formats/branch_type.h"
#include "plantkit/data_formats/enum_names.h"

namespace plantkit {

const char* ToString(MtgInterpolation interpolation) {
  return interpolation == MtgInterpolation::kAxisIndexes ? "axis_indexes"
                                                         : "homogeneous";
}

bool FromString(const std::string& name, MtgInterpolation* interpolation) {
  if (name == "axis_indexes") {
    *interpolation = MtgInterpolation::kAxisIndexes;
  } else if (name == "homogeneous") {
    *interpolation = MtgInterpolation::kHomogeneous;
  } else {
    return false;
  }
  return true;
}

namespace {
constexpr EnumName<MtgPlacement> kMtgPlacementNames[] = {
    {MtgPlacement::kRoot, "root"},
    {MtgPlacement::kMeasured, "measured"},
    {MtgPlacement::kInterpolated, "interpolated"},
    {MtgPlacement::kExtrapolated, "extrapolated"},
    {MtgPlacement::kBranchBase, "branch_base"}};
}  // namespace

const char* ToString(MtgPlacement placement) {
  return NameOf(kMtgPlacementNames, placement);
}

namespace {

// [m] per unit; 0 for an unknown unit name.
double MetresPerUnit(const std::string& unit) {
  if (unit == "m") return 1.0;
  if (unit == "cm") return 0.01;
  if (unit == "mm") return 0.001;
  if (unit == "0.1mm") return 0.0001;
  if (unit == "in") return 0.0254;
  return 0.0;
}

// "0.1mm", "mm", ... for a known factor, else "<f> m".
std::string UnitName(double metres) {
  for (const char* name : {"0.1mm", "mm", "cm", "m", "in"}) {
    if (std::abs(MetresPerUnit(name) - metres) <= 1e-12 * metres) return name;
  }
  std::ostringstream out;
  out << metres << " m";
  return out.str();
}

std::string Lower(std::string s) {
  for (char& c : s) {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return s;
}

bool IsWordChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
}

// Units named in the file's comments: "length_unit=mm", "units: cm",
// "diameter_unit = mm", "diameter unit: 0.1mm". Returns the line of the
// comment, 0 if none.
int UnitFromComments(const MtgDocument& doc, bool diameter, std::string* unit) {
  for (const auto& comment : doc.comments) {
    const std::string text = Lower(comment.second);
    for (size_t p = text.find("unit"); p != std::string::npos;
         p = text.find("unit", p + 1)) {
      // The word holding "unit" and the word before it say which unit.
      // Scans are bounded by kMaxKeyWord so a long comment full of "unit"
      // stays linear: a longer word is neither "diameter" nor "length".
      constexpr size_t kMaxKeyWord = 12;
      size_t b = p;
      while (b > 0 && p - b <= kMaxKeyWord && IsWordChar(text[b - 1])) --b;
      if (b > 0 && IsWordChar(text[b - 1])) continue;
      std::string prefix = text.substr(b, p - b);
      if (prefix.empty()) {
        size_t e = b;
        while (e > 0 && text[e - 1] == ' ') --e;
        size_t w = e;
        while (w > 0 && e - w <= kMaxKeyWord && IsWordChar(text[w - 1])) --w;
        if (w > 0 && IsWordChar(text[w - 1])) continue;
        prefix = text.substr(w, e - w);
      }
      while (!prefix.empty() && prefix.back() == '_') prefix.pop_back();
      const bool is_diameter = prefix == "diameter" || prefix == "diam";
      if (is_diameter != diameter) continue;
      if (!is_diameter && !prefix.empty() && prefix != "length") {
        continue;
      }
      size_t i = p + 4;
      if (i < text.size() && text[i] == 's') ++i;
      while (i < text.size() && text[i] == ' ') ++i;
      if (i >= text.size() || (text[i] != ':' && text[i] != '=')) continue;
      ++i;
      while (i < text.size() && text[i] == ' ') ++i;
      size_t j = i;
      while (j < text.size() && j - i <= kMaxKeyWord &&
             (IsWordChar(text[j]) || text[j] == '.'))
        ++j;
      const std::string value = text.substr(i, j - i);
      if (value == "mm" || value == "cm" || value == "m" || value == "in" ||
          (diameter && value == "0.1mm")) {
        *unit = value;
        return comment.first;
      }
    }
  }
  return 0;
}

// "diameter_feature=Diameter", as our writer puts it in a comment.
std::string DiameterFeatureFromComments(const MtgDocument& doc) {
  static const std::string kKey = "diameter_feature";
  for (const auto& comment : doc.comments) {
    const std::string& text = comment.second;
    const size_t p = text.find(kKey);
    if (p == std::string::npos) continue;
    size_t i = p + kKey.size();
    while (i < text.size() && text[i] == ' ') ++i;
    if (i >= text.size() || text[i] != '=') continue;
    ++i;
    while (i < text.size() && text[i] == ' ') ++i;
    size_t j = i;
    while (j < text.size() && IsWordChar(text[j])) ++j;
    if (j > i) return text.substr(i, j - i);
  }
  return "";
}

bool ParseNumber(const std::string& text, double* value) {
  const char* b = text.data();
  const char* e = b + text.size();
  if (b != e && *b == '+') ++b;
  const auto r = std::from_chars(b, e, *value);
  return r.ec == std::errc() && r.ptr == e && std::isfinite(*value);
}

}  // namespace

bool PlantFromMtgOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (scale < -1 || scale == 0) {
    return fail("scale = " + std::to_string(scale) +
                " (must be -1 for the finest scale with coordinates, or >= 1)");
  }
  if (length_unit != "auto" && MetresPerUnit(length_unit) == 0.0) {
    return fail("length_unit = '" + length_unit +
                "' (must be auto, mm, cm, m or in)");
  }
  if (length_unit == "0.1mm") {
    return fail("length_unit = '0.1mm' (must be auto, mm, cm, m or in)");
  }
  if (diameter_unit != "auto" && MetresPerUnit(diameter_unit) == 0.0) {
    return fail("diameter_unit = '" + diameter_unit +
                "' (must be auto, 0.1mm, mm, cm, m or in)");
  }
  if (plant_index < -1) {
    return fail("plant_index = " + std::to_string(plant_index) +
                " (must be -1 or a plant's index)");
  }
  for (const std::string& c : classes) {
    if (c.empty()) return fail("classes contains an empty symbol");
  }
  return true;
}

std::string PlantFromMtgSummary::BriefReport() const {
  std::ostringstream out;
  out << plant_label << " scale " << scale << ": " << nodes << " nodes ("
      << with_coordinates << " measured, " << interpolated << " interpolated, "
      << extrapolated << " extrapolated";
  if (from_branch_base > 0) out << ", " << from_branch_base << " branch_base";
  if (collapsed > 0) out << ", " << collapsed << " unplaced kept";
  out << "), " << axes << " axes, " << complexes << " complexes, " << unplaced
      << " vertices left out";
  for (const auto& kv : unplaced_reasons) {
    out << " [" << kv.first << ": " << kv.second << "]";
  }
  out << "; XX YY ZZ in " << length_unit << " (" << length_unit_source << ")";
  if (!diameter_feature.empty()) {
    out << ", " << diameter_feature << " in " << diameter_unit;
  }
  out << "; root at " << root_origin;
  return out.str();
}

std::string PlantFromMtgSummary::UnitsReport() const {
  std::string out =
      "XX YY ZZ in " + length_unit + " (" + length_unit_source + ")";
  if (!diameter_feature.empty()) {
    out += ", " + diameter_feature + " in " + diameter_unit + " (" +
           diameter_unit_source + ")";
  }
  return out;
}

std::string PlantFromMtgSummary::AssumedUnitsLine() const {
  if (!length_unit_assumed && !diameter_unit_assumed) return "";
  std::string out = "no unit declared for";
  if (length_unit_assumed) out += " XX YY ZZ";
  if (diameter_unit_assumed) {
    out +=
        std::string(length_unit_assumed ? " and" : "") + " " + diameter_feature;
  }
  out += " (no units comment";
  out += dressing_file.empty() ? ", no .drf dressing file" : "";
  out += "): assuming";
  // The sources read "assumed: <why>"; keep the why.
  auto why = [](const std::string& source) {
    const std::string prefix = "assumed: ";
    return source.rfind(prefix, 0) == 0 ? source.substr(prefix.size()) : source;
  };
  if (length_unit_assumed) {
    out += " XX YY ZZ in " + length_unit + " (" + why(length_unit_source) + ")";
  }
  if (diameter_unit_assumed) {
    out += std::string(length_unit_assumed ? "," : "") + " " +
           diameter_feature + " in " + diameter_unit + " (" +
           why(diameter_unit_source) + ")";
  }
  out += "; use --units / --diameter-units to say otherwise";
  return out;
}

namespace {

class Builder {
 public:
  Builder(const MtgDocument& doc,
          const PlantFromMtgOptions& options,
          PlantFromMtgSummary* summary)
      : doc_(doc), options_(options), summary_(summary) {}

  Status Build(PlantGraph* graph);

 private:
  Status Error(int line, const std::string& message) const {
    return Status::InvalidInput(
        FileLineMessage(doc_.source_name, line, message));
  }

  // The steps of Build, in order: each fills the members the next ones read.
  Status FindPlant();
  Status ResolveUnits();
  Status ChooseScale();
  void ReadOrganClasses();
  Status SelectVertices();
  void LinkAxes();
  Status ReadBranchBases();
  Status CheckValues();
  Status FindTrunk();
  Status PlaceRoot();
  void PlaceAxes();
  void AddRootNode(PlantGraph* g);
  Status AddComplexes(PlantGraph* g);
  Status AddNodes(PlantGraph* g);
  Status AddOrgans(PlantGraph* g);

  // What the steps share.
  void ResolveLengthUnit();
  Status FindDiameterFeature(const MtgFeature** found);
  void ResolveDiameterUnit(const MtgFeature& feature);
  Status ReadPoint(int v, bool* known, Eigen::Vector3d* p);
  Status ReadDiameter(int v, bool* known, double* radius);
  // Increment of index from the previous vertex on the axis (-1: axis base).
  double Increment(int prev, int v) const;
  void InferFathers();
  int ChainTip(int complex) const;
  void PlaceAxis(const std::vector<int>& axis,
                 const Eigen::Vector3d& base,
                 double base_radius);
  BranchType AxisBranchType(int v, int order);
  void DescribeNode(int v, PlantNode* node) const;
  void CountPlacement(int v);
  Status OrganNumber(const MtgVertex& vertex,
                     const char* name,
                     double* out,
                     bool* present) const;
  Status ReadOrganMeasures(const MtgVertex& vertex, Organ* organ) const;
  Status AddOrgan(int v, PlantGraph* g);

  const MtgDocument& doc_;
  const PlantFromMtgOptions& options_;
  PlantFromMtgSummary* summary_;

  int plant_ = -1;
  int trunk_ = -1;  // the trunk's first vertex
  int scale_ = 0;
  double length_factor_ = 0.001;  // [m] per file unit
  double diameter_factor_ = 0.0;  // [m] per file unit of the diameter
  bool diameter_is_radius_ = false;

  // Per document vertex.
  std::vector<char> in_plant_;  // a component of the plant, at any scale
  std::vector<char> selected_;  // of the plant, at the scale, of the classes
  std::vector<int> father_;     // -1: a component of the plant with no father
  std::vector<MtgEdge> edge_;
  std::vector<char> placed_;
  std::vector<Eigen::Vector3d> position_;
  std::vector<double> radius_;
  std::vector<char> radius_measured_;  // the vertex's own diameter was read
  std::vector<MtgPlacement> how_;
  std::vector<int> successor_;      // first '<' child among the selected
  std::vector<char> collapsed_;     // put at its base (keep_unplaced_axes)
  std::vector<int> complex_of_;     // its PlantComplex, -1: none
  std::vector<int> node_of_;        // its node in the graph, -1: none
  std::map<int, int> chain_start_;  // complex -> its first component
  std::map<int, Eigen::Vector3d> branch_base_;  // see kBranchBase

  // Class symbol -> organ type: entities of these classes become organs.
  std::map<std::string, OrganType> organ_classes_;
  std::vector<int> organ_vertices_;  // of the plant at the scale, file order

  Eigen::Vector3d root_position_ = Eigen::Vector3d::Zero();
  double root_radius_ = 0.0;
  bool root_radius_measured_ = false;
};

// The units: XX YY ZZ's, then the diameter feature and its unit; each says
// where it comes from (a comment, the .drf, an option, an assumption).
Status Builder::ResolveUnits() {
  ResolveLengthUnit();
  const MtgFeature* feature = nullptr;
  const Status status = FindDiameterFeature(&feature);
  if (!status.ok()) return status;
  if (!feature) return Status::Ok();
  ResolveDiameterUnit(*feature);
  return Status::Ok();
}

// The unit of XX YY ZZ: a units comment wins over the option; mm assumed.
void Builder::ResolveLengthUnit() {
  std::string unit;
  const int line = UnitFromComments(doc_, false, &unit);
  if (line > 0) {
    summary_->length_unit = unit;
    summary_->length_unit_source = "comment line " + std::to_string(line);
    if (options_.length_unit != "auto" && options_.length_unit != unit) {
      summary_->unit_option_overridden =
          "length unit " + options_.length_unit +
          " ignored: " + doc_.source_name + " declares " + unit +
          " (comment line " + std::to_string(line) + ")";
    }
  } else if (options_.length_unit != "auto") {
    summary_->length_unit = options_.length_unit;
    summary_->length_unit_source = "option";
  } else {
    summary_->length_unit = "mm";
    summary_->length_unit_source =
        "assumed: the unit of digitized MTG files such as agraf";
    summary_->length_unit_assumed = true;
  }
  length_factor_ = MetresPerUnit(summary_->length_unit);
  if (options_.dressing_found) {
    summary_->dressing_file = options_.dressing.source_name;
  }
}

// The diameter feature: the option's, the one our writer names in a comment,
// else the first of the usual names (a radius feature is doubled); *found is
// null when there is none.
Status Builder::FindDiameterFeature(const MtgFeature** found) {
  const MtgFeature* feature = nullptr;
  if (!options_.diameter_feature.empty()) {
    feature = doc_.FindFeature(options_.diameter_feature);
    if (!feature) {
      return Status::InvalidInput(doc_.source_name + ": diameter feature '" +
                                  options_.diameter_feature +
                                  "' is not declared in FEATURES:");
    }
  } else {
    // Our writer names its diameter column in a comment.
    const std::string named = DiameterFeatureFromComments(doc_);
    if (!named.empty()) feature = doc_.FindFeature(named);
  }
  if (!feature) {
    for (const char* name : {"TopDia", "TopDiameter", "Diameter", "diameter",
                             "topdiameter", "TopDiam", "Diam"}) {
      feature = doc_.FindFeature(name);
      if (feature) break;
    }
    if (!feature) {
      for (const char* name : {"radius", "Radius"}) {
        feature = doc_.FindFeature(name);
        if (feature) {
          diameter_is_radius_ = true;
          break;
        }
      }
    }
  }
  *found = feature;
  return Status::Ok();
}

// The diameter's unit: a comment, the .drf dressing file, the option, tenths
// of the length unit for INT diameters, else the length unit.
void Builder::ResolveDiameterUnit(const MtgFeature& feature) {
  summary_->diameter_feature = feature.name;
  const DressingFile& drf = options_.dressing;
  std::string dunit;
  const int dline = UnitFromComments(doc_, true, &dunit);
  if (dline > 0) {
    diameter_factor_ = MetresPerUnit(dunit);
    summary_->diameter_unit_source = "comment line " + std::to_string(dline);
  } else if (options_.dressing_found &&
             (drf.diameter_unit > 0.0 || drf.length_unit > 0.0)) {
    diameter_factor_ = length_factor_ * drf.DiameterPerLengthUnit();
    std::ostringstream why;
    // The file name only: this text goes into outputs.
    const size_t slash = drf.source_name.find_last_of('/');
    why << (slash == std::string::npos ? drf.source_name
                                       : drf.source_name.substr(slash + 1));
    if (drf.diameter_unit_line > 0) {
      why << " line " << drf.diameter_unit_line
          << ": DiameterUnit = " << drf.diameter_unit;
    }
    if (drf.length_unit_line > 0) {
      why << (drf.diameter_unit_line > 0 ? ", " : " ") << "line "
          << drf.length_unit_line << ": LengthUnit = " << drf.length_unit;
    }
    summary_->diameter_unit_source = why.str();
  } else if (options_.diameter_unit != "auto") {
    diameter_factor_ = MetresPerUnit(options_.diameter_unit);
    summary_->diameter_unit_source = "option";
  } else if (feature.type == "INT") {
    // agraf.drf and walnut.drf: DiameterUnit = 10, integer diameters in
    // tenths of the length unit.
    diameter_factor_ = 0.1 * length_factor_;
    summary_->diameter_unit_source =
        "assumed: integer diameters in tenths of the length unit, as agraf.drf "
        "and walnut.drf say (DiameterUnit = 10)";
    summary_->diameter_unit_assumed = true;
  } else {
    diameter_factor_ = length_factor_;
    summary_->diameter_unit_source =
        "the length unit: OpenAlea's default DiameterUnit = 1";
  }
  if (diameter_is_radius_) {
    summary_->diameter_unit_source += "; a radius, doubled";
  }
  summary_->diameter_unit = UnitName(diameter_factor_);
  summary_->diameter_metres_per_unit = diameter_factor_;
}

Status Builder::ReadPoint(int v, bool* known, Eigen::Vector3d* p) {
  const MtgVertex& vertex = doc_.vertices[v];
  static const char* const kNames[3] = {"XX", "YY", "ZZ"};
  int present = 0;
  for (int i = 0; i < 3; ++i) {
    const auto it = vertex.features.find(kNames[i]);
    if (it == vertex.features.end()) continue;
    double value = 0.0;
    if (!ParseNumber(it->second, &value)) {
      return Error(vertex.line, std::string(kNames[i]) + " of " + vertex.label +
                                    " is not a number: '" + it->second + "'");
    }
    (*p)[i] = value * length_factor_;
    ++present;
  }
  *known = present == 3;
  if (present > 0 && present < 3 && summary_) {
    summary_->warnings.push_back(doc_.source_name + ":" +
                                 std::to_string(vertex.line) + ": " +
                                 vertex.label +
                                 " has only some of XX YY ZZ; treated as "
                                 "without coordinates");
  }
  return Status::Ok();
}

Status Builder::ReadDiameter(int v, bool* known, double* radius) {
  *known = false;
  if (summary_->diameter_feature.empty()) return Status::Ok();
  const MtgVertex& vertex = doc_.vertices[v];
  const auto it = vertex.features.find(summary_->diameter_feature);
  if (it == vertex.features.end()) return Status::Ok();
  double value = 0.0;
  if (!ParseNumber(it->second, &value)) {
    return Error(vertex.line, summary_->diameter_feature + " of " +
                                  vertex.label + " is not a number: '" +
                                  it->second + "'");
  }
  if (value <= 0.0) return Status::Ok();  // 0 or negative: not measured
  *radius = value * diameter_factor_ * (diameter_is_radius_ ? 1.0 : 0.5);
  *known = true;
  return Status::Ok();
}

double Builder::Increment(int prev, int v) const {
  if (options_.interpolation == MtgInterpolation::kHomogeneous) return 1.0;
  const int index = doc_.vertices[v].index;
  if (index < 0) return 1.0;
  const int prev_index = prev >= 0 ? doc_.vertices[prev].index : 0;
  // AMAPmod UseAxisIndexes: the index increment; on a decrease (a new growth
  // unit) it counts from 0.
  if (prev_index >= 0 && index > prev_index) return index - prev_index;
  return std::max(1, index);
}

// The tip of the '<' chain of a complex's components at the scale: where a
// component of its successor (or branch) is borne when the file leaves that
// edge implicit ("U1<U2" then "U2/E1").
int Builder::ChainTip(int complex) const {
  const auto it = chain_start_.find(complex);
  if (it == chain_start_.end()) return -1;
  int tip = it->second;
  while (successor_[tip] >= 0) tip = successor_[tip];
  return tip;
}

void Builder::InferFathers() {
  const int n = static_cast<int>(doc_.vertices.size());
  // First component (at the scale) of every complex: the first selected
  // vertex under it whose father is not under it.
  for (int v = 0; v < n; ++v) {
    if (!selected_[v]) continue;
    const int p = father_[v];
    for (int a = doc_.vertices[v].complex; a >= 0;
         a = doc_.vertices[a].complex) {
      if (p >= 0 && doc_.ComplexAtScale(p, doc_.vertices[a].scale) == a) {
        continue;
      }
      chain_start_.emplace(a, v);
    }
  }
  for (int v = 0; v < n; ++v) {
    if (!selected_[v] || father_[v] >= 0) continue;
    for (int c = doc_.vertices[v].complex; c >= 0 && c != plant_;
         c = doc_.vertices[c].complex) {
      const int pc = doc_.vertices[c].parent;
      if (pc < 0) continue;
      const int tip = ChainTip(pc);
      if (tip >= 0 && tip < v) {
        father_[v] = tip;
        edge_[v] = doc_.vertices[c].edge;
        ++summary_->parents_inferred;
      }
      break;
    }
  }
}

// Radii along an axis: linear in the cumulated index increments `cum`
// between the known ones (known_r), from the bearer's radius at the base;
// constant after the last known one (0 when none is).
void InterpolateRadii(const std::vector<double>& cum,
                      const std::vector<char>& known_r,
                      double base_radius,
                      std::vector<double>* radii) {
  std::vector<double>& r = *radii;
  const int n = static_cast<int>(cum.size());
  int last_r = -1;
  for (int i = 0; i < n; ++i) {
    if (!known_r[i]) continue;
    const double from = last_r >= 0 ? r[last_r] : base_radius;
    const double c0 = last_r >= 0 ? cum[last_r] : 0.0;
    for (int j = last_r + 1; j < i; ++j) {
      r[j] = from > 0.0 ? from + (cum[j] - c0) / (cum[i] - c0) * (r[i] - from)
                        : r[i];
    }
    last_r = i;
  }
  for (int j = last_r + 1; j < n; ++j) {
    r[j] = last_r >= 0 ? r[last_r] : 0.0;
  }
}

void Builder::PlaceAxis(const std::vector<int>& axis,
                        const Eigen::Vector3d& base,
                        double base_radius) {
  const int n = static_cast<int>(axis.size());
  std::vector<double> inc(n), cum(n);
  for (int i = 0; i < n; ++i) {
    inc[i] = Increment(i > 0 ? axis[i - 1] : -1, axis[i]);
    cum[i] = inc[i] + (i > 0 ? cum[i - 1] : 0.0);
  }
  std::vector<char> known(n, 0), known_r(n, 0);
  std::vector<Eigen::Vector3d> p(n, Eigen::Vector3d::Zero());
  std::vector<double> r(n, 0.0);
  for (int i = 0; i < n; ++i) {
    bool k = false;
    ReadPoint(axis[i], &k, &p[i]);  // errors were reported by CheckValues
    known[i] = k;

    bool kr = false;
    ReadDiameter(axis[i], &kr, &r[i]);
    known_r[i] = kr;
  }
  // An axis without a point of its own may still be placed by the insertion
  // points of the units it bears (kBranchBase); an axis with points ignores
  // them, as PlantFrame does.
  if (std::find(known.begin(), known.end(), 1) == known.end()) {
    for (int i = 0; i < n; ++i) {
      const auto hint = branch_base_.find(axis[i]);
      if (hint != branch_base_.end()) {
        known[i] = 2;
        p[i] = hint->second;
      }
    }
  }
  // Positions: interpolate from the base (or the previous known top) to each
  // known top, weighted by the index increments; extrapolate after the last.
  int last = -1;  // index of the previous known point, -1 = base
  bool any = false;
  for (int i = 0; i < n; ++i) {
    if (!known[i]) continue;
    any = true;
    const Eigen::Vector3d from = last >= 0 ? p[last] : base;
    const double c0 = last >= 0 ? cum[last] : 0.0;
    for (int j = last + 1; j < i; ++j) {
      const double t = (cum[j] - c0) / (cum[i] - c0);
      p[j] = from + t * (p[i] - from);
      how_[axis[j]] = MtgPlacement::kInterpolated;
    }
    how_[axis[i]] =
        known[i] == 1 ? MtgPlacement::kMeasured : MtgPlacement::kBranchBase;
    last = i;
  }
  if (!any) {
    if (!options_.keep_unplaced_axes) return;
    for (int i = 0; i < n; ++i) {
      p[i] = base;
      how_[axis[i]] = MtgPlacement::kExtrapolated;
      collapsed_[axis[i]] = 1;
    }
  } else if (last + 1 < n) {
    const Eigen::Vector3d prev = last > 0 ? p[last - 1] : base;
    const Eigen::Vector3d step = (p[last] - prev) / inc[last];
    for (int j = last + 1; j < n; ++j) {
      p[j] = p[j - 1] + step * inc[j];
      how_[axis[j]] = MtgPlacement::kExtrapolated;
    }
  }
  InterpolateRadii(cum, known_r, base_radius, &r);
  for (int i = 0; i < n; ++i) {
    placed_[axis[i]] = 1;
    position_[axis[i]] = p[i];
    radius_[axis[i]] = r[i];
    radius_measured_[axis[i]] = known_r[i];
  }
}

// The plant: the first scale-1 vertex (or the one of options.plant_index).
Status Builder::FindPlant() {
  const int n = static_cast<int>(doc_.vertices.size());
  summary_->vertices = n;
  for (int v = 0; v < n; ++v) {
    const MtgVertex& vertex = doc_.vertices[v];
    if (vertex.scale != 1) continue;
    ++summary_->plants;
    if (plant_ < 0 &&
        (options_.plant_index < 0 || vertex.index == options_.plant_index)) {
      plant_ = v;
    }
  }
  if (plant_ < 0) {
    return Status::InvalidInput(
        doc_.source_name + ": " +
        (options_.plant_index < 0
             ? std::string("no plant (no entity of scale 1)")
             : "no plant with index " + std::to_string(options_.plant_index)));
  }
  summary_->plant_label = doc_.vertices[plant_].label;
  return Status::Ok();
}

// The scale: the finest one of the plant that carries coordinates, refused
// when only coarse vertices have them (the plant would collapse).
Status Builder::ChooseScale() {
  const int n = static_cast<int>(doc_.vertices.size());
  in_plant_.assign(n, 0);
  int finest = 0, finest_xyz = 0;
  for (int v = 0; v < n; ++v) {
    if (doc_.ComplexAtScale(v, 1) != plant_) continue;
    in_plant_[v] = 1;
    const MtgVertex& vertex = doc_.vertices[v];
    finest = std::max(finest, vertex.scale);
    bool known = false;
    Eigen::Vector3d p;
    const Status status = ReadPoint(v, &known, &p);
    if (!status.ok()) return status;
    if (known) finest_xyz = std::max(finest_xyz, vertex.scale);
  }
  scale_ = options_.scale > 0 ? options_.scale
                              : (finest_xyz > 0 ? finest_xyz : finest);
  summary_->scale = scale_;
  if (options_.scale <= 0 && finest_xyz > 0 && finest_xyz < finest) {
    // Only coarse vertices (e.g. the plant itself) carry coordinates: taking
    // them would silently collapse the plant to a point or two.
    int at_scale = 0, at_finest = 0;
    for (int v = 0; v < n; ++v) {
      if (!in_plant_[v]) continue;
      at_scale += doc_.vertices[v].scale == scale_;
      at_finest += doc_.vertices[v].scale == finest;
    }
    if (at_scale <= 1) {
      return Status::InvalidInput(
          doc_.source_name + ": none of the " + std::to_string(at_finest) +
          " entities at scale " + std::to_string(finest) +
          " has XX YY ZZ coordinates (only " + std::to_string(at_scale) +
          " vertex at scale " + std::to_string(scale_) +
          " has them); the plant would collapse to its root");
    }
  }
  return Status::Ok();
}

// Organ classes: the file's own declaration ("plantkit: organ_classes=" in a
// comment, as our writer puts it), then the options, which win.
void Builder::ReadOrganClasses() {
  for (const auto& comment : doc_.comments) {
    const std::string key = "plantkit: organ_classes=";
    const size_t at = comment.second.find(key);
    if (at == std::string::npos) continue;
    std::string list = comment.second.substr(at + key.size());
    list = list.substr(0, list.find_first_of(" \t\r"));
    size_t start = 0;
    while (start <= list.size()) {
      const size_t comma = std::min(list.find(',', start), list.size());
      const std::string item = list.substr(start, comma - start);
      const size_t colon = item.find(':');
      OrganType type;
      if (colon != std::string::npos &&
          FromString(item.substr(colon + 1), &type) && IsPlantOrganType(type)) {
        organ_classes_[item.substr(0, colon)] = type;
      }
      start = comma + 1;
    }
  }
  for (const auto& kv : options_.organ_classes)
    organ_classes_[kv.first] = kv.second;
}

// The vertices of the plant at the scale: organ entities set aside, the
// others selected unless their class is not or their bearer was left out.
Status Builder::SelectVertices() {
  const int n = static_cast<int>(doc_.vertices.size());
  selected_.assign(n, 0);
  father_.assign(n, -1);
  edge_.assign(n, MtgEdge::kNone);
  for (int v = 0; v < n; ++v) {
    const MtgVertex& vertex = doc_.vertices[v];
    if (!in_plant_[v] || vertex.scale != scale_) continue;
    if (organ_classes_.count(vertex.symbol)) {
      organ_vertices_.push_back(v);
      continue;
    }
    ++summary_->vertices_at_scale;
    if (!options_.classes.empty() &&
        std::find(options_.classes.begin(), options_.classes.end(),
                  vertex.symbol) == options_.classes.end()) {
      ++summary_->unplaced;
      ++summary_->unplaced_reasons["class not selected"];
      continue;
    }
    if (vertex.parent >= 0 && !selected_[vertex.parent]) {
      ++summary_->unplaced;
      ++summary_->unplaced_reasons["borne by a vertex left out"];
      continue;
    }
    selected_[v] = 1;
    father_[v] = vertex.parent;
    edge_[v] = vertex.edge;
  }
  if (summary_->vertices_at_scale == 0) {
    return Status::InvalidInput(
        doc_.source_name + ": plant " + summary_->plant_label +
        " has no entity at scale " + std::to_string(scale_));
  }
  return Status::Ok();
}

// The axes: successor chains among the selected, then the fathers the file
// leaves implicit (InferFathers), then the chains again; a second '<' child
// is read as a branch.
void Builder::LinkAxes() {
  const int n = static_cast<int>(doc_.vertices.size());
  successor_.assign(n, -1);
  for (int v = 0; v < n; ++v) {
    if (selected_[v] && father_[v] >= 0 && edge_[v] == MtgEdge::kSuccessor &&
        successor_[father_[v]] < 0) {
      successor_[father_[v]] = v;
    }
  }
  InferFathers();
  successor_.assign(n, -1);
  for (int v = 0; v < n; ++v) {
    if (!selected_[v] || father_[v] < 0) continue;
    if (edge_[v] == MtgEdge::kSuccessor) {
      if (successor_[father_[v]] < 0) {
        successor_[father_[v]] = v;
      } else {
        // A second '<' child: keep it as a branch.
        edge_[v] = MtgEdge::kBranch;
        summary_->warnings.push_back(
            doc_.source_name + ":" + std::to_string(doc_.vertices[v].line) +
            ": " + doc_.vertices[v].label + " is a second '<' successor of " +
            doc_.vertices[father_[v]].label + "; read as a branch '+'");
      }
    } else if (edge_[v] != MtgEdge::kBranch) {
      edge_[v] = MtgEdge::kBranch;
    }
  }
}

// Tops known from the insertion point of a unit borne there (kBranchBase):
// the first point found up a borne unit's complexes, kept for its bearer.
Status Builder::ReadBranchBases() {
  const int n = static_cast<int>(doc_.vertices.size());
  Status status;
  for (int w = 0; w < n; ++w) {
    if (!selected_[w] || father_[w] < 0) continue;
    for (int a = doc_.vertices[w].complex; a >= 0 && a != plant_;
         a = doc_.vertices[a].complex) {
      const auto it = chain_start_.find(a);
      if (it == chain_start_.end() || it->second != w) break;
      bool known = false;
      Eigen::Vector3d p;
      status = ReadPoint(a, &known, &p);
      if (!status.ok()) return status;
      if (known) {
        branch_base_.emplace(father_[w], p);
        break;
      }
    }
  }
  return Status::Ok();
}

// Every coordinate and diameter of the selected vertices read once, so that
// a bad value fails here, naming its line, before anything is placed.
Status Builder::CheckValues() {
  const int n = static_cast<int>(doc_.vertices.size());
  Status status;
  for (int v = 0; v < n; ++v) {
    if (!selected_[v]) continue;
    bool known = false;
    Eigen::Vector3d p;
    status = ReadPoint(v, &known, &p);
    if (!status.ok()) return status;
    double r = 0.0;
    status = ReadDiameter(v, &known, &r);
    if (!status.ok()) return status;
  }
  return Status::Ok();
}

// The trunk: the first component of the plant without a father.
Status Builder::FindTrunk() {
  const int n = static_cast<int>(doc_.vertices.size());
  for (int v = 0; v < n && trunk_ < 0; ++v) {
    if (selected_[v] && father_[v] < 0) trunk_ = v;
  }
  if (trunk_ < 0) {
    return Status::InvalidInput(
        doc_.source_name + ": plant " + summary_->plant_label +
        " has no first component at scale " + std::to_string(scale_));
  }
  return Status::Ok();
}

// The root (the trunk's base): the XX YY ZZ and diameter of the nearest
// complex of the trunk that has them, else the origin; a BottomDiameter on
// the trunk or its complexes wins for the radius.
Status Builder::PlaceRoot() {
  Status status;
  summary_->root_origin = "origin (0,0,0): no complex of " +
                          doc_.vertices[trunk_].label + " has XX YY ZZ";
  for (int c = doc_.vertices[trunk_].complex; c >= 0;
       c = doc_.vertices[c].complex) {
    bool known = false;
    Eigen::Vector3d p;
    status = ReadPoint(c, &known, &p);
    if (!status.ok()) return status;
    if (!known) continue;
    root_position_ = p;
    summary_->root_origin = "XX YY ZZ of " + doc_.vertices[c].label +
                            " (line " + std::to_string(doc_.vertices[c].line) +
                            ")";
    bool known_r = false;
    double r = 0.0;
    status = ReadDiameter(c, &known_r, &r);
    if (!status.ok()) return status;
    if (known_r) {
      root_radius_ = r;
      root_radius_measured_ = true;
    }
    break;
  }
  // A BottomDiameter on the trunk's first component (or its complexes, as
  // PlantFrame propagates it) is the root's diameter.
  for (int c = trunk_; c >= 0; c = doc_.vertices[c].complex) {
    const auto it = doc_.vertices[c].features.find("BottomDiameter");
    double value = 0.0;
    if (it != doc_.vertices[c].features.end() &&
        ParseNumber(it->second, &value) && value > 0.0 &&
        diameter_factor_ > 0.0) {
      root_radius_ = 0.5 * value * diameter_factor_;
      root_radius_measured_ = true;
      break;
    }
  }
  return Status::Ok();
}

// Place axis by axis, in file order of their first vertex: a bearer's axis
// starts before anything it bears. Axes that cannot be placed are counted.
void Builder::PlaceAxes() {
  const int n = static_cast<int>(doc_.vertices.size());
  placed_.assign(n, 0);
  position_.assign(n, Eigen::Vector3d::Zero());
  radius_.assign(n, 0.0);
  radius_measured_.assign(n, 0);
  how_.assign(n, MtgPlacement::kMeasured);
  collapsed_.assign(n, 0);
  for (int v = 0; v < n; ++v) {
    if (!selected_[v]) continue;
    const bool starts_axis = father_[v] < 0 || edge_[v] == MtgEdge::kBranch;
    if (!starts_axis) continue;
    std::vector<int> axis;
    for (int k = v; k >= 0; k = successor_[k]) axis.push_back(k);
    if (father_[v] >= 0 && !placed_[father_[v]]) {
      summary_->unplaced += static_cast<int>(axis.size());
      summary_->unplaced_reasons["borne by an axis left out"] +=
          static_cast<int>(axis.size());
      continue;
    }
    const Eigen::Vector3d base =
        father_[v] >= 0 ? position_[father_[v]] : root_position_;
    const double base_radius =
        father_[v] >= 0 ? radius_[father_[v]] : root_radius_;
    PlaceAxis(axis, base, base_radius);
    if (!placed_[v]) {
      summary_->unplaced += static_cast<int>(axis.size());
      summary_->unplaced_reasons["axis without coordinates"] +=
          static_cast<int>(axis.size());
    }
  }
  if (root_radius_ <= 0.0 && placed_[trunk_]) root_radius_ = radius_[trunk_];
}

// The root node: at the root's place, its radius measured (a diameter or
// BottomDiameter read) or derived (from the trunk).
void Builder::AddRootNode(PlantGraph* g) {
  g->AddRoot(root_position_, root_radius_, BranchType::kTrunk);
  if (root_radius_measured_) {
    g->mutable_node(0).radius_source = ValueSource::kMeasured;
  } else if (root_radius_ > 0.0) {
    g->mutable_node(0).radius_source = ValueSource::kDerived;
  }
  summary_->placement.assign(1, MtgPlacement::kRoot);
  summary_->vertex_of_node.assign(1, -1);
}

// The coarser scales: every vertex of the plant above the node scale
// becomes a PlantComplex, so a writer can give the decomposition back.
// File order puts a vertex's complex and parent before it.
Status Builder::AddComplexes(PlantGraph* g) {
  const int n = static_cast<int>(doc_.vertices.size());
  Status status;
  complex_of_.assign(n, -1);
  for (int v = 0; v < n; ++v) {
    const MtgVertex& vertex = doc_.vertices[v];
    if (!in_plant_[v] || vertex.scale >= scale_) continue;
    PlantComplex c;
    c.scale = vertex.scale;
    c.label = vertex.label;
    c.complex = vertex.complex >= 0 ? complex_of_[vertex.complex] : -1;
    c.parent = vertex.parent >= 0 ? complex_of_[vertex.parent] : -1;
    c.edge = vertex.edge == MtgEdge::kBranch ? EdgeType::kBranch
                                             : EdgeType::kSuccessor;
    bool known_p = false, known_r = false;
    Eigen::Vector3d p;
    status = ReadPoint(v, &known_p, &p);
    if (!status.ok()) return status;
    if (known_p) c.position = p;
    double r = 0.0;
    status = ReadDiameter(v, &known_r, &r);
    if (!status.ok()) return status;
    if (known_r) c.radius = r;
    for (const auto& kv : vertex.features) {
      const bool is_point =
          kv.first == "XX" || kv.first == "YY" || kv.first == "ZZ";
      // As for nodes, the diameter is `radius` (0 or less: not measured).
      if ((is_point && known_p) || kv.first == summary_->diameter_feature) {
        continue;
      }
      c.features[kv.first] = kv.second;
    }
    complex_of_[v] = g->AddComplex(c);
  }
  summary_->complexes = static_cast<int>(g->complexes().size());
  return Status::Ok();
}

// The branch type of the axis starting at v, of branch order `order`: a
// BranchType (or branch_type) feature on any vertex of the axis, by name or
// code, wins over the order's default.
BranchType Builder::AxisBranchType(int v, int order) {
  BranchType type = DefaultBranchTypeForOrder(order);
  for (int k = v; k >= 0; k = successor_[k]) {
    const auto& f = doc_.vertices[k].features;
    auto it = f.find("BranchType");
    if (it == f.end()) it = f.find("branch_type");
    if (it == f.end()) continue;
    BranchType parsed;
    int code = 0;
    const auto r = std::from_chars(it->second.data(),
                                   it->second.data() + it->second.size(), code);
    if (FromString(it->second, &parsed)) {
      type = parsed;
    } else if (r.ec == std::errc() &&
               r.ptr == it->second.data() + it->second.size() && code >= 0 &&
               code <= 100000) {
      type = static_cast<BranchType>(code);
    } else {
      summary_->warnings.push_back(
          doc_.source_name + ":" + std::to_string(doc_.vertices[k].line) +
          ": unknown branch type '" + it->second + "'");
    }
    break;
  }
  return type;
}

// The node of v: its label and complex, where its position and radius come
// from, and the vertex's other features kept as strings.
void Builder::DescribeNode(int v, PlantNode* node) const {
  const MtgVertex& vertex = doc_.vertices[v];
  const std::string& dia = summary_->diameter_feature;
  node->label = vertex.label;
  if (vertex.complex >= 0) node->complex = complex_of_[vertex.complex];
  switch (how_[v]) {
    case MtgPlacement::kInterpolated:
      node->position_source = PositionSource::kInterpolated;
      break;
    case MtgPlacement::kExtrapolated:
      node->position_source = collapsed_[v] ? PositionSource::kUnplaced
                                            : PositionSource::kExtrapolated;
      break;
    default:
      node->position_source = PositionSource::kMeasured;
  }
  // A diameter of the vertex itself is measured; one spread from a
  // neighbour is derived.
  node->radius_source = radius_measured_[v]  ? ValueSource::kMeasured
                        : node->radius > 0.0 ? ValueSource::kDerived
                                             : ValueSource::kUnknown;
  for (const auto& kv : vertex.features) {
    if (kv.first == "XX" || kv.first == "YY" || kv.first == "ZZ" ||
        kv.first == dia || kv.first == "BranchType" ||
        kv.first == "branch_type") {
      continue;
    }
    // Our writer's flag for positions that were not measured.
    PositionSource source;
    if (kv.first == "PositionSource" && FromString(kv.second, &source)) {
      if (node->position_source == PositionSource::kMeasured) {
        node->position_source = source;
      }
      continue;
    }
    node->features[kv.first] = kv.second;
  }
}

// The summary's record of the node of v: its placement and the counts.
void Builder::CountPlacement(int v) {
  summary_->placement.push_back(how_[v]);
  summary_->vertex_of_node.push_back(v);
  switch (how_[v]) {
    case MtgPlacement::kMeasured:
      ++summary_->with_coordinates;
      break;
    case MtgPlacement::kInterpolated:
      ++summary_->interpolated;
      break;
    case MtgPlacement::kExtrapolated:
      ++(collapsed_[v] ? summary_->collapsed : summary_->extrapolated);
      break;
    case MtgPlacement::kBranchBase:
      ++summary_->from_branch_base;
      break;
    case MtgPlacement::kRoot:
      break;
  }
}

// The nodes, in file order (fathers come first): one per placed vertex, on
// its father's node (the trunk and fatherless axes on the root), the branch
// order counted along '+' edges, the branch type kept along '<' edges.
Status Builder::AddNodes(PlantGraph* g) {
  const int n = static_cast<int>(doc_.vertices.size());
  node_of_.assign(n, -1);
  std::vector<int> order_of(n, 0);
  std::vector<BranchType> type_of(n, BranchType::kTrunk);
  for (int v = 0; v < n; ++v) {
    if (!selected_[v] || !placed_[v]) continue;
    int parent = 0;
    EdgeType edge = EdgeType::kBranch;
    int order = 1;
    if (v == trunk_) {
      edge = EdgeType::kSuccessor;
      order = 0;
    } else if (father_[v] >= 0) {
      parent = node_of_[father_[v]];
      edge = edge_[v] == MtgEdge::kSuccessor ? EdgeType::kSuccessor
                                             : EdgeType::kBranch;
      order = order_of[father_[v]] + (edge == EdgeType::kBranch ? 1 : 0);
    } else if (g->Successor(0) < 0) {
      edge = EdgeType::kSuccessor;
      order = 0;
    }
    const BranchType type = edge == EdgeType::kSuccessor && father_[v] >= 0
                                ? type_of[father_[v]]
                                : AxisBranchType(v, order);
    const int id = g->AddNode(parent, edge, position_[v], radius_[v], type);
    node_of_[v] = id;
    order_of[v] = order;
    type_of[v] = type;
    DescribeNode(v, &g->mutable_node(id));
    CountPlacement(v);
  }
  // Entities without any coordinates used to collapse silently onto the root
  // (every node at the same point).
  if (summary_->with_coordinates == 0 && summary_->vertices_at_scale > 0) {
    return Status::InvalidInput(
        doc_.source_name + ": none of the " +
        std::to_string(summary_->vertices_at_scale) + " entities at scale " +
        std::to_string(scale_) +
        " can be placed (no XX YY ZZ coordinates on them or their axes); "
        "the plant would collapse to its root");
  }
  return Status::Ok();
}

// A numeric feature of an organ entity; *present false when it is absent or
// empty.
Status Builder::OrganNumber(const MtgVertex& vertex,
                            const char* name,
                            double* out,
                            bool* present) const {
  *present = false;
  const auto it = vertex.features.find(name);
  if (it == vertex.features.end() || it->second.empty()) return Status::Ok();
  if (!ParseNumber(it->second, out)) {
    return Error(vertex.line, std::string(name) + " of " + vertex.label +
                                  " is not a number: '" + it->second + "'");
  }
  *present = true;
  return Status::Ok();
}

// An organ's own measures: its base (BaseXX BaseYY BaseZZ; else its bearer's
// node), length and width in the length unit, angles in degrees.
Status Builder::ReadOrganMeasures(const MtgVertex& vertex, Organ* organ) const {
  Status st;
  bool present = false;
  double b[3];
  int base_known = 0;
  const char* const kBase[3] = {"BaseXX", "BaseYY", "BaseZZ"};
  for (int k = 0; k < 3; ++k) {
    st = OrganNumber(vertex, kBase[k], &b[k], &present);
    if (!st.ok()) return st;
    base_known += present;
  }
  if (base_known == 3) {
    organ->position = Eigen::Vector3d(b[0], b[1], b[2]) * length_factor_;
    // The writer puts the base as the top of an organ without a tip (a
    // measured tip is never on its base): no tip.
    if (organ->tip && *organ->tip == organ->position) organ->tip.reset();
  }
  double value = 0.0;
  st = OrganNumber(vertex, "Length", &value, &present);
  if (!st.ok()) return st;
  if (present && value >= 0) organ->length = value * length_factor_;
  st = OrganNumber(vertex, "Width", &value, &present);
  if (!st.ok()) return st;
  if (present && value >= 0) organ->width = value * length_factor_;
  if (organ->length > 0 || organ->width > 0)
    organ->size_source = ValueSource::kMeasured;
  constexpr double kRad = 3.14159265358979323846 / 180.0;
  struct Angle {
    const char* name;
    std::optional<double>* out;
  };
  for (const Angle& a :
       {Angle{"Inclination", &organ->inclination},
        Angle{"Azimuth", &organ->azimuth}, Angle{"Roll", &organ->roll}}) {
    st = OrganNumber(vertex, a.name, &value, &present);
    if (!st.ok()) return st;
    if (present) *a.out = value * kRad;
  }
  return Status::Ok();
}

// The organ of entity v on the node of its bearer (counted as unplaced when
// the bearer was left out); its features other than the measures kept.
Status Builder::AddOrgan(int v, PlantGraph* g) {
  const MtgVertex& vertex = doc_.vertices[v];
  const int bearer = vertex.parent;
  if (bearer < 0 || node_of_[bearer] < 0) {
    ++summary_->unplaced_organs;
    return Status::Ok();
  }
  Organ organ;
  organ.type = organ_classes_.at(vertex.symbol);
  organ.node = g->id_of(node_of_[bearer]);
  organ.label = vertex.label;
  organ.position = g->node(node_of_[bearer]).position;
  bool known = false;
  Eigen::Vector3d top;
  Status st = ReadPoint(v, &known, &top);
  if (!st.ok()) return st;
  if (known) organ.tip = top;
  st = ReadOrganMeasures(vertex, &organ);
  if (!st.ok()) return st;
  for (const auto& kv : vertex.features) {
    static const char* const kOwn[] = {
        "XX",     "YY",    "ZZ",          "BaseXX",  "BaseYY", "BaseZZ",
        "Length", "Width", "Inclination", "Azimuth", "Roll"};
    if (std::find(std::begin(kOwn), std::end(kOwn), kv.first) != std::end(kOwn))
      continue;
    organ.features[kv.first] = kv.second;
  }
  g->AddOrgan(organ);
  ++summary_->organs;
  return Status::Ok();
}

// Organs on the nodes of their bearers, in file order.
Status Builder::AddOrgans(PlantGraph* g) {
  for (int v : organ_vertices_) {
    const Status status = AddOrgan(v, g);
    if (!status.ok()) return status;
  }
  return Status::Ok();
}

// The plant as a PlantGraph, step by step; *graph is set only when every
// step succeeded.
Status Builder::Build(PlantGraph* graph) {
  // What to read: the plant, its units, the scale, the vertices.
  Status status = FindPlant();
  if (!status.ok()) return status;
  status = ResolveUnits();
  if (!status.ok()) return status;
  status = ChooseScale();
  if (!status.ok()) return status;
  ReadOrganClasses();
  status = SelectVertices();
  if (!status.ok()) return status;

  // Axes and places, on the document's vertices.
  LinkAxes();
  status = ReadBranchBases();
  if (!status.ok()) return status;
  status = CheckValues();
  if (!status.ok()) return status;
  status = FindTrunk();
  if (!status.ok()) return status;
  status = PlaceRoot();
  if (!status.ok()) return status;
  PlaceAxes();

  // The graph, in file order (fathers come first).
  PlantGraph g;
  AddRootNode(&g);
  status = AddComplexes(&g);
  if (!status.ok()) return status;
  status = AddNodes(&g);
  if (!status.ok()) return status;
  status = AddOrgans(&g);
  if (!status.ok()) return status;
  summary_->nodes = g.size();
  summary_->axes = static_cast<int>(g.Axes().size());
  *graph = std::move(g);
  return Status::Ok();
}

}  // namespace

Status PlantGraphFromMtg(const MtgDocument& document,
                         const PlantFromMtgOptions& options,
                         PlantGraph* graph,
                         PlantFromMtgSummary* summary) {
  std::string why;
  if (!options.IsValid(&why)) {
    return Status::InvalidInput("PlantFromMtgOptions: " + why);
  }
  PlantFromMtgSummary local;
  PlantFromMtgSummary* s = summary ? summary : &local;
  *s = PlantFromMtgSummary();
  Builder builder(document, options, s);
  return builder.Build(graph);
}

Status ReadPlantGraphFromMtgFile(const std::string& path,
                                 const PlantFromMtgOptions& options,
                                 PlantGraph* graph,
                                 PlantFromMtgSummary* summary) {
  MtgDocument document;
  Status status = ReadMtg(path, &document);
  if (!status.ok()) return status;
  if (options.dressing_found) {
    return PlantGraphFromMtg(document, options, graph, summary);
  }
  PlantFromMtgOptions with_dressing = options;
  const std::string drf = FindDressingFileFor(path);
  if (!drf.empty()) {
    status = ReadDressingFile(drf, &with_dressing.dressing);
    if (!status.ok()) return status;
    with_dressing.dressing_found = true;
  }
  return PlantGraphFromMtg(document, with_dressing, graph, summary);
}

}  // namespace plantkit
