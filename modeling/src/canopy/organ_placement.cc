#include "plantkit/modeling/canopy/organ_placement.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <random>

#include "plantkit/modeling/canopy/leaf_inclination.h"

namespace plantkit {
namespace canopy {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// The upward unit perpendicular of t (Z minus its part along t), +X when t
// is vertical: phyllotaxis angle 0 is the upper side of a leaning axis.
Eigen::Vector3d StartReference(const Eigen::Vector3d& t) {
  const Eigen::Vector3d u = Eigen::Vector3d::UnitZ() - t.z() * t;
  if (u.norm() < 1e-6) return Eigen::Vector3d::UnitX();
  return u.normalized();
}

// Uniform in [0, 1) from the top 53 bits: the same on every platform,
// unlike std::uniform_real_distribution.
double Uniform(std::mt19937_64* rng) {
  return static_cast<double>((*rng)() >> 11) * (1.0 / 9007199254740992.0);
}

Status Bad(const std::string& source,
           int rule,
           const std::string& key,
           const std::string& what) {
  return Status::InvalidInput(source + ": /organs/rules/" +
                              std::to_string(rule) + (key.empty() ? "" : "/") +
                              key + ": " + what);
}

std::string Format(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

bool Carries(const OrganRule& rule, BranchType type) {
  if (rule.branch_types.empty()) return true;
  return std::find(rule.branch_types.begin(), rule.branch_types.end(), type) !=
         rule.branch_types.end();
}

// The organs a node's "organs" feature admits; absent: every type.
bool Admits(const PlantNode& node, const std::string& organ) {
  const auto it = node.features.find("organs");
  return it == node.features.end() || OrganListNames(it->second, organ);
}

// Nodes of an axis that end an internode (the trunk's root does not).
std::vector<int> InternodeNodes(const PlantGraph& plant, const Axis& axis) {
  std::vector<int> nodes;
  for (int n : axis.nodes)
    if (plant.node(n).parent >= 0) nodes.push_back(n);
  return nodes;
}

}  // namespace

bool PlacementOptions::IsValid(std::string* error) const {
  if (max_organs < 0) {
    *error = "max_organs = " + std::to_string(max_organs) + " (must be >= 0)";
    return false;
  }
  for (const std::string& s : stages) {
    if (s != "tender" && s != "mature" && s != "old") {
      *error = "stages: '" + s + "' (must be tender, mature or old)";
      return false;
    }
  }
  return true;
}

double PhyllotaxisAngleDeg(const OrganRule& rule, int node_index, int slot) {
  const int n = std::max(1, rule.per_node);
  const double in_node = 360.0 * slot / n;
  double a = 0.0;
  if (rule.phyllotaxis == "spiral") {
    a = node_index * rule.divergence_deg + in_node;
  } else if (rule.phyllotaxis == "distichous") {
    a = node_index * 180.0 + in_node;
  } else if (rule.phyllotaxis == "opposite") {
    a = 180.0 * slot;
  } else if (rule.phyllotaxis == "decussate") {
    a = node_index * 90.0 + 180.0 * slot;
  } else {  // whorled: successive whorls alternate by half the gap
    a = node_index * (180.0 / n) + in_node;
  }
  return std::fmod(a, 360.0);
}

double AxisInclinationDeg(const PlantGraph& plant, const Axis& axis) {
  if (axis.nodes.empty()) return 0.0;
  const int first = axis.base_node >= 0 ? axis.base_node : axis.nodes.front();
  const Eigen::Vector3d d =
      plant.node(axis.nodes.back()).position - plant.node(first).position;
  return InclinationToGround(d) / kDeg;
}

bool IsOrganList(const std::string& list) {
  if (list == "none") return true;
  for (size_t start = 0; start <= list.size();) {
    const size_t comma = std::min(list.find(',', start), list.size());
    if (comma == start) return false;
    for (size_t k = start; k < comma; ++k) {
      const unsigned char c = static_cast<unsigned char>(list[k]);
      if (!std::isalnum(c) && c != '_' && c != '-') return false;
    }
    start = comma + 1;
  }
  return true;
}

bool OrganListNames(const std::string& list, const std::string& organ) {
  for (size_t start = 0; start <= list.size();) {
    const size_t comma = std::min(list.find(',', start), list.size());
    if (comma - start == organ.size() &&
        list.compare(start, comma - start, organ) == 0)
      return true;
    start = comma + 1;
  }
  return false;
}

Status PlaceOrgans(const PlantGraph& plant,
                   const CanopySpec& canopy,
                   const std::vector<OrganTemplate>& templates,
                   const PlacementOptions& options,
                   const std::string& source,
                   std::vector<PlacedOrgan>* organs,
                   PlacementSummary* summary) {
  std::string error;
  if (!options.IsValid(&error))
    return Status::InvalidInput("placement options: " + error);
  if (templates.size() != canopy.templates.size())
    return Status::InvalidInput(
        "placement: the templates were not built from this canopy");
  std::vector<int> rules = options.rules;
  if (rules.empty())
    for (size_t i = 0; i < canopy.rules.size(); ++i) rules.push_back(int(i));
  for (int r : rules)
    if (r < 0 || r >= static_cast<int>(canopy.rules.size()))
      return Status::InvalidInput("placement: rule index " + std::to_string(r) +
                                  " out of range");

  const std::vector<Axis> axes = plant.Axes();
  const std::vector<int> ranks = plant.RanksFromTop();
  // Per axis: the internode nodes, tangents and reference directions.
  struct AxisFrames {
    std::vector<int> nodes;
    std::vector<Eigen::Vector3d> t, u;
    double inclination_deg = 0.0;
  };
  std::vector<AxisFrames> frames(axes.size());
  for (size_t a = 0; a < axes.size(); ++a) {
    AxisFrames& f = frames[a];
    f.nodes = InternodeNodes(plant, axes[a]);
    f.inclination_deg = AxisInclinationDeg(plant, axes[a]);
    // The polyline: bearing node, then the axis nodes.
    std::vector<Eigen::Vector3d> pts;
    if (axes[a].base_node >= 0)
      pts.push_back(plant.node(axes[a].base_node).position);
    for (int n : axes[a].nodes) pts.push_back(plant.node(n).position);
    const int offset =
        static_cast<int>(pts.size()) - static_cast<int>(axes[a].nodes.size());
    Eigen::Vector3d u_prev = Eigen::Vector3d::Zero(), t_prev;
    for (size_t k = 0; k < axes[a].nodes.size(); ++k) {
      const int i = static_cast<int>(k) + offset;
      const Eigen::Vector3d prev = pts[std::max(0, i - 1)];
      const Eigen::Vector3d next =
          pts[std::min(static_cast<int>(pts.size()) - 1, i + 1)];
      Eigen::Vector3d t = next - prev;
      if (t.norm() < 1e-12) t = Eigen::Vector3d::UnitZ();
      t.normalize();
      Eigen::Vector3d u;
      if (u_prev.isZero()) {
        u = StartReference(t);
      } else {
        u = Eigen::Quaterniond::FromTwoVectors(t_prev, t) * u_prev;
        u = (u - u.dot(t) * t);
        if (u.norm() < 1e-9) u = StartReference(t);
        u.normalize();
      }
      u_prev = u;
      t_prev = t;
      if (plant.node(axes[a].nodes[k]).parent >= 0) {
        f.t.push_back(t);
        f.u.push_back(u);
      }
    }
  }

  std::vector<PlacedOrgan> out;
  PlacementSummary sum;
  std::vector<bool> carrying(axes.size(), false);
  for (int r : rules) {
    const OrganRule& rule = canopy.rules[r];
    // Candidate templates: named or of the organ, narrowed by stage.
    std::vector<int> candidates;
    for (size_t k = 0; k < canopy.templates.size(); ++k) {
      const OrganTemplateSpec& t = canopy.templates[k];
      const bool named =
          rule.templates.empty()
              ? t.organ == rule.organ
              : std::find(rule.templates.begin(), rule.templates.end(),
                          t.name) != rule.templates.end();
      if (named) candidates.push_back(static_cast<int>(k));
    }
    if (candidates.empty())
      return Bad(source, r, "organ",
                 "no template of organ '" + rule.organ + "'");
    if (!options.stages.empty()) {
      std::vector<int> staged;
      for (int k : candidates)
        if (std::find(options.stages.begin(), options.stages.end(),
                      templates[k].stage) != options.stages.end())
          staged.push_back(k);
      if (!staged.empty()) candidates = staged;
    }
    std::function<double(int)> size_law;
    if (!rule.size_law.empty()) {
      auto it = options.size_laws.find(rule.size_law);
      if (it == options.size_laws.end())
        return Bad(source, r, "size_law",
                   "unknown law '" + rule.size_law +
                       "' (not in the species' laws as a length)");
      size_law = it->second;
    }
    // A rank range no axis of its branch types reaches is a mistake.
    if (rule.nodes == "range") {
      int longest = 0;
      bool owned = false;
      for (size_t a = 0; a < axes.size(); ++a) {
        if (!Carries(rule, axes[a].branch_type)) continue;
        owned = true;
        longest = std::max(longest, static_cast<int>(frames[a].nodes.size()));
      }
      if (owned && rule.rank_min > longest)
        return Bad(source, r, "ranks",
                   "rank range " + std::to_string(rule.rank_min) + "-" +
                       std::to_string(rule.rank_max) +
                       " is beyond every axis the rule owns (the longest has " +
                       std::to_string(longest) + " internodes)");
    }
    std::mt19937_64 rng(rule.seed * 0x9E3779B97F4A7C15ull ^ options.seed);
    const bool is_leaf = rule.organ == "leaf";
    for (size_t a = 0; a < axes.size(); ++a) {
      if (!Carries(rule, axes[a].branch_type)) continue;
      const AxisFrames& f = frames[a];
      const int n = static_cast<int>(f.nodes.size());
      const bool steep =
          std::fabs(f.inclination_deg) > kInclinationLawThresholdDeg;
      for (int k = 0; k < n; ++k) {
        const int node = f.nodes[k];
        if (!Admits(plant.node(node), rule.organ)) continue;
        const int rank = ranks[node];
        if (rule.nodes == "top" && rank != 1) continue;
        if (rule.nodes == "range" &&
            (rank < rule.rank_min || rank > rule.rank_max))
          continue;
        // Thirds of the axis by rank: top, middle, bottom.
        const int third = (3 * (rank - 1)) / std::max(1, n);
        const char* position =
            third <= 0 ? "top" : (third == 1 ? "middle" : "bottom");
        double base_length = 0.0;
        if (size_law) {
          base_length = size_law(rank);
          if (!std::isfinite(base_length) || !(base_length > 0))
            return Bad(source, r, "size_law",
                       "law '" + rule.size_law + "' gives " +
                           Format(base_length) + " m at rank " +
                           std::to_string(rank) + " (sizes must be > 0)");
        } else if (!rule.size_table.empty()) {
          base_length = rule.size_table[std::min<size_t>(
              rank - 1, rule.size_table.size() - 1)];
        } else if (rule.length > 0) {
          base_length = rule.length;
        }
        for (int slot = 0; slot < rule.per_node; ++slot) {
          if (static_cast<long>(out.size()) >= options.max_organs)
            return Status::InvalidInput(
                source + ": the rules place more than " +
                std::to_string(options.max_organs) +
                " organs (output budget, --max-organs)");
          PlacedOrgan o;
          o.rule = r;
          o.organ = rule.organ;
          o.axis = static_cast<int>(a);
          o.node = node;
          o.rank = rank;
          o.slot = slot;
          o.position = position;
          // Template by grow position among the candidates, then at random.
          std::vector<int> here;
          for (int c : candidates)
            if (templates[c].position == position ||
                templates[c].position == "any")
              here.push_back(c);
          if (here.empty()) here = candidates;
          o.templ = here[std::min<size_t>(
              here.size() - 1,
              static_cast<size_t>(Uniform(&rng) * here.size()))];
          const OrganTemplate& t = templates[o.templ];
          // Size: law, table or fixed, else the template's; variation; cap.
          double length = base_length > 0 ? base_length : t.length;
          const double v = rule.variation_percent / 100.0;
          length *= 1.0 + v * (2.0 * Uniform(&rng) - 1.0);
          if (rule.max_length > 0) length = std::min(length, rule.max_length);
          o.length = length;
          const double s = length / t.length;
          o.scale = Eigen::Vector3d(s, s, s);
          if (rule.length_width_ratio > 0 && t.width > 0)
            o.scale.y() = (length / rule.length_width_ratio) / t.width;
          // Where on the bark, and which way.
          o.phyllotaxis_deg = PhyllotaxisAngleDeg(rule, k, slot);
          const double phi = o.phyllotaxis_deg * kDeg;
          const Eigen::Vector3d& tt = f.t[k];
          const Eigen::Vector3d& uu = f.u[k];
          const Eigen::Vector3d radial =
              std::cos(phi) * uu + std::sin(phi) * tt.cross(uu);
          o.insertion = plant.node(node).position +
                        std::max(0.0, plant.node(node).radius) * radial;
          o.branch_inclination_deg = f.inclination_deg;
          if (rule.direction == "axis") {
            o.inclination_deg = InclinationToGround(tt) / kDeg;
            Eigen::Vector3d heading(tt.x(), tt.y(), 0.0);
            if (heading.norm() < 1e-9) heading = uu;
            o.orientation = OrganFrame(heading, o.inclination_deg * kDeg);
          } else {
            Eigen::Vector3d heading(radial.x(), radial.y(), 0.0);
            if (heading.norm() < 0.2)
              heading = Eigen::Vector3d(tt.x(), tt.y(), 0);
            if (heading.norm() < 1e-9) heading = radial;
            double incl = rule.inclination_deg * kDeg;
            if (is_leaf && rule.inclination_law) {
              if (steep && options.leaf_inclination) {
                incl = options.leaf_inclination(rank);
                o.by_law = true;
                ++sum.leaves_by_law;
              } else if (!steep) {
                o.optimize = true;
                ++sum.leaves_to_optimize;
              }
            }
            o.inclination_deg = incl / kDeg;
            o.orientation = OrganFrame(heading, incl);
          }
          ++sum.organs[rule.organ];
          carrying[a] = true;
          out.push_back(std::move(o));
        }
      }
    }
  }
  sum.axes_carrying =
      static_cast<int>(std::count(carrying.begin(), carrying.end(), true));
  *organs = std::move(out);
  if (summary) *summary = sum;
  return Status::Ok();
}

}  // namespace canopy
}  // namespace plantkit
