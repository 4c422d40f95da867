#include "plantkit/modeling/canopy/canopy_scene.h"

#include <cmath>
#include <map>
#include <sstream>
#include <tuple>

#include "plantkit/data_formats/organ_type.h"

namespace plantkit {
namespace canopy {
namespace {

// Divided by the exact power of ten (not multiplied by its inexact inverse):
// the result is the double nearest the decimal, so its shortest text is that
// decimal ("0.0503583", not "0.050358299999999995").
double RoundTo(double v, double step) {
  const double per_unit = std::round(1.0 / step);
  return std::round(v * per_unit) / per_unit;
}

template <typename Derived>
Eigen::Matrix<double, Derived::RowsAtCompileTime, 1> Round(
    const Eigen::MatrixBase<Derived>& v, double step) {
  Eigen::Matrix<double, Derived::RowsAtCompileTime, 1> out = v;
  for (int i = 0; i < out.size(); ++i) out[i] = RoundTo(out[i], step);
  return out;
}

}  // namespace

TriangleMesh TemplateWithPetiole(const OrganTemplate& templ,
                                 double length_ratio,
                                 double radius_ratio) {
  if (!(length_ratio > 0)) return templ.mesh;
  const double lp = templ.length / length_ratio;
  const double width = templ.width > 0 ? templ.width : templ.length;
  TriangleMesh out = PetioleMesh(lp, 0.5 * width / radius_ratio);
  TriangleMesh blade = templ.mesh;
  for (Eigen::Vector3f& p : blade.positions) p.x() += static_cast<float>(lp);
  // Keep UVs only when both parts have them (Append's rule).
  out.Append(blade);
  return out;
}

std::vector<OrganPart> TemplatePartsWithPetiole(const OrganTemplate& templ,
                                                double length_ratio,
                                                double radius_ratio) {
  std::vector<OrganPart> parts = templ.parts;
  if (parts.empty()) {
    OrganPart whole;
    whole.name = templ.name;
    whole.mesh = TemplateWithPetiole(templ, length_ratio, radius_ratio);
    whole.color = templ.color;
    parts.push_back(std::move(whole));
    return parts;
  }
  if (!(length_ratio > 0)) return parts;
  const double lp = templ.length / length_ratio;
  const double width = templ.width > 0 ? templ.width : templ.length;
  // The petiole (a flower's pedicel) is green like the receptacle or the
  // stems when the template has one.
  Eigen::Vector4f color = templ.color;
  for (const OrganPart& part : parts)
    if (part.name == "receptacle" || part.name == "stem") color = part.color;
  for (OrganPart& part : parts)
    for (Eigen::Vector3f& p : part.mesh.positions)
      p.x() += static_cast<float>(lp);
  OrganPart petiole;
  petiole.name = "petiole";
  petiole.mesh = PetioleMesh(lp, 0.5 * width / radius_ratio);
  petiole.color = color;
  parts.push_back(std::move(petiole));
  return parts;
}

Status AddOrgansToScene(const CanopySpec& canopy,
                        const std::vector<OrganTemplate>& templates,
                        const std::vector<PlacedOrgan>& organs,
                        Scene* scene,
                        CanopySceneSummary* summary) {
  CanopySceneSummary sum;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  if (auto it = scene->metadata.find("local_origin_m");
      it != scene->metadata.end()) {
    std::istringstream in(it->second);
    in >> origin.x() >> origin.y() >> origin.z();
    if (!in || !origin.allFinite()) origin.setZero();
  }
  // Axis nodes of the branch scene with an identity frame, by axis index.
  std::map<int, int> axis_node;
  for (size_t i = 0; i < scene->nodes.size(); ++i) {
    const SceneNode& n = scene->nodes[i];
    auto it = n.number_metadata.find("axis_id");
    if (n.organ == OrganType::kBranch && it != n.number_metadata.end() &&
        n.transform.IsIdentity() && n.parent < 0)
      axis_node[static_cast<int>(it->second)] = static_cast<int>(i);
  }
  int group = -1;
  auto group_node = [&]() {
    if (group < 0) {
      SceneNode g;
      g.name = "organs";
      group = scene->AddNode(g);
    }
    return group;
  };
  // Pool meshes per (template, petiole length ratio, radius ratio): one, or
  // one per part of a multi-part template.
  struct Pooled {
    std::vector<int> meshes;
    std::vector<std::string> parts;  // part names, "" for a single mesh
  };
  std::map<std::tuple<int, double, double>, Pooled> pool;
  std::map<std::string, int> counters;
  for (const PlacedOrgan& o : organs) {
    if (o.templ < 0 || o.templ >= static_cast<int>(templates.size()) ||
        o.rule < 0 || o.rule >= static_cast<int>(canopy.rules.size()))
      return Status::InvalidInput(
          "canopy scene: organ with a template or "
          "rule index out of range");
    const OrganTemplate& t = templates[o.templ];
    const OrganRule& rule = canopy.rules[o.rule];
    const auto key = std::make_tuple(o.templ, rule.petiole_length_ratio,
                                     rule.petiole_radius_ratio);
    auto found = pool.find(key);
    if (found == pool.end()) {
      std::string name = t.name;
      int variants = 0;
      for (const auto& [k, v] : pool) variants += std::get<0>(k) == o.templ;
      if (variants > 0) name += "_" + std::to_string(variants);
      Pooled entry;
      if (t.parts.empty()) {
        const int material =
            scene->FindOrAddMaterial("organ_" + t.name, t.color);
        entry.parts.push_back("");
        entry.meshes.push_back(
            scene->AddMesh(TemplateWithPetiole(t, rule.petiole_length_ratio,
                                               rule.petiole_radius_ratio),
                           material, name));
      } else {
        for (OrganPart& part : TemplatePartsWithPetiole(
                 t, rule.petiole_length_ratio, rule.petiole_radius_ratio)) {
          const int material = scene->FindOrAddMaterial(
              "organ_" + t.name + "/" + part.name, part.color);
          entry.meshes.push_back(scene->AddMesh(std::move(part.mesh), material,
                                                name + "/" + part.name));
          entry.parts.push_back(part.name);
        }
      }
      for (int mesh : entry.meshes) {
        ++sum.pool_meshes;
        sum.stored_triangles += scene->meshes[mesh].geometry.num_triangles();
      }
      found = pool.emplace(key, std::move(entry)).first;
    }
    SceneNode n;
    n.name = o.organ + "_" + std::to_string(counters[o.organ]++);
    auto ax = axis_node.find(o.axis);
    n.parent = ax != axis_node.end() ? ax->second : group_node();
    // Rounded to what a viewer keeps (float32: 6e-8 near 1) and far below
    // what a digitizer measures (1 um, 1e-6 of the template size): the glTF
    // JSON of 10^5 organs stays short with no visible change.
    n.transform.translation = Round(o.insertion - origin, 1e-6);
    n.transform.rotation.coeffs() =
        Round(o.orientation.normalized().coeffs(), 1e-7);
    n.transform.scale = Round(o.scale, 1e-6);
    const std::vector<int>& meshes = found->second.meshes;
    n.mesh = meshes[0];
    OrganType type = OrganType::kOther;
    if (!FromString(o.organ, &type) || type == OrganType::kNone ||
        type == OrganType::kBranch) {
      type = OrganType::kOther;
    }
    n.organ = type;
    if (type == OrganType::kOther) n.string_metadata["organ"] = o.organ;
    n.string_metadata["template"] = t.name;
    if (!t.stage.empty()) n.string_metadata["stage"] = t.stage;
    if (t.flowers > 0) n.number_metadata["flowers"] = t.flowers;
    n.number_metadata["rank"] = o.rank;
    n.number_metadata["axis"] = o.axis;
    n.number_metadata["inclination_deg"] = RoundTo(o.inclination_deg, 1e-2);
    // The bearing axis' inclination is the axis node's, stored once there
    // (28 bytes less per organ in the glTF); organs without an axis node
    // carry it themselves.
    const double axis_inclination = RoundTo(o.branch_inclination_deg, 1e-2);
    if (ax != axis_node.end()) {
      scene->nodes[ax->second].number_metadata["inclination_deg"] =
          axis_inclination;
    } else {
      n.number_metadata["branch_inclination_deg"] = axis_inclination;
    }
    const std::string node_name = n.name;
    const int organ_node = scene->AddNode(std::move(n));
    // Further parts: children drawn in the organ's frame, untagged so an
    // organ counts once (one short node per part, no transform).
    for (size_t k = 1; k < meshes.size(); ++k) {
      SceneNode part;
      part.name = node_name + "/" + found->second.parts[k];
      part.parent = organ_node;
      part.mesh = meshes[k];
      scene->AddNode(std::move(part));
    }
    for (int mesh : meshes)
      sum.expanded_triangles += scene->meshes[mesh].geometry.num_triangles();
    ++sum.organ_nodes;
  }
  if (summary) *summary = sum;
  return Status::Ok();
}

}  // namespace canopy
}  // namespace plantkit
