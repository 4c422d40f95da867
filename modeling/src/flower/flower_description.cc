#include "plantkit/modeling/flower/flower_description.h"

#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/data_formats/svg_polylines.h"
#include "plantkit/modeling/flower/floral_formula.h"

namespace plantkit {
namespace flower {
namespace {

using nlohmann::json;

// Raised with a field path; turned into one Status at the top.
struct FieldError {
  std::string field;
  std::string message;
};

// Where a stroke read from an SVG element is placed, per field (the
// conventions of organ_shapes.h; the header comment documents them).
enum class StrokeFrame {
  kAsDrawn,   // lamina left, right, vein: one frame, measured from the vein
  kFromBase,  // stamen filament, anther: translated to start at (0, 0)
  kOutline,   // pistil outline: its bounding box's bottom centre at (0, 0)
  kAcross,    // cross-section across: x span -> u in [-1, 1], y from start
  kAlong,     // cross-section along: x span -> v in [0, 1], y from start
};

constexpr size_t kMaxStrokePoints = 10000;

// SVG files named by a description: resolved against the description's
// directory, each read once.
class SvgFiles {
 public:
  explicit SvgFiles(std::string directory) : directory_(std::move(directory)) {}

  // The drawing of `file` (as written in the description), or its error.
  const std::pair<Status, SvgDrawing>& Get(const std::string& file) {
    std::filesystem::path path(file);
    if (path.is_relative() && !directory_.empty())
      path = std::filesystem::path(directory_) / path;
    const std::string key = path.lexically_normal().string();
    auto it = cache_.find(key);
    if (it != cache_.end()) return it->second;
    SvgReadOptions options;
    options.units = SvgReadOptions::Units::kMetres;
    options.missing_scale_hint =
        "give a data-scale attribute (metres per SVG user unit) on the <svg> "
        "element (a drawing's paper size is not the flower's size)";
    options.flatten_tolerance = 0.1;  // user units, as the sketch reader
    options.max_points = 1000000;
    options.allow_empty = true;  // "no element with id" says more
    SvgDrawing drawing;
    Status status = ReadSvgPolylines(key, options, &drawing);
    return cache_.emplace(key, std::make_pair(status, std::move(drawing)))
        .first->second;
  }

 private:
  std::string directory_;
  std::map<std::string, std::pair<Status, SvgDrawing>> cache_;
};

class Reader {
 public:
  Reader(const json& j, std::string path, SvgFiles* svg = nullptr)
      : j_(j), path_(std::move(path)), svg_(svg) {}

  [[noreturn]] void Fail(const std::string& key,
                         const std::string& message) const {
    throw FieldError{Field(key), message};
  }
  std::string Field(const std::string& key) const {
    if (key.empty()) return path_;
    if (path_.empty()) return key;
    return key[0] == '[' ? path_ + key : path_ + "." + key;
  }
  void AllowOnly(const std::set<std::string>& keys) const {
    if (!j_.is_object()) throw FieldError{path_, "must be an object"};
    for (auto it = j_.begin(); it != j_.end(); ++it) {
      if (!keys.count(it.key())) Fail(it.key(), "unknown key");
    }
  }
  bool Has(const std::string& key) const { return j_.contains(key); }
  Reader Child(const std::string& key) const {
    return Reader(j_.at(key), Field(key), svg_);
  }
  Reader Element(const json& j, const std::string& key) const {
    return Reader(j, Field(key), svg_);
  }

