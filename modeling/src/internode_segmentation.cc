#include "plantkit/modeling/internode_segmentation.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

namespace plantkit {
namespace {

// Deterministic uniform value in [-1, 1] (independent of the standard
// library's distribution implementation, so output is identical everywhere).
double UniformSigned(std::mt19937_64* rng) {
  const double u01 =
      static_cast<double>((*rng)() >> 11) * (1.0 / 9007199254740992.0);
  return 2.0 * u01 - 1.0;
}

// Multiplies lengths by (1 + v u) with zero length-weighted mean u in [-1, 1],
// so their sum is unchanged.
void ApplyVariation(double variation_percent,
                    std::mt19937_64* rng,
                    std::vector<double>* lengths) {
  if (variation_percent <= 0.0 || lengths->empty()) return;
  std::vector<double> u(lengths->size());
  double weighted = 0.0, total = 0.0;
  for (size_t i = 0; i < u.size(); ++i) {
    u[i] = UniformSigned(rng);
    weighted += (*lengths)[i] * u[i];
    total += (*lengths)[i];
  }
  if (total <= 0.0) return;
  const double mean = weighted / total;
  double max_abs = 0.0;
  for (double& x : u) {
    x -= mean;
    max_abs = std::max(max_abs, std::abs(x));
  }
  const double scale = max_abs > 1.0 ? 1.0 / max_abs : 1.0;
  const double v = variation_percent / 100.0;
  for (size_t i = 0; i < u.size(); ++i) (*lengths)[i] *= 1.0 + v * u[i] * scale;
}

// An axis polyline: point k is a node of the input (ids[k]); s[k] arc length.
struct Polyline {
  std::vector<int> ids;
  std::vector<double> s;
  double length() const { return s.back(); }
};

struct NewNode {
  double s = 0.0;     // arc length along the axis polyline
  int original = -1;  // input node kept here, -1 for a new node
};

}  // namespace

const char* ToString(SegmentationMode mode) {
  return mode == SegmentationMode::kEqual ? "equal" : "allometric";
}

bool FromString(const std::string& name, SegmentationMode* mode) {
  if (name == "equal") {
    *mode = SegmentationMode::kEqual;
    return true;
  }
  if (name == "allometric") {
    *mode = SegmentationMode::kAllometric;
    return true;
  }
  return false;
}

bool InternodeSegmentationOptions::IsValid(std::string* error) const {
  std::ostringstream why;
  if (mode == SegmentationMode::kEqual && internode_count <= 0 &&
      !(std::isfinite(internode_length) && internode_length > 0.0)) {
    why << "internode_length = " << internode_length << " (must be > 0 m)";
  } else if (internode_count < 0) {
    why << "internode_count = " << internode_count << " (must be >= 0)";
  } else if (!std::isfinite(p1) || !std::isfinite(p2) || !std::isfinite(p3)) {
    why << "p1, p2, p3 = " << p1 << ", " << p2 << ", " << p3
        << " (must be finite)";
  } else if (mode == SegmentationMode::kAllometric && law) {
    const double y1 = law(1);
    if (!(std::isfinite(y1) && y1 > 0.0))
      why << "law(1) = " << y1 << " (the tip internode must be > 0 m)";
  } else if (mode == SegmentationMode::kAllometric && !(p1 + p2 + p3 > 0.0)) {
    why << "p1 + p2 + p3 = " << p1 + p2 + p3
        << " (the tip internode y(1) must be > 0 cm)";
  } else if (max_internodes_per_axis < 1) {
    why << "max_internodes_per_axis = " << max_internodes_per_axis
        << " (must be >= 1)";
  } else if (!(std::isfinite(variation_percent) && variation_percent >= 0.0 &&
               variation_percent < 100.0)) {
    why << "variation_percent = " << variation_percent
        << " (must be in [0, 100))";
  } else if (max_nodes < 1) {
    why << "max_nodes = " << max_nodes << " (must be >= 1)";
  }
  if (why.str().empty()) return true;
  if (error) *error = why.str();
  return false;
}

double AllometricInternodeLength(const InternodeSegmentationOptions& options,
                                 int rank_from_top) {
  if (options.law) return options.law(rank_from_top);
  const double x = rank_from_top;
  return (options.p1 * x * x + options.p2 * x + options.p3) / 100.0;
}

std::string InternodeSegmentationSummary::BriefReport() const {
  int internodes = 0;
  for (const AxisSegmentation& a : axes) internodes += a.internodes;
  std::ostringstream out;
  out << axes.size() << " axes: " << original_nodes << " -> " << nodes
      << " nodes, " << internodes << " internodes";
  return out.str();
}

namespace {

// Step 1: options valid, a valid non-empty plant, the output another graph.
Status CheckSegmentationInput(const PlantGraph& input,
                              const InternodeSegmentationOptions& options,
                              const PlantGraph* output) {
  std::string error;
  if (!options.IsValid(&error)) {
    return Status::InvalidInput("internode segmentation options: " + error);
  }
  if (input.empty())
    return Status::InvalidInput("internode segmentation: empty plant graph");
  if (!input.IsValid(&error)) {
    return Status::InvalidInput(
        "internode segmentation: invalid plant graph: " + error);
  }
  if (output == &input) {
    return Status::InvalidInput(
        "internode segmentation: output must not be the input");
  }
  return Status::Ok();
}

Status OverBudget(long max_nodes, const std::string& what) {
  return Status::InvalidInput(
      "internode segmentation: " + what + " would make more than " +
      std::to_string(max_nodes) +
      " nodes (the output budget; raise it with --max-nodes / max_nodes)");
}

// A node bears branches when it has more children than its successor.
bool BearsBranches(const PlantGraph& input, int i) {
  const int successor = input.Successor(i) >= 0 ? 1 : 0;
  return static_cast<int>(input.Children(i).size()) > successor;
}

// Step 2: the axis as a polyline from its bearing node (for a branch) to
// its tip, with arc lengths.
Polyline AxisPolyline(const PlantGraph& input, const Axis& axis) {
  Polyline poly;
  if (axis.base_node >= 0) poly.ids.push_back(axis.base_node);
  poly.ids.insert(poly.ids.end(), axis.nodes.begin(), axis.nodes.end());
  poly.s.push_back(0.0);
  for (size_t k = 1; k < poly.ids.size(); ++k) {
    poly.s.push_back(poly.s.back() + (input.node(poly.ids[k]).position -
                                      input.node(poly.ids[k - 1]).position)
                                         .norm());
  }
  return poly;
}

// Step 3, equal mode: every original internode divided into a count of
// equal parts (options.internode_count spread over the axis by length, or
// internode_length each), lengths varied, the original nodes kept.
Status DivideEqually(const Polyline& poly,
                     const InternodeSegmentationOptions& options,
                     std::mt19937_64* rng,
                     long* total_nodes,
                     std::vector<NewNode>* nodes) {
  const long max_nodes = options.max_nodes;
  const double L = poly.length();
  const int segments = static_cast<int>(poly.ids.size()) - 1;
  std::vector<long> count(segments, 1);
  if (options.internode_count > 0) {
    std::vector<std::pair<double, int>> remainder;
    long assigned = 0;
    for (int k = 0; k < segments; ++k) {
      const double q =
          options.internode_count * (poly.s[k + 1] - poly.s[k]) / L;
      count[k] = std::max(1L, static_cast<long>(std::floor(q)));
      assigned += count[k];
      remainder.emplace_back(-(q - std::floor(q)), k);
    }
    std::stable_sort(remainder.begin(), remainder.end());
    for (size_t r = 0;
         r < remainder.size() && assigned < options.internode_count; ++r) {
      ++count[remainder[r].second];
      ++assigned;
    }
  } else {
    for (int k = 0; k < segments; ++k) {
      const double q = (poly.s[k + 1] - poly.s[k]) / options.internode_length;
      if (q > max_nodes) {
        return OverBudget(max_nodes,
                          "internode_length = " +
                              std::to_string(options.internode_length) + " m");
      }
      count[k] = std::max(1L, std::lround(q));
    }
  }
  for (int k = 0; k < segments; ++k) {
    *total_nodes += count[k];
    if (*total_nodes > max_nodes) {
      return OverBudget(
          max_nodes,
          options.internode_count > 0
              ? "internode_count = " + std::to_string(options.internode_count)
              : "the segmentation");
    }
    const double seg = poly.s[k + 1] - poly.s[k];
    std::vector<double> lengths(count[k], seg / count[k]);
    ApplyVariation(options.variation_percent, rng, &lengths);
    double s = poly.s[k];
    for (long j = 0; j + 1 < count[k]; ++j) {
      s += lengths[j];
      nodes->push_back({s, -1});
    }
    nodes->push_back({poly.s[k + 1], poly.ids[k + 1]});
  }
  return Status::Ok();
}

// Step 3, allometric mode: lengths by rank from the top, y(1) at the tip,
// as many as best fill the axis and scaled to its length, varied; original
// nodes bearing branches kept (moved onto the nearest boundary or added).
Status DivideAllometrically(const PlantGraph& input,
                            const Polyline& poly,
                            const InternodeSegmentationOptions& options,
                            std::mt19937_64* rng,
                            long* total_nodes,
                            AxisSegmentation* info,
                            std::vector<NewNode>* nodes) {
  const long max_nodes = options.max_nodes;
  const double L = poly.length();
  std::vector<double> law;  // law[x - 1] = y(x) [m]
  double sum_y = 0.0;
  int best_n = 1;
  for (int x = 1; x <= options.max_internodes_per_axis; ++x) {
    if (x > max_nodes) return OverBudget(max_nodes, "the internode law");
    const double y = AllometricInternodeLength(options, x);
    if (!(y > 0.0)) break;
    law.push_back(y);
    const double previous = sum_y;
    sum_y += y;
    best_n = x;
    if (sum_y >= L) {
      if (x > 1 && L - previous < sum_y - L) {
        best_n = x - 1;
        law.pop_back();
        sum_y = previous;
      }
      break;
    }
  }
  info->scale = L / sum_y;
  // From the base: ranks best_n, ..., 1.
  std::vector<double> lengths;
  for (int x = best_n; x >= 1; --x) lengths.push_back(law[x - 1] * info->scale);
  ApplyVariation(options.variation_percent, rng, &lengths);
  std::vector<NewNode> bounds;  // interior boundaries, then the tip
  double s = 0.0;
  for (size_t j = 0; j + 1 < lengths.size(); ++j) {
    s += lengths[j];
    bounds.push_back({s, -1});
  }
  bounds.push_back({L, poly.ids.back()});
  // Original nodes bearing branches (not the tip, which is always kept).
  for (size_t k = 1; k + 1 < poly.ids.size(); ++k) {
    const int id = poly.ids[k];
    if (!BearsBranches(input, id)) continue;
    const double sk = poly.s[k];
    if (options.keep_branch_nodes) {
      size_t best = 0;
      for (size_t j = 1; j < bounds.size(); ++j) {
        if (std::abs(bounds[j].s - sk) < std::abs(bounds[best].s - sk))
          best = j;
      }
      const bool is_tip = best + 1 == bounds.size();
      if (!is_tip && bounds[best].original < 0) {
        bounds[best] = {sk, id};
      } else {
        auto at = std::upper_bound(
            bounds.begin(), bounds.end(), sk,
            [](double v, const NewNode& n) { return v < n.s; });
        bounds.insert(at, {sk, id});
      }
      ++info->kept_branch_nodes;
    }
  }
  *total_nodes += static_cast<long>(bounds.size());
  if (*total_nodes > max_nodes)
    return OverBudget(max_nodes, "the segmentation");
  nodes->insert(nodes->end(), bounds.begin(), bounds.end());
  return Status::Ok();
}

// Step 4: the new axis into `out`: original nodes copied with their label,
// features and sources, new ones on the polyline with interpolated radius.
// *emitted gets the output index of every new node.
void EmitAxis(const PlantGraph& input,
              const Axis& axis,
              const Polyline& poly,
              const std::vector<NewNode>& nodes,
              const std::vector<int>& attach,
              PlantGraph* out,
              std::vector<int>* emitted) {
  const BranchType type = input.node(axis.nodes.front()).branch_type;
  int segment = 0;
  for (size_t j = 0; j < nodes.size(); ++j) {
    const NewNode& nn = nodes[j];
    int index;
    if (nn.original >= 0) {
      const PlantNode& src = input.node(nn.original);
      if (j == 0 && axis.base_node < 0) {
        index = out->AddRoot(src.position, src.radius, src.branch_type);
      } else {
        const int parent = j == 0 ? attach[axis.base_node] : emitted->back();
        index = out->AddNode(parent,
                             j == 0 ? EdgeType::kBranch : EdgeType::kSuccessor,
                             src.position, src.radius, src.branch_type);
      }
      out->mutable_node(index).label = src.label;
      out->mutable_node(index).features = src.features;
      out->mutable_node(index).position_source = src.position_source;
      out->mutable_node(index).radius_source = src.radius_source;
    } else {
      // A point on the polyline at arc nn.s, radius interpolated.
      while (segment + 2 < static_cast<int>(poly.s.size()) &&
             poly.s[segment + 1] < nn.s) {
        ++segment;
      }
      const double s0 = poly.s[segment], s1 = poly.s[segment + 1];
      const double t =
          s1 > s0 ? std::clamp((nn.s - s0) / (s1 - s0), 0.0, 1.0) : 0.0;
      const PlantNode& n0 = input.node(poly.ids[segment]);
      const PlantNode& n1 = input.node(poly.ids[segment + 1]);
      const Eigen::Vector3d p = n0.position + t * (n1.position - n0.position);
      // Interpolated only between two known radii: toward an unknown one (0)
      // it would fall to nothing and be kept as if measured, pinching the axis.
      const bool known = n0.radius > 0.0 && n1.radius > 0.0;
      const double r = known ? n0.radius + t * (n1.radius - n0.radius) : 0.0;
      const int parent = j == 0 ? attach[axis.base_node] : emitted->back();
      index = out->AddNode(parent,
                           j == 0 ? EdgeType::kBranch : EdgeType::kSuccessor, p,
                           r, type);
      PlantNode& made = out->mutable_node(index);
      // The branch's own look and organ list (batch edits set them on every
      // node of a branch) carry over from the next original node.
      for (const char* key : {"colour", "texture", "organs"}) {
        const auto it = n1.features.find(key);
        if (it != n1.features.end()) made.features.insert(*it);
      }
      made.features["segmented"] = "1";
      made.position_source = PositionSource::kDerived;
      made.radius_source =
          known ? ValueSource::kDerived : ValueSource::kUnknown;
    }
    emitted->push_back(index);
  }
}

// Step 4b: a known radius on an original node that the division dropped (a
// sketch stroke's width at its start, a caliper reading between internodes)
// moves to the nearest new node still without one, so it is not lost.
void CarryDroppedRadii(const PlantGraph& input,
                       const Axis& axis,
                       const Polyline& poly,
                       const std::vector<NewNode>& nodes,
                       const std::vector<int>& emitted,
                       PlantGraph* out) {
  // `nodes` is sorted by arc length; a kept original sits at its own arc.
  const auto by_s = [](const NewNode& n, double v) { return n.s < v; };
  for (size_t k = (axis.base_node >= 0 ? 1 : 0); k < poly.ids.size(); ++k) {
    const PlantNode& src = input.node(poly.ids[k]);
    if (!(src.radius > 0.0)) continue;
    const auto at =
        std::lower_bound(nodes.begin(), nodes.end(), poly.s[k], by_s);
    bool kept = false;
    for (auto q = at; q != nodes.end() && q->s <= poly.s[k]; ++q)
      kept |= q->original == poly.ids[k];
    if (kept) continue;
    auto after = at;
    while (after != nodes.end() && after->original >= 0) ++after;
    auto before = nodes.end();
    for (auto q = at; q != nodes.begin();) {
      if ((--q)->original < 0) {
        before = q;
        break;
      }
    }
    auto nearest = after;
    if (before != nodes.end() &&
        (after == nodes.end() || poly.s[k] - before->s < after->s - poly.s[k]))
      nearest = before;
    if (nearest == nodes.end()) continue;
    PlantNode& node = out->mutable_node(emitted[nearest - nodes.begin()]);
    if (node.radius > 0.0) continue;
    node.radius = src.radius;
    node.radius_source = src.radius_source;
  }
}

// Step 5: where the branches borne by this axis's original nodes go (the
// node kept for it, or the new node nearest along the curve).
void RecordAttachments(const PlantGraph& input,
                       const Axis& axis,
                       const Polyline& poly,
                       const std::vector<NewNode>& nodes,
                       const std::vector<int>& emitted,
                       std::vector<int>* attach) {
  for (size_t k = (axis.base_node >= 0 ? 1 : 0); k < poly.ids.size(); ++k) {
    const int id = poly.ids[k];
    int found = -1;
    for (size_t j = 0; j < nodes.size(); ++j) {
      if (nodes[j].original == id) found = static_cast<int>(j);
    }
    if (found < 0 && BearsBranches(input, id)) {
      found = 0;
      for (size_t j = 1; j < nodes.size(); ++j) {
        if (std::abs(nodes[j].s - poly.s[k]) <
            std::abs(nodes[found].s - poly.s[k])) {
          found = static_cast<int>(j);
        }
      }
    }
    if (found >= 0) (*attach)[id] = emitted[found];
  }
}

}  // namespace

Status SegmentInternodes(const PlantGraph& input,
                         const InternodeSegmentationOptions& options,
                         PlantGraph* output,
                         InternodeSegmentationSummary* summary) {
  Status status = CheckSegmentationInput(input, options, output);
  if (!status.ok()) return status;
  InternodeSegmentationSummary local;
  InternodeSegmentationSummary& sum = summary ? *summary : local;
  sum = InternodeSegmentationSummary();
  sum.original_nodes = input.size();

  std::mt19937_64 rng(options.seed);
  const std::vector<Axis> axes = input.Axes();
  PlantGraph out;
  // Input node -> output node that its branches are borne by.
  std::vector<int> attach(input.size(), -1);
  long total_nodes = 0;
  for (size_t a = 0; a < axes.size(); ++a) {
    const Axis& axis = axes[a];
    const Polyline poly = AxisPolyline(input, axis);
    const double L = poly.length();
    AxisSegmentation info;
    info.axis = static_cast<int>(a);
    info.original_internodes = static_cast<int>(poly.ids.size()) - 1;
    info.length = L;

    // The nodes of the new axis as arc lengths (for a branch, the bearing node
    // at s = 0 is not part of it).
    std::vector<NewNode> nodes;
    if (axis.base_node < 0) nodes.push_back({0.0, poly.ids[0]});
    if (L <= 0.0 || poly.ids.size() < 2) {
      // Nothing to divide (a single node or zero length): keep the axis.
      for (size_t k = 1; k < poly.ids.size(); ++k)
        nodes.push_back({poly.s[k], poly.ids[k]});
    } else if (options.mode == SegmentationMode::kEqual) {
      status = DivideEqually(poly, options, &rng, &total_nodes, &nodes);
    } else {
      status = DivideAllometrically(input, poly, options, &rng, &total_nodes,
                                    &info, &nodes);
    }
    if (!status.ok()) return status;

    std::vector<int> emitted;
    EmitAxis(input, axis, poly, nodes, attach, &out, &emitted);
    info.internodes =
        static_cast<int>(emitted.size()) - (axis.base_node < 0 ? 1 : 0);
    for (size_t j = 0; j < emitted.size(); ++j) {
      if (j == 0 && axis.base_node >= 0) {
        info.chord_length += out.InternodeLength(emitted[j]);
      } else if (j > 0) {
        info.chord_length += out.InternodeLength(emitted[j]);
      }
    }
    CarryDroppedRadii(input, axis, poly, nodes, emitted, &out);
    RecordAttachments(input, axis, poly, nodes, emitted, &attach);
    sum.axes.push_back(info);
  }
  sum.nodes = out.size();
  *output = std::move(out);
  return Status::Ok();
}

}  // namespace plantkit
