#include "plantkit/modeling/skeleton_edit.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/modeling/canopy/organ_placement.h"

namespace plantkit {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct OpName {
  SkeletonEditOp op;
  const char* name;
};
constexpr OpName kOps[] = {
    {SkeletonEditOp::kMoveNode, "move_node"},
    {SkeletonEditOp::kCopyBranch, "copy_branch"},
    {SkeletonEditOp::kMoveBranch, "move_branch"},
    {SkeletonEditOp::kDeleteBranch, "delete_branch"},
    {SkeletonEditOp::kCopyGroup, "copy_group"},
    {SkeletonEditOp::kMoveGroup, "move_group"},
    {SkeletonEditOp::kRotateGroup, "rotate_group"},
    {SkeletonEditOp::kScaleGroup, "scale_group"},
    {SkeletonEditOp::kDeleteGroup, "delete_group"},
    {SkeletonEditOp::kSetType, "set_type"},
    {SkeletonEditOp::kSetProperty, "set_property"},
    {SkeletonEditOp::kAddClusterBranches, "add_cluster_branches"},
};

Status Bad(const std::string& m) { return Status::InvalidInput(m); }

// The first node of the axis `id` is on (walking back along successors).
NodeId AxisFirst(const PlantGraph& g, NodeId id) {
  while (g.parent(id).valid() && g.edge(id) == EdgeType::kSuccessor)
    id = g.parent(id);
  return id;
}

std::vector<NodeId> AxisChain(const PlantGraph& g, NodeId first) {
  std::vector<NodeId> chain;
  for (NodeId n = first; n.valid(); n = g.successor(n)) chain.push_back(n);
  return chain;
}

std::vector<NodeId> Subtree(const PlantGraph& g, NodeId root) {
  std::vector<NodeId> out, stack{root};
  while (!stack.empty()) {
    const NodeId n = stack.back();
    stack.pop_back();
    out.push_back(n);
    for (NodeId c : g.children(n)) stack.push_back(c);
  }
  return out;
}

// Direction of the bearing axis at node b (mean of the segments on either
// side).
Eigen::Vector3d TangentAt(const PlantGraph& g, NodeId b) {
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  const Eigen::Vector3d p = g.node(b).position;
  if (g.parent(b).valid()) {
    const Eigen::Vector3d d = p - g.node(g.parent(b)).position;
    if (d.norm() > 0) t += d.normalized();
  }
  if (g.successor(b).valid()) {
    const Eigen::Vector3d d = g.node(g.successor(b)).position - p;
    if (d.norm() > 0) t += d.normalized();
  }
  return t.norm() > 1e-12 ? t.normalized() : Eigen::Vector3d::UnitZ();
}

Eigen::Vector3d Perpendicular(const Eigen::Vector3d& t) {
  Eigen::Vector3d u =
      Eigen::Vector3d::UnitX() - t.dot(Eigen::Vector3d::UnitX()) * t;
  if (u.norm() < 1e-6)
    u = Eigen::Vector3d::UnitY() - t.dot(Eigen::Vector3d::UnitY()) * t;
  return u.normalized();
}

PlantNode NewNode(const Eigen::Vector3d& position,
                  BranchType type,
                  double radius = 0.0) {
  PlantNode n;
  n.position = position;
  n.branch_type = type;
  n.radius = radius;
  return n;
}

// Rigid motion or scaling of node positions about `centre`.
void TransformNodes(PlantGraph* g,
                    const std::vector<NodeId>& nodes,
                    const Eigen::Vector3d& centre,
                    const Eigen::Matrix3d& linear,
                    const Eigen::Vector3d& offset,
                    double radius_factor) {
  for (NodeId n : nodes) {
    PlantNode& d = g->mutable_node(n);
    d.position = centre + linear * (d.position - centre) + offset;
    d.radius *= radius_factor;
  }
}

bool IsColour(const std::string& v) {
  return v.size() == 7 && v[0] == '#' &&
         std::all_of(v.begin() + 1, v.end(), [](char c) {
           return std::isxdigit(static_cast<unsigned char>(c));
         });
}

}  // namespace

