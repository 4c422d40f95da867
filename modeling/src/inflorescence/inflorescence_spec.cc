#include "plantkit/modeling/inflorescence/inflorescence_spec.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/modeling/flower/flower_description.h"
#include "plantkit/modeling/flower/flower_model.h"

namespace plantkit {
namespace inflorescence {
namespace {

using nlohmann::json;

struct FieldError {
  std::string field, message;
};

void AllowOnly(const json& j,
               const std::string& path,
               const std::set<std::string>& keys) {
  if (!j.is_object())
    throw FieldError{path.empty() ? "(top level)" : path, "must be an object"};
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (!keys.count(it.key()))
      throw FieldError{path.empty() ? it.key() : path + "." + it.key(),
                       "unknown key"};
  }
}

double Number(const json& j,
              const std::string& key,
              const std::string& field,
              double current) {
  if (!j.contains(key)) return current;
  if (!j[key].is_number()) throw FieldError{field, "must be a number"};
  const double v = j[key].get<double>();
  if (!std::isfinite(v)) throw FieldError{field, "must be finite"};
  return v;
}

int Integer(const json& j,
            const std::string& key,
            const std::string& field,
            int current) {
  if (!j.contains(key)) return current;
  if (!j[key].is_number_integer())
    throw FieldError{field, "must be an integer"};
  const long long v = j[key].get<long long>();
  if (v < -1000000 || v > 1000000) throw FieldError{field, "out of range"};
  return static_cast<int>(v);
}

bool Bool(const json& j,
          const std::string& key,
          const std::string& field,
          bool current) {
  if (!j.contains(key)) return current;
  if (!j[key].is_boolean()) throw FieldError{field, "must be true or false"};
  return j[key].get<bool>();
}

Range RangeOf(const json& j,
              const std::string& key,
              const std::string& field,
              Range current) {
  if (!j.contains(key)) return current;
  const json& v = j[key];
  if (v.is_number()) return {v.get<double>(), v.get<double>()};
  if (!v.is_array() || v.size() != 2 || !v[0].is_number() ||
      !v[1].is_number()) {
    throw FieldError{field, "must be a number or [bottom, top]"};
  }
  return {v[0].get<double>(), v[1].get<double>()};
}

template <typename E>
E EnumOf(const json& j,
         const std::string& key,
         const std::string& field,
         E current,
         const char* allowed) {
  if (!j.contains(key)) return current;
  if (!j[key].is_string()) throw FieldError{field, "must be a string"};
  E value;
  if (!FromString(j[key].get<std::string>(), &value)) {
    throw FieldError{
        field, "'" + j[key].get<std::string>() + "' is not one of " + allowed};
  }
  return value;
}

void ReadLevel(const json& j, const std::string& path, PatternLevel* l) {
  AllowOnly(j, path,
            {"branching",
             "arrangement",
             "laterals",
             "per_node",
             "terminal_flower",
             "axis_length",
             "branch_angle_deg",
             "branch_length",
             "flower_size",
             "divergence_deg",
             "fibonacci",
             "level_tops",
             "start",
             "head_radius",
             "head_height",
             "floret_radius",
             "k",
             "depth",
             "side",
             "planar",
             "unit_length",
             "child_ratio",
             "lateral_angle_deg",
             "size_ratio",
             "pedicel_length"});
  auto f = [&path](const char* key) { return path + "." + key; };
  l->branching = EnumOf(j, "branching", f("branching"), l->branching,
                        "monopodial, sympodial");
  l->arrangement = EnumOf(j, "arrangement", f("arrangement"), l->arrangement,
                          "axis, umbel, head, spadix");
  l->laterals = Integer(j, "laterals", f("laterals"), l->laterals);
  l->per_node = Integer(j, "per_node", f("per_node"), l->per_node);
  l->terminal_flower =
      Bool(j, "terminal_flower", f("terminal_flower"), l->terminal_flower);
  l->axis_length = Number(j, "axis_length", f("axis_length"), l->axis_length);
  l->branch_angle_deg = RangeOf(j, "branch_angle_deg", f("branch_angle_deg"),
                                l->branch_angle_deg);
  l->branch_length =
      RangeOf(j, "branch_length", f("branch_length"), l->branch_length);
  l->flower_size = RangeOf(j, "flower_size", f("flower_size"), l->flower_size);
  l->divergence_deg =
      Number(j, "divergence_deg", f("divergence_deg"), l->divergence_deg);
  if (j.contains("fibonacci")) {
    if (j.contains("divergence_deg"))
      throw FieldError{f("fibonacci"),
                       "give divergence_deg or fibonacci, not both"};
    const int n = Integer(j, "fibonacci", f("fibonacci"), 0);
    if (n < 1 || n > 60)
      throw FieldError{f("fibonacci"),
                       "must be in [1, 60] (F_n / F_n+2 x 360 deg)"};
    l->divergence_deg = FibonacciDivergenceDeg(n);
  }
  l->level_tops = Bool(j, "level_tops", f("level_tops"), l->level_tops);
  l->start = Number(j, "start", f("start"), l->start);
  l->head_radius = Number(j, "head_radius", f("head_radius"), l->head_radius);
  l->head_height = Number(j, "head_height", f("head_height"), l->head_height);
  l->floret_radius =
      Number(j, "floret_radius", f("floret_radius"), l->floret_radius);
  l->k = Integer(j, "k", f("k"), l->k);
  l->depth = Integer(j, "depth", f("depth"), l->depth);
  l->side = EnumOf(j, "side", f("side"), l->side, "same, alternate");
  l->planar = Bool(j, "planar", f("planar"), l->planar);
  l->unit_length = Number(j, "unit_length", f("unit_length"), l->unit_length);
  l->child_ratio = Number(j, "child_ratio", f("child_ratio"), l->child_ratio);
  l->lateral_angle_deg = Number(j, "lateral_angle_deg", f("lateral_angle_deg"),
                                l->lateral_angle_deg);
  l->size_ratio = Number(j, "size_ratio", f("size_ratio"), l->size_ratio);
  l->pedicel_length =
      Number(j, "pedicel_length", f("pedicel_length"), l->pedicel_length);
}

}  // namespace

Status ParseInflorescenceSpec(const std::string& text,
                              const std::string& source,
                              const std::string& base_dir,
                              InflorescenceSpec* spec) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    const size_t at =
        std::min<size_t>(e.byte == 0 ? 0 : e.byte - 1, text.size());
    int line = 1, column = 1;
    for (size_t i = 0; i < at; ++i) {
      if (text[i] == '\n')
        ++line, column = 1;
      else
        ++column;
    }
    std::string what = e.what();
    const size_t cut = what.find("syntax error");
    if (cut != std::string::npos) what = what.substr(cut);
    return Status::InvalidInput(source + ":" + std::to_string(line) + ":" +
                                std::to_string(column) + ": JSON " + what);
  } catch (const std::exception& e) {
    return Status::InvalidInput(source + ": not JSON: " + e.what());
  }
  try {
    AllowOnly(
        root, "",
        {"preset", "name", "levels", "axis", "stem_radius", "pedicel_radius",
         "softness", "phototropism", "light", "time", "flowers"});
    InflorescenceSpec out;
    if (root.contains("preset")) {
      if (!root["preset"].is_string())
        throw FieldError{"preset", "must be a string"};
      const std::string name = root["preset"].get<std::string>();
      if (!InflorescencePreset(name, &out.pattern)) {
        throw FieldError{"preset",
                         "unknown preset '" + name +
                             "' (plantkit inflorescence --list-presets)"};
      }
    }
    if (root.contains("name")) {
      if (!root["name"].is_string() || root["name"].get<std::string>().empty())
        throw FieldError{"name", "must be a non-empty string"};
      out.pattern.name = root["name"].get<std::string>();
    }
    if (root.contains("levels")) {
      const json& a = root["levels"];
      if (!a.is_array() || a.empty() || a.size() > 4)
        throw FieldError{"levels", "must be an array of 1 to 4 levels"};
      if (!root.contains("preset")) out.pattern.levels.clear();
      for (size_t i = 0; i < a.size(); ++i) {
        if (i >= out.pattern.levels.size()) out.pattern.levels.emplace_back();
        ReadLevel(a[i], "levels[" + std::to_string(i) + "]",
                  &out.pattern.levels[i]);
      }
    }
    if (root.contains("axis")) {
      const json& a = root["axis"];
      if (!a.is_array())
        throw FieldError{"axis", "must be an array of [x, y] pairs"};
      if (a.size() > 100000)
        throw FieldError{"axis", "more than 100000 points"};
      out.pattern.axis_stroke.clear();
      for (size_t i = 0; i < a.size(); ++i) {
        if (!a[i].is_array() || a[i].size() != 2 || !a[i][0].is_number() ||
            !a[i][1].is_number()) {
          throw FieldError{"axis[" + std::to_string(i) + "]",
                           "must be a pair of numbers [x, y]"};
        }
        out.pattern.axis_stroke.emplace_back(a[i][0].get<double>(),
                                             a[i][1].get<double>());
      }
    }
    InflorescencePattern& p = out.pattern;
    p.stem_radius = Number(root, "stem_radius", "stem_radius", p.stem_radius);
    p.pedicel_radius =
        Number(root, "pedicel_radius", "pedicel_radius", p.pedicel_radius);
    p.softness = Number(root, "softness", "softness", p.softness);
    p.phototropism =
        Number(root, "phototropism", "phototropism", p.phototropism);
    p.time = Number(root, "time", "time", p.time);
    if (root.contains("light")) {
      const json& v = root["light"];
      if (!v.is_array() || v.size() != 3 || !v[0].is_number() ||
          !v[1].is_number() || !v[2].is_number()) {
        throw FieldError{"light", "must be [x, y, z]"};
      }
      p.light = Eigen::Vector3d(v[0].get<double>(), v[1].get<double>(),
                                v[2].get<double>());
    }
    if (root.contains("flowers")) {
      const json& a = root["flowers"];
      if (!a.is_array() || a.empty() || a.size() > 16)
        throw FieldError{"flowers",
                         "must be an array of 1 to 16 flower models"};
      for (size_t i = 0; i < a.size(); ++i) {
        const std::string field = "flowers[" + std::to_string(i) + "]";
        FlowerSource f;
        if (a[i].is_string()) {
          f.path = a[i].get<std::string>();
          if (f.path.empty()) throw FieldError{field, "empty path"};
          if (f.path[0] != '/' && !base_dir.empty())
            f.path = base_dir + "/" + f.path;
        } else if (a[i].is_object() && a[i].contains("formula") &&
                   a[i]["formula"].is_string() && a[i].size() == 1) {
          f.formula = a[i]["formula"].get<std::string>();
        } else {
          throw FieldError{
              field,
              "must be a description file path or {\"formula\": \"...\"}"};
        }
        out.flowers.push_back(f);
      }
    }
    std::string error;
    if (!p.IsValid(&error)) {
      const size_t colon = error.find(':');
      throw FieldError{error.substr(0, colon), colon == std::string::npos
                                                   ? error
                                                   : error.substr(colon + 2)};
    }
    *spec = std::move(out);
  } catch (const FieldError& e) {
    return Status::InvalidInput(source + ": field '" + e.field +
                                "': " + e.message);
  } catch (const json::exception& e) {
    return Status::InvalidInput(source + ": " + e.what());
  }
  return Status::Ok();
}

