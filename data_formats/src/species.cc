#include "plantkit/data_formats/species.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "json_path_reader.h"
#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/data_formats/check.h"
#include "plantkit/data_formats/json_depth.h"
#include "species_canopy_json.h"

namespace plantkit {

using internal::JsonPathReader;
using nlohmann::json;

namespace {

constexpr double kPi = 3.14159265358979323846;

// How a declared unit of y maps to SI. `divisor` and `factor` are kept apart
// so centimetres divide by 100 exactly as a user would.
struct UnitConversion {
  const char* name;
  const char* si;  // "m" or "rad"
  double divisor;
  double factor;
};
constexpr UnitConversion kUnits[] = {
    {"m", "m", 1.0, 1.0},     {"cm", "m", 100.0, 1.0},
    {"mm", "m", 1000.0, 1.0}, {"in", "m", 1.0, 0.0254},
    {"rad", "rad", 1.0, 1.0}, {"deg", "rad", 180.0, kPi},
};

const UnitConversion* FindUnit(const std::string& name) {
  for (const UnitConversion& u : kUnits)
    if (name == u.name) return &u;
  return nullptr;
}

double ToSi(double v, const UnitConversion& u, int power) {
  for (int i = 0; i < power; ++i) v = v * u.factor / u.divisor;
  return v;
}

// Back to the declared unit: the shortest decimal (15 to 17 significant
// digits) that reads back to the same SI value, so a file read in cm and
// written again says -0.06, not -0.060000000000000005, and loses nothing.
double FromSi(double v, const UnitConversion& u, int power) {
  if (power == 0 || (u.divisor == 1.0 && u.factor == 1.0)) return v;
  double back = v;
  for (int i = 0; i < power; ++i) back = back * u.divisor / u.factor;
  for (int digits = 15; digits <= 17; ++digits) {
    char buf[40];
    std::snprintf(buf, sizeof(buf), "%.*g", digits, back);
    const double candidate = std::strtod(buf, nullptr);
    if (ToSi(candidate, u, power) == v) return candidate;
  }
  return back;
}

Status Bad(const std::string& source,
           const std::string& path,
           const std::string& what) {
  return Status::InvalidInput(source + ": " + path + ": " + what);
}

}  // namespace

double Law::Get(const std::string& name) const {
  for (size_t i = 0; i < names.size() && i < values.size(); ++i) {
    if (names[i] == name) return values[i];
  }
  PLANTKIT_CHECK(false) << "law '" << model << "' has no parameter '" << name
                        << "'";
  return 0.0;
}

bool LawYPowers(const std::string& model, std::vector<int>* powers) {
  if (model == "quadratic") {
    *powers = {1, 1, 1};
  } else if (model == "linear") {
    *powers = {1, 1};
  } else if (model == "exp-decay") {
    *powers = {1, 0, 1};
  } else if (model == "power") {
    *powers = {1, 0};
  } else if (model == "logistic") {
    *powers = {1, 0, 0};
  } else {
    return false;
  }
  return true;
}

Status MakeLaw(const std::string& model,
               const std::vector<std::string>& names,
               const std::vector<double>& declared_values,
               const std::string& x_unit,
               const std::string& declared_y_unit,
               const std::string& where,
               Law* law) {
  auto bad = [&](const std::string& what) {
    return Status::InvalidInput(where + ": " + what);
  };
  if (model.empty()) return bad("model: must not be empty");
  if (names.size() != declared_values.size())
    return bad(std::to_string(names.size()) + " parameter names for " +
               std::to_string(declared_values.size()) + " values");
  for (size_t i = 0; i < declared_values.size(); ++i) {
    if (!std::isfinite(declared_values[i]))
      return bad("params/" + names[i] + ": must be finite");
  }
  std::vector<int> powers;
  const bool known = LawYPowers(model, &powers);
  if (known && powers.size() != names.size())
    return bad("model '" + model + "' has " + std::to_string(powers.size()) +
               " parameters, the law gives " + std::to_string(names.size()));
  const UnitConversion* unit = FindUnit(declared_y_unit);
  if (unit && !known && !(unit->divisor == 1.0 && unit->factor == 1.0))
    return bad("y_unit: '" + declared_y_unit +
               "' cannot be converted for "
               "model '" +
               model +
               "' (its parameter units are unknown); give "
               "the law in " +
               unit->si);
  Law out;
  out.model = model;
  out.names = names;
  out.values = declared_values;
  out.file_values = declared_values;
  out.x_unit = x_unit;
  out.file_y_unit = declared_y_unit;
  out.y_unit = unit ? unit->si : declared_y_unit;
  if (unit && known) {
    for (size_t i = 0; i < out.values.size(); ++i)
      out.values[i] = ToSi(out.values[i], *unit, powers[i]);
  }
  *law = std::move(out);
  return Status::Ok();
}

const BranchTypeProperties* Species::FindBranchType(BranchType type) const {
  for (const BranchTypeProperties& p : branch_types) {
    if (p.type == type) return &p;
  }
  return nullptr;
}

const Law* Species::FindLaw(const std::string& role) const {
  auto it = laws.find(role);
  return it == laws.end() ? nullptr : &it->second;
}

Species DefaultAppleSpecies() {
  Species s;
  s.name = "Malus domestica";
  const struct {
    BranchType type;
    Eigen::Vector4f color;
    double tip_radius;
    const char* mode;
  } kTypes[] = {
      {BranchType::kTrunk, {0.30f, 0.22f, 0.15f, 1.0f}, 0.004, "tiling"},
      {BranchType::kMainBranch, {0.38f, 0.27f, 0.18f, 1.0f}, 0.003, "tiling"},
      {BranchType::kLateralBranch,
       {0.45f, 0.33f, 0.22f, 1.0f},
       0.002,
       "repeat"},
      {BranchType::kLeafClusterBranch,
       {0.50f, 0.40f, 0.25f, 1.0f},
       0.0015,
       "repeat"},
      {BranchType::kShoot, {0.42f, 0.50f, 0.22f, 1.0f}, 0.001, "repeat"},
  };
  for (const auto& t : kTypes) {
    BranchTypeProperties p;
    p.type = t.type;
    p.name = ToString(t.type);
    p.color = t.color;
    p.tip_radius = t.tip_radius;
    p.texture_mode = t.mode;
    s.branch_types.push_back(p);
  }
  // The seed gives the law in centimetres; it is declared so and converted
  // here, once.
  Law internode;
  const Status st =
      MakeLaw("quadratic", {"p1", "p2", "p3"}, {-0.06, 0.821, 3.707}, "rank",
              "cm", "DefaultAppleSpecies", &internode);
  PLANTKIT_CHECK(st.ok()) << st.message();
  s.laws[kInternodeLengthLaw] = internode;
  return s;
}

namespace {

// Parsing context: the file name, the schema version, and where version-1
// leftovers go.
struct Context {
  std::string source;
  int version = kSpeciesSchemaVersion;
  Species* out = nullptr;