const char* ToString(SkeletonEditOp op) {
  for (const OpName& o : kOps)
    if (o.op == op) return o.name;
  return "?";
}

bool FromString(const std::string& name, SkeletonEditOp* op) {
  for (const OpName& o : kOps) {
    if (name == o.name) {
      *op = o.op;
      return true;
    }
  }
  return false;
}

Status ApplySkeletonEdit(const SkeletonEdit& e,
                         PlantGraph* g,
                         SkeletonEditSummary* summary) {
  SkeletonEditSummary local;
  SkeletonEditSummary* sum = summary ? summary : &local;
  const bool batch =
      e.op == SkeletonEditOp::kSetType || e.op == SkeletonEditOp::kSetProperty;
  NodeId id(e.node);
  if (!batch) {
    if (e.node < 0 || !g->contains(id)) {
      return Bad("node " + std::to_string(e.node) + " does not exist");
    }
  }
  if (!e.vector.allFinite() || !e.axis.allFinite() ||
      !std::isfinite(e.angle_deg)) {
    return Bad("non-finite vector, axis or angle");
  }
  switch (e.op) {
    case SkeletonEditOp::kMoveNode: {
      PlantNode& d = g->mutable_node(id);
      d.position =
          e.absolute ? e.vector : Eigen::Vector3d(d.position + e.vector);
      sum->nodes_moved += 1;
      return Status::Ok();
    }
    case SkeletonEditOp::kMoveBranch: {
      const std::vector<NodeId> chain = AxisChain(*g, AxisFirst(*g, id));
      TransformNodes(g, chain, Eigen::Vector3d::Zero(),
                     Eigen::Matrix3d::Identity(), e.vector, 1.0);
      sum->nodes_moved += static_cast<int>(chain.size());
      sum->branches_changed += 1;
      return Status::Ok();
    }
    case SkeletonEditOp::kMoveGroup: {
      const std::vector<NodeId> nodes = Subtree(*g, AxisFirst(*g, id));
      TransformNodes(g, nodes, Eigen::Vector3d::Zero(),
                     Eigen::Matrix3d::Identity(), e.vector, 1.0);
      sum->nodes_moved += static_cast<int>(nodes.size());
      sum->branches_changed += 1;
      return Status::Ok();
    }
    case SkeletonEditOp::kDeleteBranch:
    case SkeletonEditOp::kDeleteGroup: {
      const NodeId first = AxisFirst(*g, id);
      if (!g->parent(first).valid()) return Bad("the trunk cannot be deleted");
      if (e.op == SkeletonEditOp::kDeleteBranch) {
        int borne = 0;
        for (NodeId n : AxisChain(*g, first))
          borne += static_cast<int>(g->branch_children(n).size());
        if (borne > 0) {
          return Bad("the branch bears " + std::to_string(borne) +
                     " branches; delete_group removes it with them");
        }
      }
      const int before = g->size();
      g->RemoveSubtree(first);
      sum->nodes_removed += before - g->size();
      sum->branches_changed += 1;
      return Status::Ok();
    }
    case SkeletonEditOp::kCopyBranch:
    case SkeletonEditOp::kCopyGroup: {
      const NodeId first = AxisFirst(*g, id);
      const NodeId old_base = g->parent(first);
      if (!old_base.valid())
        return Bad("the trunk cannot be copied (a plant has one trunk)");
      const NodeId bearer = e.bearer >= 0 ? NodeId(e.bearer) : old_base;
      if (!g->contains(bearer))
        return Bad("bearer " + std::to_string(e.bearer) + " does not exist");
      const std::vector<NodeId> chain = AxisChain(*g, first);
      const PlantGraph source =
          *g;  // grafting reads the source while the graph grows
      EditResult r = g->GraftSubtree(bearer, EdgeType::kBranch, source, first);
      std::vector<NodeId> added;
      for (const auto& m : r.source_to_new) added.push_back(m.second);
      if (e.op == SkeletonEditOp::kCopyBranch) {
        // The line mode copies the axis alone: drop the copied sub-branches.
        std::vector<NodeId> new_chain;
        for (const auto& m : r.source_to_new)
          if (std::find(chain.begin(), chain.end(), m.first) != chain.end())
            new_chain.push_back(m.second);
        for (NodeId n : new_chain) {
          const std::vector<int> branches = g->branch_children(n);
          for (int b : branches) g->RemoveSubtree(NodeId(b));
        }
        added = new_chain;
      }
      const Eigen::Vector3d from = source.node(old_base).position;
      const Eigen::Vector3d to = g->node(bearer).position;
      Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
      if (e.angle_deg != 0) {
        const Eigen::Vector3d axis = e.axis.norm() > 0
                                         ? Eigen::Vector3d(e.axis.normalized())
                                         : TangentAt(*g, bearer);
        R = Eigen::AngleAxisd(e.angle_deg * kPi / 180, axis).toRotationMatrix();
      }
      // Carry the copy to the new bearer, turn it there, then offset it.
      for (NodeId n : added) {
        PlantNode& d = g->mutable_node(n);
        d.position = to + R * (d.position - from) + e.vector;
      }
      sum->nodes_added += static_cast<int>(added.size());
      sum->branches_changed += 1;
      return Status::Ok();
    }
    case SkeletonEditOp::kRotateGroup:
    case SkeletonEditOp::kScaleGroup: {
      const NodeId first = AxisFirst(*g, id);
      const NodeId base = g->parent(first);
      const Eigen::Vector3d centre =
          g->node(base.valid() ? base : first).position;
      const std::vector<NodeId> nodes = Subtree(*g, first);
      if (e.op == SkeletonEditOp::kScaleGroup) {
        if (!(e.factor > 0) || !std::isfinite(e.factor)) {
          return Bad("scale factor must be > 0 (got " +
                     std::to_string(e.factor) + ")");
        }
        TransformNodes(g, nodes, centre, e.factor * Eigen::Matrix3d::Identity(),
                       Eigen::Vector3d::Zero(), e.factor);
      } else {
        Eigen::Vector3d axis = e.axis;
        if (axis.norm() == 0) {
          if (!base.valid())
            return Bad("rotating the trunk needs an explicit axis");
          axis = TangentAt(*g, base);
        }
        const Eigen::Matrix3d R =
            Eigen::AngleAxisd(e.angle_deg * kPi / 180, axis.normalized())
                .toRotationMatrix();
        TransformNodes(g, nodes, centre, R, Eigen::Vector3d::Zero(), 1.0);
      }
      sum->nodes_moved += static_cast<int>(nodes.size());
      sum->branches_changed += 1;
      return Status::Ok();
    }
    case SkeletonEditOp::kSetType:
    case SkeletonEditOp::kSetProperty: {
      if (e.op == SkeletonEditOp::kSetProperty) {
        static const char* kProps[] = {"colour", "texture", "organs", "radius"};
        if (std::find(std::begin(kProps), std::end(kProps), e.property) ==
            std::end(kProps)) {
          return Bad("unknown property '" + e.property +
                     "' (colour, texture, organs, radius)");
        }
        if (e.property == "colour" && !IsColour(e.value)) {
          return Bad("colour '" + e.value + "' is not #rrggbb");
        }
        if (e.property == "organs" && !canopy::IsOrganList(e.value)) {
          return Bad("organs '" + e.value +
                     "' is not 'none' or a comma-separated list of organ "
                     "types (e.g. 'leaf,fruit')");
        }
      }
      double radius = 0;
      if (e.property == "radius") {
        char* end = nullptr;
        radius = std::strtod(e.value.c_str(), &end);
        if (e.value.empty() || *end != '\0' || !(radius >= 0) ||
            !std::isfinite(radius)) {
          return Bad("radius '" + e.value + "' is not a number >= 0 (metres)");
        }
      }
      std::vector<int> axes_touched;
      const std::vector<int> axis_of = g->AxisOfNodes();
      for (int i = 0; i < g->size(); ++i) {
        PlantNode& d = g->mutable_node(i);
        if (d.branch_type != e.branch_type) continue;
        axes_touched.push_back(axis_of[i]);
        if (e.op == SkeletonEditOp::kSetType) {
          d.branch_type = e.new_type;
        } else if (e.property == "radius") {
          // Given by the user, kept like a measurement; 0 hands the node
          // back to the pipe model.
          d.radius = radius;
          d.radius_source =
              radius > 0 ? ValueSource::kMeasured : ValueSource::kUnknown;
        } else {
          d.features[e.property] = e.value;
        }
      }
      std::sort(axes_touched.begin(), axes_touched.end());
      sum->branches_changed += static_cast<int>(
          std::unique(axes_touched.begin(), axes_touched.end()) -
          axes_touched.begin());
      return Status::Ok();
    }
    case SkeletonEditOp::kAddClusterBranches: {
      if (e.count <= 0 || e.count > 100000)
        return Bad("count must be in [1, 100000]");
      if (!(e.length > 0) || !std::isfinite(e.length))
        return Bad("length must be > 0 (metres)");
      if (!(e.from >= 0 && e.from < e.to && e.to <= 1)) {
        return Bad("from and to must satisfy 0 <= from < to <= 1");
      }
      if (!(e.angle_deg > 0 && e.angle_deg < 180))
        return Bad("angle_deg must be in (0, 180)");
      const NodeId first = AxisFirst(*g, id);
      std::vector<NodeId> chain = AxisChain(*g, first);
      std::vector<Eigen::Vector3d> poly;
      if (g->parent(first).valid())
        poly.push_back(g->node(g->parent(first)).position);
      for (NodeId n : chain) poly.push_back(g->node(n).position);
      std::vector<double> cum(poly.size(), 0.0);
      for (size_t i = 1; i < poly.size(); ++i)
        cum[i] = cum[i - 1] + (poly[i] - poly[i - 1]).norm();
      const double total = cum.back();
      if (!(total > 0)) return Bad("the branch has no length");
      // Where each cluster goes, decided before any edit.
      struct Site {
        size_t seg;
        double t;
      };
      std::vector<Site> sites;
      for (int k = 0; k < e.count; ++k) {
        const double s =
            total * (e.from + (e.to - e.from) * (k + 0.5) / e.count);
        size_t seg = 1;
        while (seg + 1 < cum.size() && cum[seg] < s) ++seg;
        const double len = cum[seg] - cum[seg - 1];
        sites.push_back(
            {seg,
             len > 0 ? std::clamp((s - cum[seg - 1]) / len, 0.0, 1.0) : 1.0});
      }
      const size_t offset =
          poly.size() - chain.size();  // 1 when poly starts at the base
      Eigen::Vector3d u0 = Perpendicular((poly[1] - poly[0]).normalized());
      for (int k = 0; k < e.count; ++k) {
        const Site& site = sites[k];
        const Eigen::Vector3d a = poly[site.seg - 1], b = poly[site.seg];
        const Eigen::Vector3d t = (b - a).normalized();
        const Eigen::Vector3d q = a + site.t * (b - a);
        const NodeId end_node = chain[site.seg - offset];
        NodeId at;
        if (site.t >= 1.0 - 1e-12) {
          at = end_node;
        } else if (site.t <= 1e-12 && site.seg - 1 >= offset) {
          at = chain[site.seg - 1 - offset];
        } else {
          // A node splits the internode at the cluster's insertion.
          EditResult r = g->SplitInternode(
              end_node, NewNode(q, g->node(end_node).branch_type));
          at = r.added.front();
          sum->nodes_added += 1;
        }
        Eigen::Vector3d u = u0 - u0.dot(t) * t;
        u = u.norm() > 1e-9 ? u.normalized() : Perpendicular(t);
        u = Eigen::AngleAxisd(k * e.divergence_deg * kPi / 180, t) * u;
        const double ang = e.angle_deg * kPi / 180;
        const Eigen::Vector3d dir = std::cos(ang) * t + std::sin(ang) * u;
        g->AddNode(at, EdgeType::kBranch,
                   NewNode(q + e.length * dir, e.cluster_type));
        sum->nodes_added += 1;
      }
      sum->branches_changed += e.count;
      return Status::Ok();
    }
  }
  return Status::Internal("unhandled edit op");
}

