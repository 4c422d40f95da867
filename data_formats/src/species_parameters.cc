#include "plantkit/data_formats/species_parameters.h"

#include <nlohmann/json.hpp>

#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/data_formats/check.h"

namespace plantkit {

using nlohmann::json;

double LawParameters::Get(const std::string& name) const {
  for (size_t i = 0; i < names.size() && i < values.size(); ++i) {
    if (names[i] == name) return values[i];
  }
  PLANTKIT_CHECK(false) << "law '" << model << "' has no parameter '" << name
                        << "'";
  return 0.0;
}

const BranchTypeProperties* SpeciesParameters::FindBranchType(
    BranchType type) const {
  for (const BranchTypeProperties& p : branch_types) {
    if (p.type == type) return &p;
  }
  return nullptr;
}

SpeciesParameters DefaultAppleSpecies() {
  SpeciesParameters s;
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
  LawParameters internode;
  internode.model = "quadratic";
  internode.names = {"p1", "p2", "p3"};
  internode.values = {-0.06, 0.821, 3.707};
  internode.x_unit = "rank";
  internode.y_unit = "cm";
  s.laws["internode_length"] = internode;
  return s;
}

namespace {

Status Bad(const std::string& source,
           const std::string& where,
           const std::string& what) {
  return Status::InvalidInput(source + ": field '" + where + "': " + what);
}

}  // namespace

Status ParseSpeciesParameters(const std::string& json_text,
                              const std::string& source,
                              SpeciesParameters* species) {
  json doc;
  try {
    doc = json::parse(json_text);
  } catch (const json::exception& e) {
    return Status::InvalidInput(source + ": not valid JSON: " + e.what());
  }
  if (!doc.is_object()) return Bad(source, "/", "must be a JSON object");
  SpeciesParameters out;
  for (auto it = doc.begin(); it != doc.end(); ++it) {
    const std::string& key = it.key();
    const json& v = it.value();
    if (key == "name") {
      if (!v.is_string()) return Bad(source, "/name", "must be a string");
      out.name = v.get<std::string>();
    } else if (key == "branch_types") {
      if (!v.is_array())
        return Bad(source, "/branch_types", "must be an array");
      for (size_t i = 0; i < v.size(); ++i) {
        const json& b = v[i];
        const std::string at = "/branch_types/" + std::to_string(i);
        if (!b.is_object() || !b.contains("type") || !b["type"].is_string())
          return Bad(source, at + "/type", "missing or not a string");
        BranchTypeProperties p;
        if (!FromString(b["type"].get<std::string>(), &p.type))
          return Bad(source, at + "/type",
                     "unknown branch type '" + b["type"].get<std::string>() +
                         "' (trunk, main_branch, lateral_branch, "
                         "leaf_cluster_branch, shoot, user_<n>=100..)");
        p.name = b.value("name", ToString(p.type));
        if (b.contains("color")) {
          const json& c = b["color"];
          if (!c.is_array() || (c.size() != 3 && c.size() != 4))
            return Bad(source, at + "/color",
                       "must be [r, g, b] or [r, g, b, a]");
          for (size_t k = 0; k < c.size(); ++k) {
            if (!c[k].is_number() || c[k].get<double>() < 0 ||
                c[k].get<double>() > 1)
              return Bad(source, at + "/color",
                         "components must be numbers in [0, 1]");
            p.color[k] = c[k].get<float>();
          }
          if (c.size() == 3) p.color[3] = 1.0f;
        }
        if (b.contains("tip_radius")) {
          if (!b["tip_radius"].is_number() ||
              !(b["tip_radius"].get<double>() > 0))
            return Bad(source, at + "/tip_radius",
                       "must be a number > 0 (metres)");
          p.tip_radius = b["tip_radius"].get<double>();
        }
        p.texture = b.value("texture", std::string());
        p.texture_mode = b.value("texture_mode", std::string("tiling"));
        if (p.texture_mode != "tiling" && p.texture_mode != "repeat")
          return Bad(source, at + "/texture_mode",
                     "must be \"tiling\" or \"repeat\"");
        p.texture_length = b.value("texture_length", 0.1);
        p.texture_repeat = b.value("texture_repeat", 1.0);
        if (!(p.texture_length > 0))
          return Bad(source, at + "/texture_length", "must be > 0 (metres)");
        if (!(p.texture_repeat > 0))
          return Bad(source, at + "/texture_repeat", "must be > 0");
        out.branch_types.push_back(p);
      }
    } else if (key == "laws") {
      if (!v.is_object()) return Bad(source, "/laws", "must be an object");
      for (auto law = v.begin(); law != v.end(); ++law) {
        const std::string at = "/laws/" + law.key();
        const json& l = law.value();
        if (!l.is_object() || !l.contains("model") || !l["model"].is_string())
          return Bad(source, at + "/model", "missing or not a string");
        if (!l.contains("params") || !l["params"].is_object())
          return Bad(source, at + "/params", "missing or not an object");
        LawParameters p;
        p.model = l["model"].get<std::string>();
        for (auto pv = l["params"].begin(); pv != l["params"].end(); ++pv) {
          if (!pv.value().is_number())
            return Bad(source, at + "/params/" + pv.key(), "must be a number");
          p.names.push_back(pv.key());
          p.values.push_back(pv.value().get<double>());
        }
        if (l.contains("param_order") && l["param_order"].is_array()) {
          // JSON objects are unordered; param_order restores the model's order.
          std::vector<std::string> names;
          std::vector<double> values;
          for (const json& n : l["param_order"]) {
            if (!n.is_string() || !l["params"].contains(n.get<std::string>()))
              return Bad(source, at + "/param_order",
                         "names a missing parameter");
            names.push_back(n.get<std::string>());
            values.push_back(l["params"][n.get<std::string>()].get<double>());
          }
          p.names = names;
          p.values = values;
        }
        p.x_unit = l.value("x_unit", std::string());
        p.y_unit = l.value("y_unit", std::string());
        out.laws[law.key()] = p;
      }
    } else if (key == "meshing") {
      if (!v.is_object()) return Bad(source, "/meshing", "must be an object");
      for (auto m = v.begin(); m != v.end(); ++m) {
        if (m.value().is_number()) {
          out.meshing[m.key()] = m.value().get<double>();
        } else if (m.value().is_boolean()) {
          out.meshing[m.key()] = m.value().get<bool>() ? 1.0 : 0.0;
        } else if (m.value().is_string()) {
          out.meshing_strings[m.key()] = m.value().get<std::string>();
        } else {
          return Bad(source, "/meshing/" + m.key(),
                     "must be a number, boolean or string");
        }
      }
    } else {
      out.extra_json[key] = v.dump();
    }
  }
  *species = std::move(out);
  return Status::Ok();
}

Status ReadSpeciesParameters(const std::string& path,
                             SpeciesParameters* species) {
  std::string text;
  Status s = ReadFileToString(path, &text);
  if (!s.ok()) return s;
  return ParseSpeciesParameters(text, path, species);
}

std::string SpeciesParametersToJson(const SpeciesParameters& s) {
  json doc = json::object();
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
    types.push_back(b);
  }
  doc["branch_types"] = types;
  json laws = json::object();
  for (const auto& [role, law] : s.laws) {
    json l;
    l["model"] = law.model;
    l["params"] = json::object();
    for (size_t i = 0; i < law.names.size() && i < law.values.size(); ++i)
      l["params"][law.names[i]] = law.values[i];
    l["param_order"] = law.names;
    if (!law.x_unit.empty()) l["x_unit"] = law.x_unit;
    if (!law.y_unit.empty()) l["y_unit"] = law.y_unit;
    laws[role] = l;
  }
  doc["laws"] = laws;
  json meshing = json::object();
  for (const auto& [k, v] : s.meshing) meshing[k] = v;
  for (const auto& [k, v] : s.meshing_strings) meshing[k] = v;
  doc["meshing"] = meshing;
  for (const auto& [k, v] : s.extra_json) doc[k] = json::parse(v);
  return doc.dump(2) + "\n";
}

Status WriteSpeciesParameters(const std::string& path,
                              const SpeciesParameters& species) {
  const std::string text = SpeciesParametersToJson(species);
  return WriteFileAtomically(path, [&](std::ostream& out) {
    out << text;
    return Status::Ok();
  });
}

}  // namespace plantkit