  // Unknown members: an error in version 2, kept under their path in 1.
  Status Finish(const JsonPathReader& r, const std::string& path) const {
    if (version >= 2) return r.RejectUnknown();
    // The reader knows which keys it consumed; take the others one by one.
    JsonPathReader probe = r;
    for (std::string key = probe.FirstUnknown(); !key.empty();
         key = probe.FirstUnknown()) {
      out->extensions[path + "/" + key] = r.object()[key].dump();
      probe.Member(key);
    }
    return Status::Ok();
  }

  // Version 1 wrote booleans of the meshing section as 0/1 numbers.
  Status Bool(JsonPathReader* r,
              const std::string& key,
              std::optional<bool>* v) const {
    const json* m = r->Member(key);
    if (m && version < 2 && m->is_number()) {
      const double d = m->get<double>();
      if (d != 0.0 && d != 1.0) return r->Bad(key, "must be true or false");
      *v = d != 0.0;
      return Status::Ok();
    }
    return r->Bool(key, v);
  }
};

#define PLANTKIT_RETURN_IF_ERROR(expr) \
  do {                                 \
    Status _s = (expr);                \
    if (!_s.ok()) return _s;           \
  } while (0)

Status ParseBranchType(const Context& ctx,
                       const json& b,
                       const std::string& at,
                       BranchTypeProperties* p) {
  JsonPathReader r(b, ctx.source, at);
  PLANTKIT_RETURN_IF_ERROR(r.RequireObject());
  std::optional<std::string> type;
  PLANTKIT_RETURN_IF_ERROR(r.String("type", &type));
  if (!type) return r.Bad("type", "missing (a branch type name)");
  if (!FromString(*type, &p->type))
    return r.Bad("type", "unknown branch type '" + *type +
                             "' (trunk, main_branch, lateral_branch, "
                             "leaf_cluster_branch, shoot, user_<n>=100..)");
  p->name = ToString(p->type);
  PLANTKIT_RETURN_IF_ERROR(r.String("name", &p->name));
  if (const json* c = r.Member("color")) {
    if (!c->is_array() || (c->size() != 3 && c->size() != 4))
      return r.Bad("color", "must be [r, g, b] or [r, g, b, a]");
    for (size_t k = 0; k < c->size(); ++k) {
      const json& ck = (*c)[k];
      if (!ck.is_number() || !(ck.get<double>() >= 0) ||
          !(ck.get<double>() <= 1))
        return r.Bad("color/" + std::to_string(k),
                     "must be a number in [0, 1]");
      p->color[k] = ck.get<float>();
    }
    if (c->size() == 3) p->color[3] = 1.0f;
  }
  std::optional<double> tip;
  PLANTKIT_RETURN_IF_ERROR(r.Number("tip_radius", 0.0, 1e3, "m", &tip));
  if (tip) {
    if (!(*tip > 0)) return r.Bad("tip_radius", "must be > 0 (metres)");
    p->tip_radius = *tip;
  }
  PLANTKIT_RETURN_IF_ERROR(r.String("texture", &p->texture));
  std::optional<std::string> mode;
  PLANTKIT_RETURN_IF_ERROR(
      r.OneOf("texture_mode", {"tiling", "repeat"}, &mode));
  if (mode) p->texture_mode = *mode;
  std::optional<double> length, repeat;
  PLANTKIT_RETURN_IF_ERROR(r.Number("texture_length", 0, 1e6, "m", &length));
  PLANTKIT_RETURN_IF_ERROR(r.Number("texture_repeat", 0, 1e6, "", &repeat));
  if (length) {
    if (!(*length > 0)) return r.Bad("texture_length", "must be > 0 (metres)");
    p->texture_length = *length;
  }
  if (repeat) {
    if (!(*repeat > 0)) return r.Bad("texture_repeat", "must be > 0");
    p->texture_repeat = *repeat;
  }
  if (const json* c = r.Member("sketch_colours")) {
    if (!c->is_array())
      return r.Bad("sketch_colours", "must be an array of \"#rrggbb\"");
    for (size_t k = 0; k < c->size(); ++k) {
      const json& ck = (*c)[k];
      std::string hex = ck.is_string() ? ck.get<std::string>() : "";
      bool ok = hex.size() == 7 && hex[0] == '#';
      for (size_t d = 1; ok && d < hex.size(); ++d) {
        ok = std::isxdigit(static_cast<unsigned char>(hex[d])) != 0;
        hex[d] =
            static_cast<char>(std::tolower(static_cast<unsigned char>(hex[d])));
      }
      if (!ok)
        return r.Bad("sketch_colours/" + std::to_string(k),
                     "must be a colour \"#rrggbb\"");
      p->sketch_colours.push_back(hex);
    }
  }
  return ctx.Finish(r, at);
}

Status ParseLaw(const Context& ctx,
                const json& l,
                const std::string& at,
                Law* law) {
  JsonPathReader r(l, ctx.source, at);
  PLANTKIT_RETURN_IF_ERROR(r.RequireObject());
  std::optional<std::string> model;
  PLANTKIT_RETURN_IF_ERROR(r.String("model", &model));
  if (!model) return r.Bad("model", "missing (a law name, e.g. quadratic)");
  const json* params = r.Member("params");
  if (!params || !params->is_object())
    return r.Bad("params", "missing or not an object of numbers");
  std::vector<std::string> names;
  std::vector<double> values;
  for (auto pv = params->begin(); pv != params->end(); ++pv) {
    if (!pv.value().is_number())
      return r.Bad("params/" + pv.key(), "must be a number");
    names.push_back(pv.key());
    values.push_back(pv.value().get<double>());
  }
  if (const json* order = r.Member("param_order")) {
    // JSON objects are unordered; param_order restores the model's order.
    if (!order->is_array() || order->size() != names.size())
      return r.Bad("param_order", "must list every member of params once");
    std::vector<std::string> ordered;
    std::vector<double> ordered_values;
    for (size_t i = 0; i < order->size(); ++i) {
      const json& n = (*order)[i];
      if (!n.is_string() || !params->contains(n.get<std::string>()))
        return r.Bad("param_order/" + std::to_string(i),
                     "must name a member of params");
      for (const std::string& o : ordered)
        if (o == n.get<std::string>())
          return r.Bad("param_order/" + std::to_string(i), "repeated name");
      ordered.push_back(n.get<std::string>());
      ordered_values.push_back((*params)[n.get<std::string>()].get<double>());
    }
    names = ordered;
    values = ordered_values;
  }
  std::string x_unit = "rank", y_unit;
  PLANTKIT_RETURN_IF_ERROR(r.String("x_unit", &x_unit));
  PLANTKIT_RETURN_IF_ERROR(r.String("y_unit", &y_unit));
  PLANTKIT_RETURN_IF_ERROR(ctx.Finish(r, at));
  return MakeLaw(*model, names, values, x_unit, y_unit, ctx.source + ": " + at,
                 law);
}

Status ParseSegmentation(const Context& ctx,
                         const json& v,
                         SegmentationParameters* s) {
  const std::string at = "/segmentation";
  JsonPathReader r(v, ctx.source, at);
  PLANTKIT_RETURN_IF_ERROR(r.RequireObject());
  PLANTKIT_RETURN_IF_ERROR(
      r.OneOf("mode", {"none", "equal", "allometric"}, &s->mode));
  PLANTKIT_RETURN_IF_ERROR(
      r.Number("internode_length", 0, 1e3, "m", &s->internode_length));
  if (s->internode_length && !(*s->internode_length > 0))
    return r.Bad("internode_length", "must be > 0 (metres)");
  PLANTKIT_RETURN_IF_ERROR(
      r.Int("internode_count", 0, 1000000, &s->internode_count));
  PLANTKIT_RETURN_IF_ERROR(r.Int("max_internodes_per_axis", 1, 1000000,
                                 &s->max_internodes_per_axis));
  PLANTKIT_RETURN_IF_ERROR(
      r.Number("variation_percent", 0, 100, "%", &s->variation_percent));
  if (s->variation_percent && !(*s->variation_percent < 100))
    return r.Bad("variation_percent", "must be < 100");
  std::optional<int64_t> seed;
  PLANTKIT_RETURN_IF_ERROR(r.Integer("seed", 0, 9.007199254740992e15, &seed));
  if (seed) s->seed = static_cast<uint64_t>(*seed);
  PLANTKIT_RETURN_IF_ERROR(
      ctx.Bool(&r, "keep_branch_nodes", &s->keep_branch_nodes));
  return ctx.Finish(r, at);
}

Status ParseMeshing(const Context& ctx, const json& v, MeshingParameters* m) {
  const std::string at = "/meshing";
  JsonPathReader r(v, ctx.source, at);
  PLANTKIT_RETURN_IF_ERROR(r.RequireObject());
  PLANTKIT_RETURN_IF_ERROR(
      r.OneOf("posture", {"bend", "straight"}, &m->posture));
  PLANTKIT_RETURN_IF_ERROR(
      r.Int("vertical_division", 1, 1000, &m->vertical_division));
  PLANTKIT_RETURN_IF_ERROR(
      r.Int("horizon_division", 3, 1000, &m->horizon_division));
  PLANTKIT_RETURN_IF_ERROR(
      r.Number("convex_ratio", 0, 1, "", &m->convex_ratio));
  PLANTKIT_RETURN_IF_ERROR(r.OneOf("tip", {"oblique", "cuspidal"}, &m->tip));
  PLANTKIT_RETURN_IF_ERROR(
      r.Number("tip_cut_angle_deg", 0, 80, "deg", &m->tip_cut_angle_deg));
  if (m->tip_cut_angle_deg && !(*m->tip_cut_angle_deg < 80))
    return r.Bad("tip_cut_angle_deg", "must be < 80 (degrees)");
  PLANTKIT_RETURN_IF_ERROR(ctx.Bool(&r, "cap_trunk_base", &m->cap_trunk_base));
  PLANTKIT_RETURN_IF_ERROR(
      ctx.Bool(&r, "cap_branch_bases", &m->cap_branch_bases));
  PLANTKIT_RETURN_IF_ERROR(ctx.Bool(&r, "merged", &m->merged));
  PLANTKIT_RETURN_IF_ERROR(
      ctx.Bool(&r, "texture_coordinates", &m->texture_coordinates));
  PLANTKIT_RETURN_IF_ERROR(
      ctx.Bool(&r, "fill_missing_radii", &m->fill_missing_radii));
  PLANTKIT_RETURN_IF_ERROR(r.OneOf("radii", {"keep", "pipe"}, &m->radii));
  PLANTKIT_RETURN_IF_ERROR(r.Number("taper", 0, 1e6, "m per m", &m->taper));
  return ctx.Finish(r, at);
}

}  // namespace

Status ParseSpecies(const std::string& json_text,
                    const std::string& source,
                    Species* species) {
  // Bounded nesting before nlohmann-json (its dumps of verbatim sections
  // recurse once per level).
  Status depth = CheckJsonDepth(json_text, source);
  if (!depth.ok()) return depth;
  json doc;
  try {
    doc = json::parse(json_text);
  } catch (const json::exception& e) {
    return Status::InvalidInput(source +
                                ": not valid JSON: " + JsonErrorText(e.what()));
  }
  if (!doc.is_object()) return Bad(source, "/", "must be a JSON object");
  Species out;
  Context ctx;
  ctx.source = source;
  ctx.out = &out;
  JsonPathReader r(doc, source, "");
  // The version decides how strict the rest is, so it is read first.
  std::optional<int64_t> version;
  PLANTKIT_RETURN_IF_ERROR(r.Integer("version", 1, 1e6, &version));
  ctx.version = version ? static_cast<int>(*version) : 1;
  if (ctx.version > kSpeciesSchemaVersion)
    return r.Bad("version", std::to_string(ctx.version) +
                                " is newer than this plantkit reads (" +
                                std::to_string(kSpeciesSchemaVersion) + ")");
  out.version = ctx.version;
  std::optional<std::string> format;
  PLANTKIT_RETURN_IF_ERROR(r.String("format", &format));
  if (format && *format != "plantkit-species")
    return r.Bad("format", "'" + *format + "' (expected plantkit-species)");
  PLANTKIT_RETURN_IF_ERROR(r.String("name", &out.name));
  if (const json* v = r.Member("branch_types")) {
    if (!v->is_array()) return r.Bad("branch_types", "must be an array");
    for (size_t i = 0; i < v->size(); ++i) {
      BranchTypeProperties p;
      PLANTKIT_RETURN_IF_ERROR(ParseBranchType(
          ctx, (*v)[i], "/branch_types/" + std::to_string(i), &p));
      if (out.FindBranchType(p.type))
        return r.Bad("branch_types/" + std::to_string(i) + "/type",
                     "'" + ToString(p.type) + "' defined twice");
      out.branch_types.push_back(p);
    }
  }
  if (const json* v = r.Member("laws")) {
    if (!v->is_object()) return r.Bad("laws", "must be an object");
    for (auto law = v->begin(); law != v->end(); ++law) {
      Law l;
      PLANTKIT_RETURN_IF_ERROR(
          ParseLaw(ctx, law.value(), "/laws/" + law.key(), &l));
      out.laws[law.key()] = l;
    }
  }
  if (const json* v = r.Member("segmentation"))
    PLANTKIT_RETURN_IF_ERROR(ParseSegmentation(ctx, *v, &out.segmentation));
  if (const json* v = r.Member("meshing"))
    PLANTKIT_RETURN_IF_ERROR(ParseMeshing(ctx, *v, &out.meshing));
  if (const json* v = r.Member("organs"))
    PLANTKIT_RETURN_IF_ERROR(
        internal::ParseCanopyOrgans(*v, source, &out.canopy));
  if (const json* v = r.Member("seasons"))
    PLANTKIT_RETURN_IF_ERROR(
        internal::ParseCanopySeasons(*v, source, &out.canopy));
  PLANTKIT_RETURN_IF_ERROR(
      r.String("default_season", &out.canopy.default_season));
  PLANTKIT_RETURN_IF_ERROR(internal::CheckCanopyReferences(out.canopy, source));
  if (const json* v = r.Member("extensions")) {
    if (!v->is_object()) return r.Bad("extensions", "must be an object");
    for (auto it = v->begin(); it != v->end(); ++it)
      out.extensions[it.key()] = it.value().dump();
  }
  PLANTKIT_RETURN_IF_ERROR(ctx.Finish(r, ""));
  *species = std::move(out);
  return Status::Ok();
}

Status ReadSpecies(const std::string& path, Species* species) {
  std::string text;
  Status s = ReadFileToString(path, &text);
  if (!s.ok()) return s;
  s = ParseSpecies(text, path, species);
  if (!s.ok()) return s;
  // Template files are relative to the species file.
  const size_t slash = path.find_last_of('/');
  species->canopy.base_directory =
      slash == std::string::npos ? "." : path.substr(0, slash);
  if (species->canopy.base_directory.empty())
    species->canopy.base_directory = "/";
  return s;
}

std::string SpeciesToJson(const Species& s) {
  json doc = json::object();
  doc["format"] = "plantkit-species";
  doc["version"] = kSpeciesSchemaVersion;
  doc["name"] = s.name;
  json types = json::array();
  for (const BranchTypeProperties& p : s.branch_types) {
    json b;
    b["type"] = ToString(p.type);
    b["name"] = p.name;
    b["color"] = {p.color[0], p.color[1], p.color[2], p.color[3]};
    b["tip_radius"] = p.tip_radius;
    if (!p.texture.empty()) b["texture"] = p.texture;
    b["texture_mode"] = p.texture_mode;
    b["texture_length"] = p.texture_length;
    b["texture_repeat"] = p.texture_repeat;
    if (!p.sketch_colours.empty()) b["sketch_colours"] = p.sketch_colours;
    types.push_back(b);
  }
  doc["branch_types"] = types;
  json laws = json::object();
  for (const auto& [role, law] : s.laws) {
    json l;
    l["model"] = law.model;
    l["params"] = json::object();
    std::vector<int> powers;
    const bool known = LawYPowers(law.model, &powers);
    const UnitConversion* unit = FindUnit(law.file_y_unit);
    for (size_t i = 0; i < law.names.size() && i < law.values.size(); ++i) {
      const int power = known && i < powers.size() ? powers[i] : 0;
      double v = law.values[i];
      if (unit) {
        // The declared value itself while it still is this SI value (no
        // decimal drift on a read-write cycle), else the value converted back.
        const bool as_read = i < law.file_values.size() &&
                             ToSi(law.file_values[i], *unit, power) == v;
        v = as_read ? law.file_values[i] : FromSi(v, *unit, power);
      }
      l["params"][law.names[i]] = v;
    }
    l["param_order"] = law.names;
    if (!law.x_unit.empty()) l["x_unit"] = law.x_unit;
    const std::string& y =
        law.file_y_unit.empty() ? law.y_unit : law.file_y_unit;
    if (!y.empty()) l["y_unit"] = y;
    laws[role] = l;
  }
  doc["laws"] = laws;
  const SegmentationParameters& g = s.segmentation;
  json seg = json::object();
  if (g.mode) seg["mode"] = *g.mode;
  if (g.internode_length) seg["internode_length"] = *g.internode_length;
  if (g.internode_count) seg["internode_count"] = *g.internode_count;
  if (g.max_internodes_per_axis)
    seg["max_internodes_per_axis"] = *g.max_internodes_per_axis;
  if (g.variation_percent) seg["variation_percent"] = *g.variation_percent;
  if (g.seed) seg["seed"] = *g.seed;
  if (g.keep_branch_nodes) seg["keep_branch_nodes"] = *g.keep_branch_nodes;
  if (!seg.empty()) doc["segmentation"] = seg;
  const MeshingParameters& m = s.meshing;
  json meshing = json::object();
  if (m.posture) meshing["posture"] = *m.posture;
  if (m.vertical_division) meshing["vertical_division"] = *m.vertical_division;
  if (m.horizon_division) meshing["horizon_division"] = *m.horizon_division;
  if (m.convex_ratio) meshing["convex_ratio"] = *m.convex_ratio;
  if (m.tip) meshing["tip"] = *m.tip;
  if (m.tip_cut_angle_deg) meshing["tip_cut_angle_deg"] = *m.tip_cut_angle_deg;
  if (m.cap_trunk_base) meshing["cap_trunk_base"] = *m.cap_trunk_base;
  if (m.cap_branch_bases) meshing["cap_branch_bases"] = *m.cap_branch_bases;
  if (m.merged) meshing["merged"] = *m.merged;
  if (m.texture_coordinates)
    meshing["texture_coordinates"] = *m.texture_coordinates;
  if (m.fill_missing_radii)
    meshing["fill_missing_radii"] = *m.fill_missing_radii;
  if (m.radii) meshing["radii"] = *m.radii;
  if (m.taper) meshing["taper"] = *m.taper;
  doc["meshing"] = meshing;
  internal::CanopyToJson(s.canopy, &doc);
  if (!s.extensions.empty()) {
    json ext = json::object();
    for (const auto& [k, v] : s.extensions) ext[k] = json::parse(v);
    doc["extensions"] = ext;
  }
  return doc.dump(2) + "\n";
}

Status WriteSpecies(const std::string& path, const Species& species) {
  std::string text;
  try {
    text = SpeciesToJson(species);
  } catch (const json::exception& e) {
    // Only the verbatim sections can hold text that is not JSON.
    return Status::InvalidInput(
        path + ": a verbatim section is not JSON: " + JsonErrorText(e.what()));
  }
  return WriteFileAtomically(path, [&](std::ostream& out) {
    out << text;
    return Status::Ok();
  });
}

}  // namespace plantkit
