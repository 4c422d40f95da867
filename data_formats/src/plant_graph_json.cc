#include "plantkit/data_formats/plant_graph_json.h"

#include <cmath>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/data_formats/json_depth.h"

namespace plantkit {

const char kPlantGraphJsonFormat[] = "plantkit.plant_graph";

namespace {

using nlohmann::json;

int LineOfByte(const std::string& text, size_t byte) {
  int line = 1;
  for (size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') ++line;
  }
  return line;
}

// Reads an integer field in [lo, hi]; false with *why set otherwise.
bool GetInt(
    const json& value, int64_t lo, int64_t hi, int64_t* out, std::string* why) {
  if (!value.is_number_integer()) {
    *why = "must be an integer";
    return false;
  }
  int64_t v;
  if (value.is_number_unsigned()) {
    const uint64_t u = value.get<uint64_t>();
    if (u > static_cast<uint64_t>(INT64_MAX)) {
      *why = "out of range";
      return false;
    }
    v = static_cast<int64_t>(u);
  } else {
    v = value.get<int64_t>();
  }
  if (v < lo || v > hi) {
    *why = std::to_string(v) + " out of range";
    return false;
  }
  *out = v;
  return true;
}

}  // namespace

namespace {

json Vec3(const Eigen::Vector3d& v) {
  return json::array({v.x(), v.y(), v.z()});
}

// True when the graph needs version 2 (ids that differ from indices, typed
// attributes, organs or complexes); a plain graph is written exactly as
// version 1 wrote it.
bool NeedsVersion2(const PlantGraph& graph) {
  if (graph.num_organs() > 0 || !graph.complexes().empty()) return true;
  for (int i = 0; i < graph.size(); ++i) {
    const PlantNode& n = graph.node(i);
    if (graph.id_of(i).value != i || n.radius_source != ValueSource::kUnknown ||
        n.position_source != PositionSource::kMeasured ||
        n.measured_length || n.inclination || n.azimuth || n.complex >= 0) {
      return true;
    }
  }
  return false;
}

json FeaturesJson(const std::map<std::string, std::string>& features) {
  json out = json::object();
  for (const auto& [key, value] : features) out[key] = value;
  return out;
}

json OrganJson(OrganId id, const Organ& o) {
  json j;
  j["id"] = id.value;
  j["type"] = ToString(o.type);
  j["node"] = o.node.value;
  if (!o.template_name.empty()) j["template"] = o.template_name;
  j["position"] = Vec3(o.position);
  j["orientation"] = {o.orientation.w(), o.orientation.x(), o.orientation.y(),
                      o.orientation.z()};
  j["length"] = o.length;
  j["width"] = o.width;
  if (o.size_source != ValueSource::kUnknown)
    j["size_source"] = ToString(o.size_source);
  if (o.pose_source != ValueSource::kUnknown)
    j["pose_source"] = ToString(o.pose_source);
  if (!o.stage.empty()) j["stage"] = o.stage;
  if (!o.label.empty()) j["label"] = o.label;
  if (o.tip) j["tip"] = Vec3(*o.tip);
  if (o.width_point) j["width_point"] = Vec3(*o.width_point);
  if (o.normal) j["normal"] = Vec3(*o.normal);
  if (o.inclination) j["inclination"] = *o.inclination;
  if (o.azimuth) j["azimuth"] = *o.azimuth;
  if (o.roll) j["roll"] = *o.roll;
  if (!o.features.empty()) j["features"] = FeaturesJson(o.features);
  return j;
}

}  // namespace

Status PlantGraphToJson(const PlantGraph& graph,
                        std::string* text,
                        int indent) {
  std::string error;
  if (!graph.IsValid(&error)) {
    return Status::InvalidInput("plant graph is not valid: " + error);
  }
  const bool v2 = NeedsVersion2(graph);
  json doc;
  doc["format"] = kPlantGraphJsonFormat;
  doc["version"] = v2 ? 2 : 1;
  doc["units"] = "m";
  json nodes = json::array();
  for (int i = 0; i < graph.size(); ++i) {
    const PlantNode& n = graph.node(i);
    json node;
    node["id"] = v2 ? graph.id_of(i).value : i;
    node["position"] = {n.position.x(), n.position.y(), n.position.z()};
    node["radius"] = n.radius;
    node["parent"] =
        v2 && n.parent >= 0 ? graph.id_of(n.parent).value : n.parent;
    node["edge"] = n.edge == EdgeType::kSuccessor ? "successor" : "branch";
    node["branch_type"] = ToString(n.branch_type);
    node["label"] = n.label;
    node["features"] = FeaturesJson(n.features);
    if (n.radius_source != ValueSource::kUnknown)
      node["radius_source"] = ToString(n.radius_source);
    if (n.position_source != PositionSource::kMeasured)
      node["position_source"] = ToString(n.position_source);
    if (n.measured_length) node["measured_length"] = *n.measured_length;
    if (n.inclination) node["inclination"] = *n.inclination;
    if (n.azimuth) node["azimuth"] = *n.azimuth;
    if (n.complex >= 0) node["complex"] = n.complex;
    nodes.push_back(std::move(node));
  }
  doc["nodes"] = std::move(nodes);
  if (v2 && graph.num_organs() > 0) {
    json organs = json::array();
    for (OrganId id : graph.organ_ids()) {
      organs.push_back(OrganJson(id, graph.organ(id)));
    }
    doc["organs"] = std::move(organs);
  }
  if (v2 && !graph.complexes().empty()) {
    json complexes = json::array();
    for (const PlantComplex& c : graph.complexes()) {
      json j;
      j["scale"] = c.scale;
      j["label"] = c.label;
      j["complex"] = c.complex;
      j["edge"] = c.edge == EdgeType::kSuccessor ? "successor" : "branch";
      j["parent"] = c.parent;
      if (c.position) j["position"] = Vec3(*c.position);
      if (c.radius > 0.0) j["radius"] = c.radius;
      j["features"] = FeaturesJson(c.features);
      complexes.push_back(std::move(j));
    }
    doc["complexes"] = std::move(complexes);
  }
  try {
    // Labels and features come from user files and may hold invalid UTF-8;
    // replace those bytes rather than fail.
    *text = doc.dump(indent, ' ', false, json::error_handler_t::replace);
  } catch (const json::exception& e) {
    return Status::InvalidInput(std::string("plant graph JSON: ") +
                                JsonErrorText(e.what()));
  }
  *text += "\n";
  return Status::Ok();
}

Status WritePlantGraphJson(const PlantGraph& graph, std::ostream& out) {
  std::string text;
  Status status = PlantGraphToJson(graph, &text);
  if (!status.ok()) return status;
  out << text;
  if (!out) return Status::IoError("plant graph JSON: write failed");
  return Status::Ok();
}

Status WritePlantGraphJson(const std::string& path, const PlantGraph& graph) {
  std::string text;
  Status status = PlantGraphToJson(graph, &text);
  if (!status.ok())
    return Status(status.code(), path + ": " + status.message());
  return WriteFileAtomically(path, [&](std::ostream& out) {
    out << text;
    return out ? Status::Ok() : Status::IoError(path + ": write failed");
  });
}

namespace {

using Bad = std::function<Status(const std::string&, const std::string&)>;

bool GetVec3(const json& parent, const char* key, Eigen::Vector3d* out) {
  const json& v = parent[key];
  if (!v.is_array() || v.size() != 3) return false;
  for (int k = 0; k < 3; ++k) {
    if (!v[k].is_number()) return false;
    (*out)[k] = v[k].get<double>();
  }
  return out->allFinite();
}

// Optional finite number; false (with *why) when present and bad.
bool GetOptionalNumber(const json& parent,
                       const char* key,
                       std::optional<double>* out,
                       std::string* why) {
  if (!parent.contains(key)) return true;
  const json& v = parent[key];
  if (!v.is_number() || !std::isfinite(v.get<double>())) {
    *why = "must be a finite number";
    return false;
  }
  *out = v.get<double>();
  return true;
}

bool GetFeatures(const json& parent,
                 std::map<std::string, std::string>* out,
                 std::string* key_out,
                 std::string* why) {
  if (!parent.contains("features")) return true;
  const json& f = parent["features"];
  if (!f.is_object()) {
    *why = "must be an object";
    return false;
  }
  for (const auto& [key, value] : f.items()) {
    if (!value.is_string()) {
      *key_out = "." + key;
      *why = "must be a string";
      return false;
    }
    (*out)[key] = value.get<std::string>();
  }
  return true;
}

bool GetEdge(const json& value, EdgeType* edge) {
  const std::string e = value.is_string() ? value.get<std::string>() : "";
  if (e == "successor" || e == "<") {
    *edge = EdgeType::kSuccessor;
  } else if (e == "branch" || e == "+") {
    *edge = EdgeType::kBranch;
  } else {
    return false;
  }
  return true;
}

Status ParseComplexes(const json& doc, const Bad& bad, PlantGraph* out) {
  if (!doc.contains("complexes")) return Status::Ok();
  const json& list = doc["complexes"];
  if (!list.is_array()) return bad("complexes", "must be an array");
  std::string why;
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string where = "complexes[" + std::to_string(i) + "]";
    const json& c = list[i];
    if (!c.is_object()) return bad(where, "must be an object");
    PlantComplex complex;
    int64_t v = 0;
    if (c.contains("scale")) {
      if (!GetInt(c["scale"], 0, 1000, &v, &why))
        return bad(where + ".scale", why);
      complex.scale = static_cast<int>(v);
    }
    if (c.contains("label")) {
      if (!c["label"].is_string())
        return bad(where + ".label", "must be a string");
      complex.label = c["label"].get<std::string>();
    }
    const int64_t count = static_cast<int64_t>(list.size());
    if (c.contains("complex")) {
      if (!GetInt(c["complex"], -1, count - 1, &v, &why))
        return bad(where + ".complex", why);
      complex.complex = static_cast<int>(v);
    }
    if (c.contains("parent")) {
      if (!GetInt(c["parent"], -1, count - 1, &v, &why))
        return bad(where + ".parent", why);
      complex.parent = static_cast<int>(v);
    }
    if (c.contains("edge") && !GetEdge(c["edge"], &complex.edge))
      return bad(where + ".edge", "must be \"successor\" or \"branch\"");
    if (c.contains("position")) {
      Eigen::Vector3d p;
      if (!GetVec3(c, "position", &p))
        return bad(where + ".position", "must be an array of 3 finite numbers");
      complex.position = p;
    }
    if (c.contains("radius")) {
      const json& r = c["radius"];
      if (!r.is_number() || !std::isfinite(r.get<double>()) ||
          r.get<double>() < 0.0)
        return bad(where + ".radius", "must be a finite number >= 0 (m)");
      complex.radius = r.get<double>();
    }
    std::string key;
    if (!GetFeatures(c, &complex.features, &key, &why))
      return bad(where + ".features" + key, why);
    out->AddComplex(complex);
  }
  return Status::Ok();
}

Status ParseOrgans(const json& doc, const Bad& bad, PlantGraph* out) {
  if (!doc.contains("organs")) return Status::Ok();
  const json& list = doc["organs"];
  if (!list.is_array()) return bad("organs", "must be an array");
  // Ids may be sparse after edits, but bounded so a small file cannot ask
  // for a huge table.
  const int64_t max_id = 4 * static_cast<int64_t>(list.size()) + 4096;
  std::string why;
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string where = "organs[" + std::to_string(i) + "]";
    const json& o = list[i];
    if (!o.is_object()) return bad(where, "must be an object");
    Organ organ;
    int64_t id = static_cast<int64_t>(i);
    if (o.contains("id") && !GetInt(o["id"], 0, max_id, &id, &why))
      return bad(where + ".id", why + " (organ ids are below " +
                                    std::to_string(max_id + 1) + " here)");
    if (out->contains(OrganId(static_cast<int>(id))))
      return bad(where + ".id", std::to_string(id) + " is used twice");
    if (!o.contains("type") || !o["type"].is_string() ||
        !FromString(o["type"].get<std::string>(), &organ.type) ||
        !IsPlantOrganType(organ.type))
      return bad(where + ".type",
                 "must be one of leaf, leaflet, bud, flower, fruit, "
                 "inflorescence, other");
    int64_t node = -1;
    if (!o.contains("node") ||
        !GetInt(o["node"], 0, out->id_bound() - 1, &node, &why) ||
        !out->contains(NodeId(static_cast<int>(node))))
      return bad(where + ".node", "must be the id of a node of the graph");
    organ.node = NodeId(static_cast<int>(node));
    for (const char* key : {"template", "stage", "label"}) {
      if (!o.contains(key)) continue;
      if (!o[key].is_string())
        return bad(where + "." + key, "must be a string");
    }
    if (o.contains("template"))
      organ.template_name = o["template"].get<std::string>();
    if (o.contains("stage")) organ.stage = o["stage"].get<std::string>();
    if (o.contains("label")) organ.label = o["label"].get<std::string>();
    if (!o.contains("position") || !GetVec3(o, "position", &organ.position))
      return bad(where + ".position", "must be an array of 3 finite numbers");
    if (o.contains("orientation")) {
      const json& q = o["orientation"];
      double c[4];
      bool ok = q.is_array() && q.size() == 4;
      for (int k = 0; ok && k < 4; ++k) {
        ok = q[k].is_number() && std::isfinite(q[k].get<double>());
        if (ok) c[k] = q[k].get<double>();
      }
      if (!ok)
        return bad(where + ".orientation",
                   "must be 4 finite numbers [w, x, y, z]");
      organ.orientation = Eigen::Quaterniond(c[0], c[1], c[2], c[3]);
      if (std::abs(organ.orientation.norm() - 1.0) > 1e-6)
        return bad(where + ".orientation", "must be a unit quaternion");
    }
    for (const char* key : {"length", "width"}) {
      if (!o.contains(key)) continue;
      if (!o[key].is_number() || !std::isfinite(o[key].get<double>()) ||
          o[key].get<double>() < 0.0)
        return bad(where + "." + key, "must be a finite number >= 0 (m)");
    }
    if (o.contains("length")) organ.length = o["length"].get<double>();
    if (o.contains("width")) organ.width = o["width"].get<double>();
    for (const char* key : {"size_source", "pose_source"}) {
      if (!o.contains(key)) continue;
      ValueSource source;
      if (!o[key].is_string() ||
          !FromString(o[key].get<std::string>(), &source))
        return bad(where + "." + key, "must be unknown, measured or derived");
      (std::string(key) == "size_source" ? organ.size_source
                                         : organ.pose_source) = source;
    }
    struct PointField {
      const char* key;
      std::optional<Eigen::Vector3d>* out;
    };
    for (const PointField& f : {PointField{"tip", &organ.tip},
                                PointField{"width_point", &organ.width_point},
                                PointField{"normal", &organ.normal}}) {
      if (!o.contains(f.key)) continue;
      Eigen::Vector3d v;
      if (!GetVec3(o, f.key, &v))
        return bad(where + "." + f.key, "must be an array of 3 finite numbers");
      *f.out = v;
    }
    if (!GetOptionalNumber(o, "inclination", &organ.inclination, &why))
      return bad(where + ".inclination", why);
    if (!GetOptionalNumber(o, "azimuth", &organ.azimuth, &why))
      return bad(where + ".azimuth", why);
    if (!GetOptionalNumber(o, "roll", &organ.roll, &why))
      return bad(where + ".roll", why);
    std::string key;
    if (!GetFeatures(o, &organ.features, &key, &why))
      return bad(where + ".features" + key, why);
    out->AddOrgan(organ, OrganId(static_cast<int>(id)));
  }
  return Status::Ok();
}

}  // namespace

