#include "plantkit/data_formats/plant_graph_json.h"

#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

#include "plantkit/data_formats/atomic_file.h"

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

Status PlantGraphToJson(const PlantGraph& graph,
                        std::string* text,
                        int indent) {
  std::string error;
  if (!graph.IsValid(&error)) {
    return Status::InvalidInput("plant graph is not valid: " + error);
  }
  json doc;
  doc["format"] = kPlantGraphJsonFormat;
  doc["version"] = kPlantGraphJsonVersion;
  doc["units"] = "m";
  json nodes = json::array();
  for (int i = 0; i < graph.size(); ++i) {
    const PlantNode& n = graph.node(i);
    json node;
    node["id"] = i;
    node["position"] = {n.position.x(), n.position.y(), n.position.z()};
    node["radius"] = n.radius;
    node["parent"] = n.parent;
    node["edge"] = n.edge == EdgeType::kSuccessor ? "successor" : "branch";
    node["branch_type"] = ToString(n.branch_type);
    node["label"] = n.label;
    json features = json::object();
    for (const auto& [key, value] : n.features) features[key] = value;
    node["features"] = features;
    nodes.push_back(std::move(node));
  }
  doc["nodes"] = std::move(nodes);
  try {
    // Labels and features come from user files and may hold invalid UTF-8;
    // replace those bytes rather than fail.
    *text = doc.dump(indent, ' ', false, json::error_handler_t::replace);
  } catch (const json::exception& e) {
    return Status::InvalidInput(std::string("plant graph JSON: ") + e.what());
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

Status ParsePlantGraphJson(const std::string& text,
                           const std::string& source_name,
                           PlantGraph* graph) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    return Status::InvalidInput(FileLineMessage(
        source_name, LineOfByte(text, e.byte > 0 ? e.byte - 1 : 0),
        "JSON syntax error"));
  } catch (const json::exception& e) {
    // e.g. out_of_range.406: a number too large for a double ("1e999").
    return Status::InvalidInput(source_name + ": not valid JSON: " + e.what());
  }
  auto bad = [&](const std::string& field, const std::string& why) {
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
               why.empty() ? "missing" : why + " (this reader reads 1)");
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
  std::vector<int> successor(nodes.size(), -1);
  for (size_t i = 0; i < nodes.size(); ++i) {
    const std::string where = "nodes[" + std::to_string(i) + "]";
    const json& n = nodes[i];
    if (!n.is_object()) return bad(where, "must be an object");
    if (n.contains("id")) {
      int64_t id = 0;
      if (!GetInt(n["id"], 0, INT64_MAX, &id, &why))
        return bad(where + ".id", why);
      if (id != static_cast<int64_t>(i)) {
        return bad(
            where + ".id",
            std::to_string(id) + " must equal the index " + std::to_string(i));
      }
    }
    if (!n.contains("position") || !n["position"].is_array() ||
        n["position"].size() != 3) {
      return bad(where + ".position", "must be an array of 3 numbers");
    }
    Eigen::Vector3d position;
    for (int k = 0; k < 3; ++k) {
      const json& c = n["position"][k];
      if (!c.is_number()) return bad(where + ".position", "must be numbers");
      position[k] = c.get<double>();
    }
    if (!position.allFinite()) return bad(where + ".position", "not finite");
    double radius = 0.0;
    if (n.contains("radius")) {
      if (!n["radius"].is_number())
        return bad(where + ".radius", "must be a number");
      radius = n["radius"].get<double>();
      if (!std::isfinite(radius) || radius < 0.0) {
        return bad(where + ".radius", "must be finite and >= 0");
      }
    }
    int64_t parent = -1;
    if (!n.contains("parent") ||
        !GetInt(n["parent"], -1, INT64_MAX, &parent, &why)) {
      return bad(where + ".parent", why.empty() ? "missing" : why);
    }
    EdgeType edge = EdgeType::kSuccessor;
    if (n.contains("edge")) {
      const std::string e =
          n["edge"].is_string() ? n["edge"].get<std::string>() : "";
      if (e == "successor" || e == "<") {
        edge = EdgeType::kSuccessor;
      } else if (e == "branch" || e == "+") {
        edge = EdgeType::kBranch;
      } else {
        return bad(where + ".edge", "must be \"successor\" or \"branch\"");
      }
    }
    BranchType type = BranchType::kTrunk;
    if (n.contains("branch_type")) {
      if (!n["branch_type"].is_string() ||
          !FromString(n["branch_type"].get<std::string>(), &type)) {
        return bad(where + ".branch_type", "unknown branch type");
      }
    }
    if (i == 0) {
      if (parent != -1)
        return bad(where + ".parent", "the first node must be the root (-1)");
      out.AddRoot(position, radius, type);
    } else {
      if (parent < 0)
        return bad(where + ".parent",
                   "a second root (only node 0 has parent -1)");
      if (parent >= static_cast<int64_t>(i)) {
        return bad(where + ".parent", std::to_string(parent) +
                                          " is not before node " +
                                          std::to_string(i));
      }
      if (edge == EdgeType::kSuccessor) {
        if (successor[parent] >= 0) {
          return bad(where + ".parent", "node " + std::to_string(parent) +
                                            " already has a successor (node " +
                                            std::to_string(successor[parent]) +
                                            ")");
        }
        successor[parent] = static_cast<int>(i);
      }
      out.AddNode(static_cast<int>(parent), edge, position, radius, type);
    }
    PlantNode& node = out.mutable_node(static_cast<int>(i));
    if (n.contains("label")) {
      if (!n["label"].is_string())
        return bad(where + ".label", "must be a string");
      node.label = n["label"].get<std::string>();
    }
    if (n.contains("features")) {
      if (!n["features"].is_object())
        return bad(where + ".features", "must be an object");
      for (const auto& [key, value] : n["features"].items()) {
        if (!value.is_string()) {
          return bad(where + ".features." + key, "must be a string");
        }
        node.features[key] = value.get<std::string>();
      }
    }
  }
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
