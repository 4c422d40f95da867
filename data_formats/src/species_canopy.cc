#include "plantkit/data_formats/species_canopy.h"

#include <cmath>
#include <set>

#include "json_path_reader.h"
#include "species_canopy_json.h"

namespace plantkit {

const OrganTemplateSpec* CanopySpec::FindTemplate(
    const std::string& name) const {
  for (const OrganTemplateSpec& t : templates)
    if (t.name == name) return &t;
  return nullptr;
}
const OrganRule* CanopySpec::FindRule(const std::string& name) const {
  for (const OrganRule& r : rules)
    if (r.name == name) return &r;
  return nullptr;
}
const SeasonSpec* CanopySpec::FindSeason(const std::string& name) const {
  for (const SeasonSpec& s : seasons)
    if (s.name == name) return &s;
  return nullptr;
}

namespace internal {
namespace {

using nlohmann::json;

#define PK_RETURN_IF_ERROR(expr) \
  do {                           \
    Status _s = (expr);          \
    if (!_s.ok()) return _s;     \
  } while (0)

Status Strings(JsonPathReader* r,
               const std::string& key,
               std::vector<std::string>* out) {
  const json* v = r->Member(key);
  if (!v) return Status::Ok();
  if (!v->is_array()) return r->Bad(key, "must be an array of strings");
  out->clear();
  for (size_t i = 0; i < v->size(); ++i) {
    if (!(*v)[i].is_string())
      return r->Bad(key + "/" + std::to_string(i), "must be a string");
    out->push_back((*v)[i].get<std::string>());
  }
  return Status::Ok();
}

Status Choice(JsonPathReader* r,
              const std::string& key,
              std::initializer_list<const char*> allowed,
              std::string* out) {
  std::optional<std::string> v;
  PK_RETURN_IF_ERROR(r->OneOf(key, allowed, &v));
  if (v) *out = *v;
  return Status::Ok();
}

// A number that must be > 0 when given (sizes, ratios).
Status Positive(JsonPathReader* r,
                const std::string& key,
                double hi,
                const std::string& unit,
                double* out) {
  std::optional<double> v;
  PK_RETURN_IF_ERROR(r->Number(key, 0.0, hi, unit, &v));
  if (v && !(*v > 0))
    return r->Bad(key, "must be > 0" + (unit.empty() ? "" : " " + unit));
  if (v) *out = *v;
  return Status::Ok();
}

Status Color(JsonPathReader* r, const std::string& key, Eigen::Vector4f* c) {
  const json* v = r->Member(key);
  if (!v) return Status::Ok();
  if (!v->is_array() || (v->size() != 3 && v->size() != 4))
    return r->Bad(key, "must be [r, g, b] or [r, g, b, a]");
  for (size_t k = 0; k < v->size(); ++k) {
    const json& ck = (*v)[k];
    if (!ck.is_number() || !(ck.get<double>() >= 0) || !(ck.get<double>() <= 1))
      return r->Bad(key + "/" + std::to_string(k),
                    "must be a number in [0, 1]");
    (*c)[k] = ck.get<float>();
  }
  if (v->size() == 3) (*c)[3] = 1.0f;
  return Status::Ok();
}

Status ParseTemplate(const json& v,
                     const std::string& source,
                     const std::string& at,
                     OrganTemplateSpec* t) {
  JsonPathReader r(v, source, at);
  PK_RETURN_IF_ERROR(r.RequireObject());
  PK_RETURN_IF_ERROR(r.String("name", &t->name));
  if (t->name.empty()) return r.Bad("name", "missing (a template name)");
  PK_RETURN_IF_ERROR(r.String("organ", &t->organ));
  if (t->organ.empty())
    return r.Bad("organ", "missing (leaf, bud, flower, fruit or a name)");
  PK_RETURN_IF_ERROR(
      Choice(&r, "position", {"top", "middle", "bottom", "any"}, &t->position));
  PK_RETURN_IF_ERROR(
      Choice(&r, "stage", {"tender", "mature", "old"}, &t->stage));
  PK_RETURN_IF_ERROR(Choice(
      &r, "shape", {"file", "leaf", "bud", "fruit", "flower", "inflorescence"},
      &t->shape));
  PK_RETURN_IF_ERROR(r.String("file", &t->file));
  if (t->shape == "file" && t->file.empty())
    return r.Bad("file",
                 "missing (shape \"file\" needs a mesh or flower file)");
  if (t->shape != "file" && !t->file.empty())
    return r.Bad("file", "given with shape \"" + t->shape +
                             "\" (set \"shape\": \"file\")");
  PK_RETURN_IF_ERROR(Positive(&r, "file_scale", 1e6, "", &t->file_scale));
  PK_RETURN_IF_ERROR(r.String("texture", &t->texture));
  PK_RETURN_IF_ERROR(r.String("inflorescence", &t->inflorescence));
  if (t->shape == "inflorescence" && t->inflorescence.empty())
    return r.Bad("inflorescence",
                 "missing (shape \"inflorescence\" needs a spec JSON or a "
                 "preset name)");
  if (t->shape != "inflorescence" && !t->inflorescence.empty())
    return r.Bad("inflorescence", "given with shape \"" + t->shape +
                                      "\" (set \"shape\": \"inflorescence\")");
  PK_RETURN_IF_ERROR(Color(&r, "color", &t->color));
  PK_RETURN_IF_ERROR(Positive(&r, "length", 100.0, "m", &t->length));
  PK_RETURN_IF_ERROR(
      Positive(&r, "length_width_ratio", 1e3, "", &t->length_width_ratio));
  PK_RETURN_IF_ERROR(Choice(
      &r, "outline",
      {"elliptic", "ovate", "obovate", "lanceolate", "linear", "cordate"},
      &t->outline));
  PK_RETURN_IF_ERROR(
      r.Number("midrib_bend_deg", -180, 180, "deg", &t->midrib_bend_deg));
  std::optional<int> segments;
  PK_RETURN_IF_ERROR(r.Int("segments", 2, 256, &segments));
  if (segments) t->segments = *segments;
  PK_RETURN_IF_ERROR(
      Choice(&r, "bud_kind", {"leaf", "flower", "axillary"}, &t->bud_kind));
  PK_RETURN_IF_ERROR(Positive(&r, "radius", 100.0, "m", &t->radius));
  if (const json* p = r.Member("profile")) {
    if (!p->is_array() || p->size() < 2)
      return r.Bad("profile", "must be an array of at least 2 [x, radius]");
    double last_x = -1e300;
    for (size_t i = 0; i < p->size(); ++i) {
      const json& q = (*p)[i];
      const std::string k = "profile/" + std::to_string(i);
      if (!q.is_array() || q.size() != 2 || !q[0].is_number() ||
          !q[1].is_number())
        return r.Bad(k, "must be [x, radius] in metres");
      const double x = q[0].get<double>(), rad = q[1].get<double>();
      if (!std::isfinite(x) || !std::isfinite(rad) || rad < 0 ||
          std::fabs(x) > 100 || rad > 100)
        return r.Bad(k, "x and radius must be finite, radius >= 0 (m)");
      if (x < last_x) return r.Bad(k, "x must not decrease along the profile");
      last_x = x;
      t->profile.emplace_back(x, rad);
    }
    if (!(t->profile.back().x() > t->profile.front().x()))
      return r.Bad("profile", "has zero length along x");
  }
  std::optional<int> petals;
  PK_RETURN_IF_ERROR(r.Int("petals", 1, 64, &petals));
  if (petals) t->petals = *petals;
  return r.RejectUnknown();
}

Status ParseRule(const json& v,
                 const std::string& source,
                 const std::string& at,
                 OrganRule* o) {
  JsonPathReader r(v, source, at);
  PK_RETURN_IF_ERROR(r.RequireObject());
  PK_RETURN_IF_ERROR(r.String("name", &o->name));
  if (o->name.empty()) return r.Bad("name", "missing (a rule name)");
  PK_RETURN_IF_ERROR(r.String("organ", &o->organ));
  if (o->organ.empty())
    return r.Bad("organ", "missing (leaf, bud, flower, fruit or a name)");
  std::vector<std::string> types;
  PK_RETURN_IF_ERROR(Strings(&r, "branch_types", &types));
  for (size_t i = 0; i < types.size(); ++i) {
    BranchType b;
    if (!FromString(types[i], &b))
      return r.Bad("branch_types/" + std::to_string(i),
                   "unknown branch type '" + types[i] + "'");
    o->branch_types.push_back(b);
  }
  PK_RETURN_IF_ERROR(Choice(&r, "nodes", {"all", "top", "range"}, &o->nodes));
  if (const json* ranks = r.Member("ranks")) {
    if (!ranks->is_array() || ranks->size() != 2 || !(*ranks)[0].is_number() ||
        !(*ranks)[1].is_number())
      return r.Bad("ranks", "must be [first, last] ranks from the axis top");
    const double a = (*ranks)[0].get<double>(), b = (*ranks)[1].get<double>();
    if (!(a >= 1 && b >= a && b <= 1e6 && a == std::floor(a) &&
          b == std::floor(b)))
      return r.Bad("ranks", "must be integers 1 <= first <= last");
    o->rank_min = static_cast<int>(a);
    o->rank_max = static_cast<int>(b);
    if (o->nodes != "range")
      return r.Bad("ranks", "given without \"nodes\": \"range\"");
  } else if (o->nodes == "range") {
    return r.Bad("ranks", "missing (\"nodes\": \"range\" needs [first, last])");
  }
  std::optional<int> per_node;
  PK_RETURN_IF_ERROR(r.Int("per_node", 1, 64, &per_node));
  if (per_node) o->per_node = *per_node;
  PK_RETURN_IF_ERROR(
      Choice(&r, "phyllotaxis",
             {"spiral", "distichous", "opposite", "decussate", "whorled"},
             &o->phyllotaxis));
  if ((o->phyllotaxis == "opposite" || o->phyllotaxis == "decussate") &&
      per_node && *per_node != 2)
    return r.Bad("per_node", "must be 2 for " + o->phyllotaxis + " leaves");
  if (o->phyllotaxis == "opposite" || o->phyllotaxis == "decussate")
    o->per_node = 2;
  PK_RETURN_IF_ERROR(
      r.Number("divergence_deg", 0, 360, "deg", &o->divergence_deg));
  PK_RETURN_IF_ERROR(
      r.Number("petiole_length_ratio", 0, 1e6, "", &o->petiole_length_ratio));
  if (o->petiole_length_ratio > 0 && o->petiole_length_ratio < 1)
    return r.Bad("petiole_length_ratio",
                 "must be 0 (no petiole) or >= 1 (organ / petiole length)");
  PK_RETURN_IF_ERROR(
      Positive(&r, "petiole_radius_ratio", 1e6, "", &o->petiole_radius_ratio));
  PK_RETURN_IF_ERROR(r.Number("max_length", 0, 100, "m", &o->max_length));
  PK_RETURN_IF_ERROR(
      r.Number("length_width_ratio", 0, 1e3, "", &o->length_width_ratio));
  PK_RETURN_IF_ERROR(r.String("size_law", &o->size_law));
  if (const json* t = r.Member("size_table")) {
    if (!t->is_array() || t->empty())
      return r.Bad("size_table", "must be a non-empty array of lengths (m)");
    for (size_t i = 0; i < t->size(); ++i) {
      const json& x = (*t)[i];
      if (!x.is_number() || !(x.get<double>() > 0) || !(x.get<double>() <= 100))
        return r.Bad("size_table/" + std::to_string(i),
                     "must be a length in (0, 100] m");
      o->size_table.push_back(x.get<double>());
    }
  }
  PK_RETURN_IF_ERROR(r.Number("length", 0, 100, "m", &o->length));
  PK_RETURN_IF_ERROR(
      r.Number("variation_percent", 0, 100, "%", &o->variation_percent));
  if (!(o->variation_percent < 100))
    return r.Bad("variation_percent", "must be < 100");
  std::optional<int64_t> seed;
  PK_RETURN_IF_ERROR(r.Integer("seed", 0, 9.007199254740992e15, &seed));
  if (seed) o->seed = static_cast<uint64_t>(*seed);
  PK_RETURN_IF_ERROR(
      r.Number("inclination_deg", -90, 90, "deg", &o->inclination_deg));
  std::optional<bool> law;
  PK_RETURN_IF_ERROR(r.Bool("inclination_law", &law));
  if (law) o->inclination_law = *law;
  PK_RETURN_IF_ERROR(
      Choice(&r, "direction", {"radial", "axis"}, &o->direction));
  PK_RETURN_IF_ERROR(Strings(&r, "templates", &o->templates));
  return r.RejectUnknown();
}

}  // namespace

Status ParseCanopyOrgans(const json& organs,
                         const std::string& source,
                         CanopySpec* canopy) {
  JsonPathReader r(organs, source, "/organs");
  PK_RETURN_IF_ERROR(r.RequireObject());
  if (const json* v = r.Member("templates")) {
    if (!v->is_array()) return r.Bad("templates", "must be an array");
    for (size_t i = 0; i < v->size(); ++i) {
      OrganTemplateSpec t;
      PK_RETURN_IF_ERROR(ParseTemplate(
          (*v)[i], source, "/organs/templates/" + std::to_string(i), &t));
      if (canopy->FindTemplate(t.name))
        return r.Bad("templates/" + std::to_string(i) + "/name",
                     "'" + t.name + "' defined twice");
      canopy->templates.push_back(t);
    }
  }
  if (const json* v = r.Member("rules")) {
    if (!v->is_array()) return r.Bad("rules", "must be an array");
    for (size_t i = 0; i < v->size(); ++i) {
      OrganRule o;
      PK_RETURN_IF_ERROR(
          ParseRule((*v)[i], source, "/organs/rules/" + std::to_string(i), &o));
      if (canopy->FindRule(o.name))
        return r.Bad("rules/" + std::to_string(i) + "/name",
                     "'" + o.name + "' defined twice");
      canopy->rules.push_back(o);
    }
  }
  return r.RejectUnknown();
}

Status ParseCanopySeasons(const json& seasons,
                          const std::string& source,
                          CanopySpec* canopy) {
  if (!seasons.is_array())
    return Status::InvalidInput(source + ": /seasons: must be an array");
  for (size_t i = 0; i < seasons.size(); ++i) {
    JsonPathReader r(seasons[i], source, "/seasons/" + std::to_string(i));
    PK_RETURN_IF_ERROR(r.RequireObject());
    SeasonSpec s;
    PK_RETURN_IF_ERROR(r.String("name", &s.name));
    if (s.name.empty()) return r.Bad("name", "missing (a season name)");
    if (canopy->FindSeason(s.name))
      return r.Bad("name", "'" + s.name + "' defined twice");
    PK_RETURN_IF_ERROR(Strings(&r, "rules", &s.rules));
    PK_RETURN_IF_ERROR(Strings(&r, "stages", &s.stages));
    for (size_t k = 0; k < s.stages.size(); ++k) {
      const std::string& st = s.stages[k];
      if (st != "tender" && st != "mature" && st != "old")
        return r.Bad("stages/" + std::to_string(k),
                     "'" + st + "' (must be tender, mature or old)");
    }
    PK_RETURN_IF_ERROR(r.RejectUnknown());
    canopy->seasons.push_back(s);
  }
  return Status::Ok();
}

Status CheckCanopyReferences(const CanopySpec& c, const std::string& source) {
  auto bad = [&](const std::string& path, const std::string& what) {
    return Status::InvalidInput(source + ": " + path + ": " + what);
  };
  for (size_t i = 0; i < c.rules.size(); ++i) {
    const OrganRule& o = c.rules[i];
    const std::string at = "/organs/rules/" + std::to_string(i);
    int usable = 0;
    for (size_t k = 0; k < o.templates.size(); ++k) {
      const OrganTemplateSpec* t = c.FindTemplate(o.templates[k]);
      if (!t)
        return bad(at + "/templates/" + std::to_string(k),
                   "unknown template '" + o.templates[k] + "'");
      if (t->organ != o.organ)
        return bad(at + "/templates/" + std::to_string(k),
                   "template '" + t->name + "' is a " + t->organ +
                       ", the rule places " + o.organ);
      ++usable;
    }
    if (o.templates.empty())
      for (const OrganTemplateSpec& t : c.templates)
        usable += t.organ == o.organ;
    if (usable == 0)
      return bad(at + "/organ",
                 "no template of organ '" + o.organ + "' in /organs/templates");
  }
  for (size_t i = 0; i < c.seasons.size(); ++i)
    for (size_t k = 0; k < c.seasons[i].rules.size(); ++k)
      if (!c.FindRule(c.seasons[i].rules[k]))
        return bad(
            "/seasons/" + std::to_string(i) + "/rules/" + std::to_string(k),
            "unknown rule '" + c.seasons[i].rules[k] + "'");
  if (!c.default_season.empty() && !c.FindSeason(c.default_season))
    return bad("/default_season", "unknown season '" + c.default_season + "'");
  return Status::Ok();
}

void CanopyToJson(const CanopySpec& c, json* doc) {
  if (c.empty() && c.seasons.empty()) return;
  json templates = json::array();
  for (const OrganTemplateSpec& t : c.templates) {
    json j;
    j["name"] = t.name;
    j["organ"] = t.organ;
    j["position"] = t.position;
    j["stage"] = t.stage;
    j["shape"] = t.shape;
    if (t.shape == "file") {
      j["file"] = t.file;
      j["file_scale"] = t.file_scale;
    }
    if (!t.texture.empty()) j["texture"] = t.texture;
    if (t.shape == "inflorescence") j["inflorescence"] = t.inflorescence;
    j["color"] = {t.color[0], t.color[1], t.color[2], t.color[3]};
    j["length"] = t.length;
    if (t.shape == "leaf") {
      j["length_width_ratio"] = t.length_width_ratio;
      j["outline"] = t.outline;
      j["midrib_bend_deg"] = t.midrib_bend_deg;
    }
    j["segments"] = t.segments;
    if (t.shape == "bud") j["bud_kind"] = t.bud_kind;
    if (t.shape == "bud" || t.shape == "fruit" || t.shape == "flower")
      j["radius"] = t.radius;
    if (!t.profile.empty()) {
      json p = json::array();
      for (const Eigen::Vector2d& q : t.profile) p.push_back({q.x(), q.y()});
      j["profile"] = p;
    }
    if (t.shape == "flower") j["petals"] = t.petals;
    templates.push_back(j);
  }
  json rules = json::array();
  for (const OrganRule& o : c.rules) {
    json j;
    j["name"] = o.name;
    j["organ"] = o.organ;
    json types = json::array();
    for (BranchType b : o.branch_types) types.push_back(ToString(b));
    j["branch_types"] = types;
    j["nodes"] = o.nodes;
    if (o.nodes == "range") j["ranks"] = {o.rank_min, o.rank_max};
    j["per_node"] = o.per_node;
    j["phyllotaxis"] = o.phyllotaxis;
    j["divergence_deg"] = o.divergence_deg;
    j["petiole_length_ratio"] = o.petiole_length_ratio;
    j["petiole_radius_ratio"] = o.petiole_radius_ratio;
    j["max_length"] = o.max_length;
    j["length_width_ratio"] = o.length_width_ratio;
    if (!o.size_law.empty()) j["size_law"] = o.size_law;
    if (!o.size_table.empty()) j["size_table"] = o.size_table;
    j["length"] = o.length;
    j["variation_percent"] = o.variation_percent;
    j["seed"] = o.seed;
    j["inclination_deg"] = o.inclination_deg;
    j["inclination_law"] = o.inclination_law;
    j["direction"] = o.direction;
    if (!o.templates.empty()) j["templates"] = o.templates;
    rules.push_back(j);
  }
  (*doc)["organs"] = {{"templates", templates}, {"rules", rules}};
  json seasons = json::array();
  for (const SeasonSpec& s : c.seasons)
    seasons.push_back(
        {{"name", s.name}, {"rules", s.rules}, {"stages", s.stages}});
  (*doc)["seasons"] = seasons;
  if (!c.default_season.empty()) (*doc)["default_season"] = c.default_season;
}

}  // namespace internal
}  // namespace plantkit