Status ParseSkeletonEditScript(const std::string& text,
                               const std::string& source,
                               std::vector<SkeletonEdit>* steps) {
  int too_deep = 0;
  nlohmann::json::parser_callback_t guard =
      [&](int depth, nlohmann::json::parse_event_t, nlohmann::json&) {
        if (depth > 6) too_deep = 1;
        return depth <= 6;
      };
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text, guard);
  } catch (const nlohmann::json::parse_error& ex) {
    return Bad(source + ": not valid JSON at byte " + std::to_string(ex.byte));
  } catch (const nlohmann::json::exception&) {
    return Bad(source + ": not valid JSON (a number out of range)");
  }
  if (too_deep) return Bad(source + ": nested deeper than an edit script");
  if (!j.is_object() || !j.contains("steps") || !j["steps"].is_array()) {
    return Bad(source + ": expected {\"steps\": [...]}");
  }
  std::vector<SkeletonEdit> out;
  for (size_t i = 0; i < j["steps"].size(); ++i) {
    const nlohmann::json& s = j["steps"][i];
    const std::string at = source + ": steps[" + std::to_string(i) + "]";
    if (!s.is_object()) return Bad(at + ": expected an object");
    SkeletonEdit e;
    if (!s.contains("op") || !s["op"].is_string() ||
        !FromString(s["op"].get<std::string>(), &e.op)) {
      return Bad(
          at +
          ".op: expected one of move_node, copy_branch, move_branch, "
          "delete_branch, "
          "copy_group, move_group, rotate_group, scale_group, delete_group, "
          "set_type, set_property, add_cluster_branches");
    }
    for (auto it = s.begin(); it != s.end(); ++it) {
      static const char* kKeys[] = {
          "op",           "node",      "to",     "by",     "bearer",
          "axis",         "angle_deg", "factor", "type",   "new_type",
          "property",     "value",     "count",  "length", "divergence_deg",
          "cluster_type", "from",      "comment"};
      if (std::find(std::begin(kKeys), std::end(kKeys), it.key()) ==
          std::end(kKeys)) {
        return Bad(at + "." + it.key() + ": unknown key");
      }
    }
    auto number = [&](const char* key, double* v) -> Status {
      if (!s.contains(key)) return Status::Ok();
      if (!s[key].is_number())
        return Bad(at + "." + key + ": expected a number");
      *v = s[key].get<double>();
      if (!std::isfinite(*v)) return Bad(at + "." + key + ": not finite");
      return Status::Ok();
    };
    auto vec = [&](const char* key, Eigen::Vector3d* v) -> Status {
      if (!s.contains(key)) return Status::Ok();
      const auto& a = s[key];
      if (!a.is_array() || a.size() != 3 || !a[0].is_number() ||
          !a[1].is_number() || !a[2].is_number()) {
        return Bad(at + "." + key + ": expected [x, y, z]");
      }
      *v = Eigen::Vector3d(a[0].get<double>(), a[1].get<double>(),
                           a[2].get<double>());
      if (!v->allFinite()) return Bad(at + "." + key + ": not finite");
      return Status::Ok();
    };
    auto type = [&](const char* key, BranchType* t) -> Status {
      if (!s.contains(key)) return Status::Ok();
      std::string name = s[key].is_string() ? s[key].get<std::string>() : "";
      std::replace(name.begin(), name.end(), '-', '_');
      if (!FromString(name, t))
        return Bad(at + "." + key + ": expected a branch type name");
      return Status::Ok();
    };
    double node = -1, bearer = -1, count = 0;
    Status st;
    if (!(st = number("node", &node)).ok() ||
        !(st = number("bearer", &bearer)).ok() ||
        !(st = number("angle_deg", &e.angle_deg)).ok() ||
        !(st = number("factor", &e.factor)).ok() ||
        !(st = number("count", &count)).ok() ||
        !(st = number("length", &e.length)).ok() ||
        !(st = number("divergence_deg", &e.divergence_deg)).ok() ||
        !(st = number("from", &e.from)).ok() ||
        !(st = vec("axis", &e.axis)).ok() ||
        !(st = type("type", &e.branch_type)).ok() ||
        !(st = type("new_type", &e.new_type)).ok() ||
        !(st = type("cluster_type", &e.cluster_type)).ok())
      return st;
    if (s.contains("to") && s["to"].is_number()) {
      if (!(st = number("to", &e.to)).ok()) return st;
    } else if (s.contains("to")) {
      if (!(st = vec("to", &e.vector)).ok()) return st;
      e.absolute = true;
    }
    if (!(st = vec("by", &e.vector)).ok()) return st;
    if (node != std::floor(node) || bearer != std::floor(bearer) ||
        count != std::floor(count) || std::abs(node) > 2e9 ||
        std::abs(bearer) > 2e9 || std::abs(count) > 2e9) {
      return Bad(at + ": node, bearer and count are integers");
    }
    e.node = static_cast<int>(node);
    e.bearer = static_cast<int>(bearer);
    e.count = static_cast<int>(count);
    const bool batch = e.op == SkeletonEditOp::kSetType ||
                       e.op == SkeletonEditOp::kSetProperty;
    if (!batch && !s.contains("node")) return Bad(at + ".node: missing");
    if (batch && !s.contains("type"))
      return Bad(at + ".type: missing (the branches to change)");
    if (e.op == SkeletonEditOp::kSetType && !s.contains("new_type"))
      return Bad(at + ".new_type: missing");
    if (e.op == SkeletonEditOp::kSetProperty) {
      if (!s.contains("property") || !s["property"].is_string())
        return Bad(at +
                   ".property: expected colour, texture, organs or radius");
      e.property = s["property"].get<std::string>();
      if (!s.contains("value")) return Bad(at + ".value: missing");
      e.value = s["value"].is_string() ? s["value"].get<std::string>()
                                       : s["value"].dump();
    }
    if (e.op == SkeletonEditOp::kMoveNode && !s.contains("to") &&
        !s.contains("by"))
      return Bad(at + ": move_node needs \"to\" or \"by\"");
    if (e.op == SkeletonEditOp::kScaleGroup && !(e.factor > 0))
      return Bad(at + ".factor: must be > 0");
    out.push_back(e);
  }
  *steps = std::move(out);
  return Status::Ok();
}