  double Number(const std::string& key, double current) const {
    if (!Has(key)) return current;
    const json& v = j_.at(key);
    if (!v.is_number()) Fail(key, "must be a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) Fail(key, "must be finite");
    return d;
  }
  int Integer(const std::string& key, int current, int lo, int hi) const {
    if (!Has(key)) return current;
    const json& v = j_.at(key);
    if (!v.is_number_integer()) Fail(key, "must be an integer");
    const long long n = v.get<long long>();
    if (n < lo || n > hi)
      Fail(key, "must be in [" + std::to_string(lo) + ", " +
                    std::to_string(hi) + "]");
    return static_cast<int>(n);
  }
  bool Bool(const std::string& key, bool current) const {
    if (!Has(key)) return current;
    if (!j_.at(key).is_boolean()) Fail(key, "must be true or false");
    return j_.at(key).get<bool>();
  }
  std::string String(const std::string& key, const std::string& current) const {
    if (!Has(key)) return current;
    if (!j_.at(key).is_string()) Fail(key, "must be a string");
    return j_.at(key).get<std::string>();
  }
  template <typename E>
  E Enum(const std::string& key, E current, const char* allowed) const {
    if (!Has(key)) return current;
    const std::string s = String(key, "");
    E value;
    if (!FromString(s, &value))
      Fail(key, "'" + s + "' is not one of " + allowed);
    return value;
  }
  std::vector<Eigen::Vector2d> Points(
      const std::string& key,
      const std::vector<Eigen::Vector2d>& current) const {
    if (!Has(key)) return current;
    const json& v = j_.at(key);
    if (!v.is_array()) Fail(key, "must be an array of [x, y] pairs");
    if (v.size() > 10000) Fail(key, "more than 10000 points");
    std::vector<Eigen::Vector2d> out;
    for (size_t i = 0; i < v.size(); ++i) {
      const json& p = v[i];
      if (!p.is_array() || p.size() != 2 || !p[0].is_number() ||
          !p[1].is_number()) {
        Fail(key + "[" + std::to_string(i) + "]",
             "must be a pair of numbers [x, y]");
      }
      const Eigen::Vector2d q(p[0].get<double>(), p[1].get<double>());
      if (!q.allFinite())
        Fail(key + "[" + std::to_string(i) + "]", "must be finite");
      out.push_back(q);
    }
    return out;
  }
  // A stroke field: an array of [x, y] pairs, or "FILE.svg#ID" naming an
  // element of an SVG drawing, placed by `frame`.
  std::vector<Eigen::Vector2d> Stroke(
      const std::string& key,
      const std::vector<Eigen::Vector2d>& current,
      StrokeFrame frame) const {
    if (!Has(key)) return current;
    const json& v = j_.at(key);
    if (!v.is_string()) {
      if (!v.is_array())
        Fail(key, "must be an array of [x, y] pairs or \"FILE.svg#ID\"");
      return Points(key, current);
    }
    return SvgStroke(key, v.get<std::string>(), frame);
  }
  Eigen::Vector4f Color(const std::string& key,
                        const Eigen::Vector4f& current) const {
    if (!Has(key)) return current;
    const json& v = j_.at(key);
    if (!v.is_array() || (v.size() != 3 && v.size() != 4))
      Fail(key, "must be [r, g, b] or [r, g, b, a]");
    Eigen::Vector4f c(0, 0, 0, 1);
    for (size_t i = 0; i < v.size(); ++i) {
      if (!v[i].is_number()) Fail(key, "components must be numbers");
      const double x = v[i].get<double>();
      if (!(x >= 0.0 && x <= 1.0)) Fail(key, "components must be in [0, 1]");
      c[static_cast<int>(i)] = static_cast<float>(x);
    }
    return c;
  }
  const json& raw() const { return j_; }
  const std::string& path() const { return path_; }

 private:
  std::vector<Eigen::Vector2d> SvgStroke(const std::string& key,
                                         const std::string& ref,
                                         StrokeFrame frame) const {
    const std::string quoted = "'" + ref.substr(0, 200) + "'";
    const size_t hash = ref.rfind('#');
    if (hash == std::string::npos || hash == 0 || hash + 1 == ref.size())
      Fail(key, quoted +
                    ": expected \"FILE.svg#ID\" (an SVG file and the id "
                    "of one of its elements)");
    const std::string file = ref.substr(0, hash), id = ref.substr(hash + 1);
    std::string ext = file.size() >= 4 ? file.substr(file.size() - 4) : "";
    for (char& c : ext)
      c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext != ".svg") Fail(key, quoted + ": not an .svg file");
    if (!svg_) Fail(key, quoted + ": SVG strokes are read from a file");
    const std::pair<Status, SvgDrawing>& read = svg_->Get(file);
    if (!read.first.ok()) Fail(key, quoted + ": " + read.first.message());
    const SvgDrawing& drawing = read.second;
    const SvgPolyline* found = nullptr;
    int matches = 0;
    for (const SvgPolyline& p : drawing.polylines) {
      if (p.id != id) continue;
      if (!found) found = &p;
      ++matches;
    }
    if (!found) {
      for (const SvgSkippedElement& e : drawing.skipped) {
        if (e.id != id) continue;
        Fail(key, quoted + ": <" + e.element + "> id '" + id + "' (line " +
                      std::to_string(e.line) +
                      ") is not a stroke: " + e.reason);
      }
      Fail(key, quoted + ": no element with id '" + id + "'");
    }
    if (matches > 1) {
      Fail(key, quoted + ": id '" + id + "' names " + std::to_string(matches) +
                    " lines (subpaths of one path, or a repeated id); a "
                    "stroke field takes one");
    }
    std::vector<Eigen::Vector2d> points = found->points;
    if (points.size() > kMaxStrokePoints) {
      Fail(key, quoted + ": " + std::to_string(points.size()) +
                    " points after flattening, more than " +
                    std::to_string(kMaxStrokePoints));
    }
    const Eigen::Vector2d first = points.front();
    switch (frame) {
      case StrokeFrame::kAsDrawn:
        break;
      case StrokeFrame::kFromBase:
        for (Eigen::Vector2d& p : points) p -= first;
        break;
      case StrokeFrame::kOutline: {
        if (points.size() > 2 && points.back() == points.front())
          points.pop_back();  // the closing point of a closed path
        Eigen::Vector2d lo = points.front(), hi = points.front();
        for (const Eigen::Vector2d& p : points) {
          lo = lo.cwiseMin(p);
          hi = hi.cwiseMax(p);
        }
        const Eigen::Vector2d base(0.5 * (lo.x() + hi.x()), lo.y());
        for (Eigen::Vector2d& p : points) p -= base;
        break;
      }
      case StrokeFrame::kAcross:
      case StrokeFrame::kAlong: {
        const double span = points.back().x() - first.x();
        if (!(span > 0.0)) {
          Fail(key, quoted +
                        ": a cross-section stroke is drawn from left to "
                        "right (its last point right of its first)");
        }
        for (Eigen::Vector2d& p : points) {
          const double t = (p.x() - first.x()) / span;
          p = Eigen::Vector2d(frame == StrokeFrame::kAcross ? 2.0 * t - 1.0 : t,
                              p.y() - first.y());
        }
        break;
      }
    }
    return points;
  }