Status ReadInflorescenceSpec(const std::string& path, InflorescenceSpec* spec) {
  std::string text;
  const Status s = ReadFileToString(path, &text);
  if (!s.ok()) return s;
  if (text.size() > (16u << 20))
    return Status::InvalidInput(path + ": larger than 16 MB");
  const size_t slash = path.find_last_of('/');
  return ParseInflorescenceSpec(
      text, path, slash == std::string::npos ? "." : path.substr(0, slash),
      spec);
}

Status LoadFlowerModels(const std::vector<FlowerSource>& sources,
                        std::vector<FlowerModel>* models) {
  if (sources.empty()) {
    *models = DefaultFlowerModels();
    return Status::Ok();
  }
  std::vector<FlowerModel> out;
  for (size_t i = 0; i < sources.size(); ++i) {
    flower::FlowerDescription d;
    const Status s =
        sources[i].path.empty()
            ? flower::FlowerDescriptionFromFormula(sources[i].formula, &d)
            : flower::ReadFlowerDescription(sources[i].path, &d);
    if (!s.ok())
      return Status(s.code(),
                    "flowers[" + std::to_string(i) + "]: " + s.message());
    FlowerModel m;
    m.name = d.name;
    flower::FlowerOptions options;
    options.resolution.lamina_across = 5;
    options.resolution.lamina_along = 8;
    options.resolution.stamen_sides = 4;
    options.resolution.stamen_segments = 3;
    options.receptacle_segments = 12;
    const Status b = flower::BuildFlower(d, options, &m.scene);
    if (!b.ok())
      return Status(b.code(),
                    "flowers[" + std::to_string(i) + "]: " + b.message());
    out.push_back(std::move(m));
  }
  *models = std::move(out);
  return Status::Ok();
}

}  // namespace inflorescence
}  // namespace plantkit
