#include "plantkit/reconstruct/sketch_strokes.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>

#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/data_formats/svg_polylines.h"

namespace plantkit {
namespace {

std::string Lower(std::string s) {
  for (char& c : s)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The first branch-type class of a class list ("trunk", "main-branch",
// underscores or dashes; "main" and "main-branches" for main_branch).
bool ClassToType(const std::string& cls, BranchType* type) {
  std::stringstream ss(cls);
  std::string token;
  while (ss >> token) {
    std::string name = Lower(token);
    std::replace(name.begin(), name.end(), '-', '_');
    if (name == "main" || name == "main_branches") name = "main_branch";
    if (FromString(name, type) && *type != BranchType::kUserDefined)
      return true;
  }
  return false;
}

bool ClassesToType(const std::vector<std::string>& classes, BranchType* type) {
  for (const std::string& c : classes)
    if (ClassToType(c, type)) return true;
  return false;
}

// The sketch meaning of a drawn polyline: its branch type from its own class,
// else the nearest enclosing group's, else its stroke colour.
SketchStroke ToSketchStroke(const SvgPolyline& p,
                            const SketchReadOptions& options) {
  SketchStroke s;
  s.id = p.id;
  if (p.subpath > 0) s.id += "#" + std::to_string(p.subpath);
  s.index = p.index;
  s.line = p.line;
  s.points = p.points;
  s.width = p.width;
  BranchType type;
  if (ClassesToType(p.classes, &type)) {
    s.has_type = true;
    s.branch_type = type;
  } else {
    bool found = false;
    for (const std::string& c : p.ancestor_classes) {
      if (ClassToType(c, &type)) {
        found = true;
        break;
      }
    }
    if (found) {
      s.has_type = true;
      s.branch_type = type;
    } else if (!p.stroke_colour.empty()) {
      auto it = options.colour_types.find(p.stroke_colour);
      if (it != options.colour_types.end()) {
        s.has_type = true;
        s.branch_type = it->second;
      }
    }
  }
  return s;
}

}  // namespace

std::string SketchStroke::Describe() const {
  std::string d = "stroke " + std::to_string(index);
  if (!id.empty()) d += " (id '" + id + "'";
  if (line > 0)
    d += std::string(id.empty() ? " (" : ", ") + "line " + std::to_string(line);
  if (!id.empty() || line > 0) d += ")";
  return d;
}

namespace {

// The data-scale rule of a sketch: --scale wins, else data-scale, else the
// file is refused (the paper size says nothing about the plant's size).
SvgReadOptions SvgOptionsOf(const SketchReadOptions& options) {
  SvgReadOptions svg;
  svg.units = SvgReadOptions::Units::kMetres;
  svg.scale = options.scale;
  svg.missing_scale_hint =
      "give --scale (metres per SVG user unit) or a data-scale attribute on "
      "the <svg> element (a drawing's paper size is not the plant's size)";
  svg.flatten_tolerance = options.flatten_tolerance;
  svg.max_points = options.max_points;
  return svg;
}

}  // namespace

bool SketchReadOptions::IsValid(std::string* error) const {
  return SvgOptionsOf(*this).IsValid(error);
}

bool NormalizeSketchColour(const std::string& raw, std::string* out) {
  return NormalizeSvgColour(raw, out);
}

Status ParseSvgSketch(const std::string& text,
                      const std::string& source_name,
                      const SketchReadOptions& options,
                      std::vector<SketchStroke>* strokes,
                      SketchReadSummary* summary) {
  std::string why;
  if (!options.IsValid(&why))
    return Status::InvalidInput("sketch options: " + why);
  SvgDrawing drawing;
  const Status read =
      ParseSvgPolylines(text, source_name, SvgOptionsOf(options), &drawing);
  if (!read.ok()) return read;
  std::vector<SketchStroke> result;
  result.reserve(drawing.polylines.size());
  for (const SvgPolyline& p : drawing.polylines)
    result.push_back(ToSketchStroke(p, options));
  SketchReadSummary local;
  SketchReadSummary* s = summary ? summary : &local;
  *s = SketchReadSummary();
  s->strokes = static_cast<int>(result.size());
  s->skipped_elements = drawing.skipped_shapes;
  s->scale = drawing.scale;
  s->scale_source = drawing.scale_source;
  *strokes = std::move(result);
  return Status::Ok();
}

Status ReadSvgSketch(const std::string& path,
                     const SketchReadOptions& options,
                     std::vector<SketchStroke>* strokes,
                     SketchReadSummary* summary) {
  std::string text;
  Status s = ReadFileToString(path, &text);
  if (!s.ok()) return s;
  return ParseSvgSketch(text, path, options, strokes, summary);
}

Status ParseJsonSketch(const std::string& text,
                       const std::string& source_name,
                       const SketchReadOptions& options,
                       std::vector<SketchStroke>* strokes,
                       SketchReadSummary* summary) {
  std::string why;
  if (!options.IsValid(&why))
    return Status::InvalidInput("sketch options: " + why);
  // Depth-limited parse: the callback refuses nesting the format never needs.
  int depth_error = 0;
  nlohmann::json::parser_callback_t guard =
      [&](int depth, nlohmann::json::parse_event_t, nlohmann::json&) {
        if (depth > 8) depth_error = 1;
        return depth <= 8;
      };
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text, guard);
  } catch (const nlohmann::json::parse_error& e) {
    return Status::InvalidInput(source_name + ": not valid JSON at byte " +
                                std::to_string(e.byte));
  } catch (const nlohmann::json::exception&) {
    // e.g. a number overflowing a double (found by the sketch fuzzer).
    return Status::InvalidInput(source_name +
                                ": not valid JSON (a number out of range)");
  }
  if (depth_error)
    return Status::InvalidInput(source_name +
                                ": nested deeper than a sketch file");
  auto bad = [&](const std::string& field, const std::string& m) {
    return Status::InvalidInput(source_name + ": " + field + ": " + m);
  };
  if (!j.is_object())
    return bad("(root)", "expected an object with \"strokes\"");
  double scale = options.scale;
  SketchReadSummary local;
  SketchReadSummary* s = summary ? summary : &local;
  *s = SketchReadSummary();
  s->scale_source = "option";
  if (scale == 0) {
    if (!j.contains("scale")) {
      return bad("scale",
                 "missing: give \"scale\" (metres per unit) or --scale");
    }
    if (!j["scale"].is_number() || !(j["scale"].get<double>() > 0)) {
      return bad("scale", "must be a positive number (metres per unit)");
    }
    scale = j["scale"].get<double>();
    s->scale_source = "scale";
  }
  if (!j.contains("strokes") || !j["strokes"].is_array() ||
      j["strokes"].empty()) {
    return bad("strokes", "expected a non-empty array of strokes");
  }
  std::vector<SketchStroke> result;
  long long total = 0;
  for (size_t i = 0; i < j["strokes"].size(); ++i) {
    const nlohmann::json& js = j["strokes"][i];
    const std::string field = "strokes[" + std::to_string(i) + "]";
    if (!js.is_object()) return bad(field, "expected an object");
    SketchStroke st;
    st.index = static_cast<int>(i);
    if (js.contains("id")) {
      if (!js["id"].is_string()) return bad(field + ".id", "expected a string");
      st.id = js["id"].get<std::string>();
    }
    if (js.contains("type")) {
      if (!js["type"].is_string())
        return bad(field + ".type", "expected a branch type name");
      std::string name = Lower(js["type"].get<std::string>());
      std::replace(name.begin(), name.end(), '-', '_');
      if (!FromString(name, &st.branch_type)) {
        return bad(field + ".type", "unknown branch type '" +
                                        js["type"].get<std::string>() + "'");
      }
      st.has_type = true;
    }
    if (js.contains("width")) {
      if (!js["width"].is_number() || !(js["width"].get<double>() >= 0)) {
        return bad(field + ".width", "expected a number >= 0");
      }
      st.width = js["width"].get<double>() * scale;
    }
    if (!js.contains("points") || !js["points"].is_array()) {
      return bad(field + ".points", "expected an array of [x, y]");
    }
    for (size_t k = 0; k < js["points"].size(); ++k) {
      const nlohmann::json& p = js["points"][k];
      if (!p.is_array() || p.size() != 2 || !p[0].is_number() ||
          !p[1].is_number()) {
        return bad(field + ".points[" + std::to_string(k) + "]",
                   "expected [x, y]");
      }
      const Eigen::Vector2d q(p[0].get<double>(), p[1].get<double>());
      if (!q.allFinite())
        return bad(field + ".points[" + std::to_string(k) + "]", "not finite");
      if (st.points.empty() || (q * scale - st.points.back()).norm() > 0)
        st.points.push_back(q * scale);
    }
    if (st.points.size() < 2)
      return bad(field + ".points", "a stroke needs two distinct points");
    total += static_cast<long long>(st.points.size());
    if (total > options.max_points) return bad(field, "too many points");
    result.push_back(std::move(st));
  }
  s->strokes = static_cast<int>(result.size());
  s->scale = scale;
  *strokes = std::move(result);
  return Status::Ok();
}

Status ReadJsonSketch(const std::string& path,
                      const SketchReadOptions& options,
                      std::vector<SketchStroke>* strokes,
                      SketchReadSummary* summary) {
  std::string text;
  Status s = ReadFileToString(path, &text);
  if (!s.ok()) return s;
  return ParseJsonSketch(text, path, options, strokes, summary);
}

}  // namespace plantkit