Status ParsePlantGraphJson(const std::string& text,
                           const std::string& source_name,
                           PlantGraph* graph) {
  Status depth = CheckJsonDepth(text, source_name);
  if (!depth.ok()) return depth;
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    return Status::InvalidInput(FileLineMessage(
        source_name, LineOfByte(text, e.byte > 0 ? e.byte - 1 : 0),
        "JSON syntax error"));
  } catch (const json::exception& e) {
    // e.g. out_of_range.406: a number too large for a double ("1e999").
    return Status::InvalidInput(source_name +
                                ": not valid JSON: " + JsonErrorText(e.what()));
  }
  const Bad bad = [&](const std::string& field, const std::string& why) {
    return Status::InvalidInput(source_name + ": " + field + ": " + why);
  };
  if (!doc.is_object()) return bad("(top level)", "must be an object");
  if (!doc.contains("format") || !doc["format"].is_string() ||
      doc["format"].get<std::string>() != kPlantGraphJsonFormat) {
    return bad("format", std::string("must be \"") + kPlantGraphJsonFormat +
                             "\" (not a plantkit plant graph)");
  }
  int64_t version = 0;
  std::string why;
  if (!doc.contains("version") ||
      !GetInt(doc["version"], 1, kPlantGraphJsonVersion, &version, &why)) {
    return bad("version",
               why.empty() ? "missing" : why + " (this reader reads 1 and 2)");
  }
  if (doc.contains("units") &&
      !(doc["units"].is_string() && doc["units"].get<std::string>() == "m")) {
    return bad("units", "must be \"m\"");
  }
  if (!doc.contains("nodes") || !doc["nodes"].is_array()) {
    return bad("nodes", "missing or not an array");
  }
  const json& nodes = doc["nodes"];
  PlantGraph out;
  Status status = ParseComplexes(doc, bad, &out);
  if (!status.ok()) return status;
  const int64_t num_complexes = static_cast<int64_t>(out.complexes().size());
  // Version 2 ids may be sparse after edits; bounded so a small file cannot
  // ask for a huge id table.
  const int64_t max_id =
      version == 1 ? INT64_MAX
                   : 8 * static_cast<int64_t>(nodes.size()) + (1 << 20);
  for (size_t i = 0; i < nodes.size(); ++i) {
    const std::string where = "nodes[" + std::to_string(i) + "]";
    const json& n = nodes[i];
    if (!n.is_object()) return bad(where, "must be an object");
    int64_t id = static_cast<int64_t>(i);
    if (n.contains("id")) {
      if (!GetInt(n["id"], 0, max_id, &id, &why))
        return bad(where + ".id", version == 1
                                      ? why
                                      : why + " (ids are below " +
                                            std::to_string(max_id + 1) +
                                            " for this many nodes)");
      if (version == 1 && id != static_cast<int64_t>(i)) {
        return bad(
            where + ".id",
            std::to_string(id) + " must equal the index " + std::to_string(i));
      }
    } else if (version >= 2) {
      return bad(where + ".id", "missing (version 2 gives every node its id)");
    }
    if (out.contains(NodeId(static_cast<int>(id))))
      return bad(where + ".id", std::to_string(id) + " is used twice");
    if (!n.contains("position") || !n["position"].is_array() ||
        n["position"].size() != 3) {
      return bad(where + ".position", "must be an array of 3 numbers");
    }
    PlantNode data;
    for (int k = 0; k < 3; ++k) {
      const json& c = n["position"][k];
      if (!c.is_number()) return bad(where + ".position", "must be numbers");
      data.position[k] = c.get<double>();
    }
    if (!data.position.allFinite())
      return bad(where + ".position", "not finite");
    if (n.contains("radius")) {
      if (!n["radius"].is_number())
        return bad(where + ".radius", "must be a number");
      data.radius = n["radius"].get<double>();
      if (!std::isfinite(data.radius) || data.radius < 0.0) {
        return bad(where + ".radius", "must be finite and >= 0");
      }
    }
    int64_t parent = -1;
    if (!n.contains("parent") ||
        !GetInt(n["parent"], -1, INT64_MAX, &parent, &why)) {
      return bad(where + ".parent", why.empty() ? "missing" : why);
    }
    EdgeType edge = EdgeType::kSuccessor;
    if (n.contains("edge") && !GetEdge(n["edge"], &edge)) {
      return bad(where + ".edge", "must be \"successor\" or \"branch\"");
    }
    if (n.contains("branch_type")) {
      if (!n["branch_type"].is_string() ||
          !FromString(n["branch_type"].get<std::string>(), &data.branch_type)) {
        return bad(where + ".branch_type", "unknown branch type");
      }
    }
    if (n.contains("label")) {
      if (!n["label"].is_string())
        return bad(where + ".label", "must be a string");
      data.label = n["label"].get<std::string>();
    }
    std::string key;
    if (!GetFeatures(n, &data.features, &key, &why))
      return bad(where + ".features" + key, why);
    if (n.contains("radius_source")) {
      if (!n["radius_source"].is_string() ||
          !FromString(n["radius_source"].get<std::string>(),
                      &data.radius_source))
        return bad(where + ".radius_source",
                   "must be unknown, measured or derived");
    }
    if (n.contains("position_source")) {
      if (!n["position_source"].is_string() ||
          !FromString(n["position_source"].get<std::string>(),
                      &data.position_source))
        return bad(where + ".position_source",
                   "must be measured, interpolated, extrapolated or derived");
    }
    if (!GetOptionalNumber(n, "measured_length", &data.measured_length, &why) ||
        (data.measured_length && *data.measured_length < 0.0))
      return bad(where + ".measured_length",
                 why.empty() ? "must be >= 0 (m)" : why);
    if (!GetOptionalNumber(n, "inclination", &data.inclination, &why))
      return bad(where + ".inclination", why);
    if (!GetOptionalNumber(n, "azimuth", &data.azimuth, &why))
      return bad(where + ".azimuth", why);
    if (n.contains("complex")) {
      int64_t c = -1;
      if (!GetInt(n["complex"], -1, num_complexes - 1, &c, &why))
        return bad(where + ".complex",
                   why + " (" + std::to_string(num_complexes) + " complexes)");
      data.complex = static_cast<int>(c);
    }
    if (i == 0) {
      if (parent != -1)
        return bad(where + ".parent", "the first node must be the root (-1)");
      out.AddNode(NodeId(), edge, data, NodeId(static_cast<int>(id)));
      continue;
    }
    if (parent < 0)
      return bad(where + ".parent",
                 "a second root (only node 0 has parent -1)");
    const NodeId parent_id(parent < INT32_MAX ? static_cast<int>(parent) : -1);
    if (!out.contains(parent_id)) {
      return bad(
          where + ".parent",
          std::to_string(parent) + " is not before node " + std::to_string(i));
    }
    if (edge == EdgeType::kSuccessor && out.successor(parent_id).valid()) {
      const NodeId s = out.successor(parent_id);
      return bad(
          where + ".parent",
          "node " + std::to_string(parent) + " already has a successor (node " +
              std::to_string(version == 1 ? out.index_of(s) : s.value) + ")");
    }
    out.AddNode(parent_id, edge, data, NodeId(static_cast<int>(id)));
  }
  status = ParseOrgans(doc, bad, &out);
  if (!status.ok()) return status;
  *graph = std::move(out);
  return Status::Ok();
}

Status ReadPlantGraphJson(const std::string& path, PlantGraph* graph) {
  std::string text;
  Status status = ReadFileToString(path, &text);
  if (!status.ok()) return status;
  return ParsePlantGraphJson(text, path, graph);
}

}  // namespace plantkit