  const json& j_;
  std::string path_;
  SvgFiles* svg_;
};

void Check(bool ok, const std::string& field, const std::string& error) {
  // Shape validators report "key: message"; split so the field path is exact.
  if (ok) return;
  const size_t colon = error.find(':');
  if (colon == std::string::npos) throw FieldError{field, error};
  throw FieldError{field + "." + error.substr(0, colon),
                   error.substr(colon + 2)};
}

void ReadLamina(const Reader& r, LaminaShape* s) {
  r.AllowOnly({"length", "width", "widest_at", "base_width", "tip_width",
               "left", "right", "vein", "strokes", "tilt_deg", "noise",
               "tube_fraction", "color"});
  s->length = r.Number("length", s->length);
  s->width = r.Number("width", s->width);
  s->widest_at = r.Number("widest_at", s->widest_at);
  s->base_width = r.Number("base_width", s->base_width);
  s->tip_width = r.Number("tip_width", s->tip_width);
  s->left = r.Stroke("left", s->left, StrokeFrame::kAsDrawn);
  s->right = r.Stroke("right", s->right, StrokeFrame::kAsDrawn);
  s->vein = r.Stroke("vein", s->vein, StrokeFrame::kAsDrawn);
  s->tilt_deg = r.Number("tilt_deg", s->tilt_deg);
  s->noise = r.Number("noise", s->noise);
  s->tube_fraction = r.Number("tube_fraction", s->tube_fraction);
  s->color = r.Color("color", s->color);
  if (r.Has("strokes")) {
    const json& a = r.raw().at("strokes");
    if (!a.is_array()) r.Fail("strokes", "must be an array");
    if (a.size() > 100) r.Fail("strokes", "at most 100 strokes");
    s->strokes.clear();
    for (size_t i = 0; i < a.size(); ++i) {
      const Reader c = r.Element(a[i], "strokes[" + std::to_string(i) + "]");
      c.AllowOnly({"direction", "points", "at", "local", "local_width"});
      CrossSectionStroke stroke;
      const std::string dir = c.String("direction", "across");
      if (dir == "across") {
        stroke.direction = CrossSectionStroke::Direction::kAcross;
      } else if (dir == "along") {
        stroke.direction = CrossSectionStroke::Direction::kAlong;
      } else {
        c.Fail("direction", "'" + dir + "' is not one of across, along");
      }
      if (!c.Has("points")) c.Fail("points", "missing");
      stroke.points =
          c.Stroke("points", {},
                   stroke.direction == CrossSectionStroke::Direction::kAcross
                       ? StrokeFrame::kAcross
                       : StrokeFrame::kAlong);
      stroke.at = c.Number("at", stroke.at);
      stroke.local = c.Bool("local", stroke.local);
      stroke.local_width = c.Number("local_width", stroke.local_width);
      s->strokes.push_back(stroke);
    }
  }
  std::string error;
  Check(IsValid(*s, &error), r.path(), error);
}

void ReadStamen(const Reader& r, StamenShape* s) {
  r.AllowOnly({"length", "filament_radius", "filament", "anther_length",
               "anther_width", "anther", "tilt_deg", "adnation_height", "color",
               "anther_color"});
  s->length = r.Number("length", s->length);
  s->filament_radius = r.Number("filament_radius", s->filament_radius);
  s->filament = r.Stroke("filament", s->filament, StrokeFrame::kFromBase);
  s->anther_length = r.Number("anther_length", s->anther_length);
  s->anther_width = r.Number("anther_width", s->anther_width);
  s->anther = r.Stroke("anther", s->anther, StrokeFrame::kFromBase);
  s->tilt_deg = r.Number("tilt_deg", s->tilt_deg);
  s->adnation_height = r.Number("adnation_height", s->adnation_height);
  s->color = r.Color("color", s->color);
  s->anther_color = r.Color("anther_color", s->anther_color);
  std::string error;
  Check(IsValid(*s, &error), r.path(), error);
}

void ReadPistil(const Reader& r, PistilShape* s) {
  r.AllowOnly({"ovary_length", "ovary_width", "style_length", "style_width",
               "stigma_width", "outline", "tilt_deg", "color"});
  s->ovary_length = r.Number("ovary_length", s->ovary_length);
  s->ovary_width = r.Number("ovary_width", s->ovary_width);
  s->style_length = r.Number("style_length", s->style_length);
  s->style_width = r.Number("style_width", s->style_width);
  s->stigma_width = r.Number("stigma_width", s->stigma_width);
  s->outline = r.Stroke("outline", s->outline, StrokeFrame::kOutline);
  s->tilt_deg = r.Number("tilt_deg", s->tilt_deg);
  s->color = r.Color("color", s->color);
  std::string error;
  Check(IsValid(*s, &error), r.path(), error);
}

Whorl ReadWhorl(const Reader& r) {
  r.AllowOnly({"organ", "layout", "count", "min_count", "organ_radius",
               "positions", "phase_deg", "connate", "adnate_to", "tepal",
               "size"});
  Whorl w;
  if (!r.Has("organ"))
    r.Fail("organ", "missing (pistil, stamen, petal, sepal or bract)");
  w.kind = r.Enum("organ", w.kind, "pistil, stamen, petal, sepal, bract");
  w.layout = r.Enum("layout", w.layout, "uniform, free, indefinite");
  if (w.layout == WhorlLayout::kIndefinite) w.count = 0;
  w.count = r.Integer("count", w.count, 0, 100000);
  w.min_count = r.Integer("min_count", w.min_count, 0, 100000);
  w.organ_radius = r.Number("organ_radius", w.organ_radius);
  if (r.Has("positions")) {
    for (const Eigen::Vector2d& p : r.Points("positions", {}))
      w.positions.push_back({p.x(), p.y()});
  }
  if (r.Has("phase_deg")) w.phase_deg = r.Number("phase_deg", 0.0);
  w.connate = r.Bool("connate", w.connate);
  w.adnate_to = r.Integer("adnate_to", w.adnate_to, -1, 999);
  w.tepal = r.Bool("tepal", w.tepal);
  w.size = r.Number("size", w.size);
  return w;
}

json PointsJson(const std::vector<Eigen::Vector2d>& p) {
  json a = json::array();
  for (const Eigen::Vector2d& q : p) a.push_back({q.x(), q.y()});
  return a;
}
json ColorJson(const Eigen::Vector4f& c) {
  return json::array({c[0], c[1], c[2], c[3]});
}
json LaminaJson(const LaminaShape& s) {
  json j = {{"length", s.length},         {"width", s.width},
            {"widest_at", s.widest_at},   {"base_width", s.base_width},
            {"tip_width", s.tip_width},   {"tilt_deg", s.tilt_deg},
            {"noise", s.noise},           {"tube_fraction", s.tube_fraction},
            {"color", ColorJson(s.color)}};
  if (!s.left.empty()) j["left"] = PointsJson(s.left);
  if (!s.right.empty()) j["right"] = PointsJson(s.right);
  if (!s.vein.empty()) j["vein"] = PointsJson(s.vein);
  json strokes = json::array();
  for (const CrossSectionStroke& c : s.strokes) {
    strokes.push_back(
        {{"direction", c.direction == CrossSectionStroke::Direction::kAcross
                           ? "across"
                           : "along"},
         {"points", PointsJson(c.points)},
         {"at", c.at},
         {"local", c.local},
         {"local_width", c.local_width}});
  }
  j["strokes"] = strokes;
  return j;
}

}  // namespace

Status ParseFlowerDescription(const std::string& text,
                              const std::string& source,
                              FlowerDescription* description) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    // Byte offset -> line:column for the user.
    const size_t at =
        std::min<size_t>(e.byte == 0 ? 0 : e.byte - 1, text.size());
    int line = 1, column = 1;
    for (size_t i = 0; i < at; ++i) {
      if (text[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    std::string what = e.what();
    const size_t cut = what.find("syntax error");
    if (cut != std::string::npos) what = what.substr(cut);
    return Status::InvalidInput(source + ":" + std::to_string(line) + ":" +
                                std::to_string(column) + ": JSON " + what);
  } catch (const std::exception& e) {
    return Status::InvalidInput(source + ": not JSON: " + e.what());
  }
  SvgFiles svg(std::filesystem::path(source).parent_path().string());
  try {
    const Reader r(root, "", &svg);
    if (!root.is_object()) throw FieldError{"(top level)", "must be an object"};
    r.AllowOnly({"name", "formula", "symmetry", "ovary", "regions",
                 "median_deg", "bilateral_strength", "whorls",
                 "indefinite_organ_radius", "receptacle", "sepal", "petal",
                 "tepal", "bract", "stamen", "pistil", "seed", "generator"});
    FloralDiagram diagram;
    std::string formula;
    if (r.Has("formula")) {
      if (r.Has("whorls"))
        r.Fail("whorls", "give either 'formula' or 'whorls', not both");
      formula = r.String("formula", "");
      FormulaError where;
      const Status s = ParseFloralFormula(formula, &diagram, &where);
      if (!s.ok()) throw FieldError{"formula", s.message()};
    } else if (r.Has("whorls")) {
      const json& a = root.at("whorls");
      if (!a.is_array() || a.empty())
        r.Fail("whorls", "must be a non-empty array");
      if (a.size() > 1000) r.Fail("whorls", "more than 1000 whorls");
      for (size_t i = 0; i < a.size(); ++i) {
        diagram.whorls.push_back(
            ReadWhorl(Reader(a[i], "whorls[" + std::to_string(i) + "]")));
      }
    } else {
      throw FieldError{"formula",
                       "missing: give a 'formula' or a 'whorls' array"};
    }
    diagram.symmetry =
        r.Enum("symmetry", diagram.symmetry, "radial, bilateral");
    diagram.ovary =
        r.Enum("ovary", diagram.ovary, "superior, half-inferior, inferior");
    if (r.Has("regions")) {
      const json& a = root.at("regions");
      if (!a.is_array() || a.size() != 4)
        r.Fail("regions", "must be 4 numbers (pistil, stamen, petal, sepal)");
      for (int k = 0; k < 4; ++k) {
        if (!a[k].is_number()) r.Fail("regions", "must be 4 numbers");
        diagram.region_outer[k] = a[k].get<double>();
      }
    }
    if (r.Has("indefinite_organ_radius")) {
      // Per organ kind, for the indefinite whorls a formula makes.
      const Reader c = r.Child("indefinite_organ_radius");
      c.AllowOnly({"pistil", "stamen", "petal", "sepal", "bract"});
      for (Whorl& w : diagram.whorls) {
        if (w.layout == WhorlLayout::kIndefinite)
          w.organ_radius = c.Number(ToString(w.kind), w.organ_radius);
      }
    }
    diagram.median_deg = r.Number("median_deg", diagram.median_deg);
    diagram.bilateral_strength =
        r.Number("bilateral_strength", diagram.bilateral_strength);
    std::string error;
    if (!diagram.IsValid(&error)) {
      const size_t colon = error.find(':');
      throw FieldError{error.substr(0, colon), error.substr(colon + 2)};
    }
    FlowerDescription d = DefaultFlowerDescription(diagram);
    d.formula = formula;
    d.name = r.String("name", d.name);
    if (d.name.empty() || d.name.size() > 200)
      r.Fail("name", "must be 1 to 200 characters");
    if (r.Has("seed")) {
      const json& v = root.at("seed");
      if (!v.is_number_unsigned())
        r.Fail("seed", "must be a non-negative integer");
      d.seed = v.get<std::uint64_t>();
    }
    if (r.Has("receptacle")) {
      const Reader c = r.Child("receptacle");
      c.AllowOnly({"profile", "radius", "height", "color"});
      d.receptacle.profile = c.Points("profile", d.receptacle.profile);
      d.receptacle.radius = c.Number("radius", d.receptacle.radius);
      d.receptacle.height = c.Number("height", d.receptacle.height);
      d.receptacle.color = c.Color("color", d.receptacle.color);
    }
    if (r.Has("sepal")) ReadLamina(r.Child("sepal"), &d.sepal);
    if (r.Has("petal")) ReadLamina(r.Child("petal"), &d.petal);
    if (r.Has("tepal")) ReadLamina(r.Child("tepal"), &d.tepal);
    if (r.Has("bract")) ReadLamina(r.Child("bract"), &d.bract);
    if (r.Has("stamen")) ReadStamen(r.Child("stamen"), &d.stamen);
    if (r.Has("pistil")) ReadPistil(r.Child("pistil"), &d.pistil);
    if (!d.IsValid(&error)) {
      const size_t colon = error.find(':');
      std::string field = error.substr(0, colon);
      if (field.rfind("diagram.", 0) == 0) field = field.substr(8);
      throw FieldError{
          field, colon == std::string::npos ? error : error.substr(colon + 2)};
    }
    *description = std::move(d);
  } catch (const FieldError& e) {
    return Status::InvalidInput(source + ": field '" + e.field +
                                "': " + e.message);
  } catch (const json::exception& e) {
    return Status::InvalidInput(source + ": " + e.what());
  }
  return Status::Ok();
}

Status ReadFlowerDescription(const std::string& path,
                             FlowerDescription* description) {
  std::string text;
  const Status s = ReadFileToString(path, &text);
  if (!s.ok()) return s;
  if (text.size() > (16u << 20))
    return Status::InvalidInput(path + ": larger than 16 MB");
  return ParseFlowerDescription(text, path, description);
}

Status FlowerDescriptionFromFormula(const std::string& formula,
                                    FlowerDescription* description) {
  FloralDiagram diagram;
  const Status s = ParseFloralFormula(formula, &diagram);
  if (!s.ok()) return Status::InvalidInput("formula: " + s.message());
  FlowerDescription d = DefaultFlowerDescription(diagram);
  d.formula = formula;
  *description = std::move(d);
  return Status::Ok();
}

std::string FlowerDescriptionToJson(const FlowerDescription& d) {
  json j;
  j["name"] = d.name;
  j["symmetry"] = ToString(d.diagram.symmetry);
  j["ovary"] = ToString(d.diagram.ovary);
  j["regions"] =
      json::array({d.diagram.region_outer[0], d.diagram.region_outer[1],
                   d.diagram.region_outer[2], d.diagram.region_outer[3]});
  j["median_deg"] = d.diagram.median_deg;
  j["bilateral_strength"] = d.diagram.bilateral_strength;
  json whorls = json::array();
  for (const Whorl& w : d.diagram.whorls) {
    json o = {{"organ", ToString(w.kind)},
              {"layout", ToString(w.layout)},
              {"count", w.count},
              {"connate", w.connate},
              {"adnate_to", w.adnate_to},
              {"tepal", w.tepal},
              {"size", w.size}};
    if (w.layout == WhorlLayout::kIndefinite) {
      o["min_count"] = w.min_count;
      o["organ_radius"] = w.organ_radius;
    }
    if (w.layout == WhorlLayout::kFree) {
      json p = json::array();
      for (const FreePosition& f : w.positions)
        p.push_back({f.band_fraction, f.angle_deg});
      o["positions"] = p;
    }
    if (!std::isnan(w.phase_deg)) o["phase_deg"] = w.phase_deg;
    whorls.push_back(o);
  }
  j["whorls"] = whorls;
  json rec = {{"radius", d.receptacle.radius},
              {"height", d.receptacle.height},
              {"color", ColorJson(d.receptacle.color)}};
  if (!d.receptacle.profile.empty())
    rec["profile"] = PointsJson(d.receptacle.profile);
  j["receptacle"] = rec;
  j["sepal"] = LaminaJson(d.sepal);
  j["petal"] = LaminaJson(d.petal);
  j["tepal"] = LaminaJson(d.tepal);
  j["bract"] = LaminaJson(d.bract);
  json st = {{"length", d.stamen.length},
             {"filament_radius", d.stamen.filament_radius},
             {"anther_length", d.stamen.anther_length},
             {"anther_width", d.stamen.anther_width},
             {"tilt_deg", d.stamen.tilt_deg},
             {"adnation_height", d.stamen.adnation_height},
             {"color", ColorJson(d.stamen.color)},
             {"anther_color", ColorJson(d.stamen.anther_color)}};
  if (!d.stamen.filament.empty())
    st["filament"] = PointsJson(d.stamen.filament);
  if (!d.stamen.anther.empty()) st["anther"] = PointsJson(d.stamen.anther);
  j["stamen"] = st;
  json pi = {{"ovary_length", d.pistil.ovary_length},
             {"ovary_width", d.pistil.ovary_width},
             {"style_length", d.pistil.style_length},
             {"style_width", d.pistil.style_width},
             {"stigma_width", d.pistil.stigma_width},
             {"tilt_deg", d.pistil.tilt_deg},
             {"color", ColorJson(d.pistil.color)}};
  if (!d.pistil.outline.empty()) pi["outline"] = PointsJson(d.pistil.outline);
  j["pistil"] = pi;
  j["seed"] = d.seed;
  return j.dump(2) + "\n";
}

}  // namespace flower
}  // namespace plantkit