Status ReadSkeletonEditScript(const std::string& path,
                              std::vector<SkeletonEdit>* steps) {
  std::string text;
  Status s = ReadFileToString(path, &text);
  if (!s.ok()) return s;
  return ParseSkeletonEditScript(text, path, steps);
}

Status ApplySkeletonEditScript(const std::vector<SkeletonEdit>& steps,
                               int count,
                               const std::string& source,
                               PlantGraph* graph,
                               SkeletonEditSummary* summary) {
  const int n = count < 0 ? static_cast<int>(steps.size())
                          : std::min(count, static_cast<int>(steps.size()));
  PlantGraph work = *graph;  // all or nothing
  SkeletonEditSummary sum;
  for (int i = 0; i < n; ++i) {
    Status s = ApplySkeletonEdit(steps[i], &work, &sum);
    if (!s.ok()) {
      return Status::InvalidInput(source + ": steps[" + std::to_string(i) +
                                  "] (" + ToString(steps[i].op) +
                                  "): " + s.message());
    }
  }
  std::string why;
  if (!work.IsValid(&why)) {
    return Status::Internal(
        source + ": the edited skeleton is not a valid tree: " + why);
  }
  *graph = std::move(work);
  if (summary) *summary = sum;
  return Status::Ok();
}

}  // namespace plantkit
