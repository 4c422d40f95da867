#include "plantkit/modeling/pipe_model_radii.h"

#include <cmath>
#include <sstream>
#include <vector>

namespace plantkit {

PipeModelOptions PipeModelOptions::FromSpecies(const Species& species) {
  PipeModelOptions options;
  for (const BranchTypeProperties& p : species.branch_types) {
    options.tip_radius[p.type] = p.tip_radius;
  }
  return options;
}

double PipeModelOptions::TipRadius(BranchType type) const {
  const auto it = tip_radius.find(type);
  return it != tip_radius.end() ? it->second : default_tip_radius;
}

bool PipeModelOptions::IsValid(std::string* error) const {
  std::ostringstream why;
  if (!(default_tip_radius > 0.0) || !std::isfinite(default_tip_radius)) {
    why << "default_tip_radius = " << default_tip_radius
        << " (must be > 0 metres)";
  } else if (!(taper >= 0.0) || !std::isfinite(taper)) {
    why << "taper = " << taper << " (must be >= 0 metres per metre)";
  } else {
    for (const auto& [type, r] : tip_radius) {
      if (!(r > 0.0) || !std::isfinite(r)) {
        why << "tip_radius[" << ToString(type) << "] = " << r
            << " (must be > 0 metres)";
        break;
      }
    }
  }
  if (why.str().empty()) return true;
  if (error) *error = why.str();
  return false;
}

std::string PipeModelSummary::BriefReport() const {
  std::ostringstream out;
  out << "pipe model: " << num_nodes << " nodes, " << num_tips << " tips, "
      << num_assigned << " radii assigned, " << num_measured_kept
      << " measured kept, root radius " << root_radius << " m";
  return out.str();
}

Status AssignPipeModelRadii(const PlantGraph& input,
                            const PipeModelOptions& options,
                            PlantGraph* output,
                            PipeModelSummary* summary_out) {
  const std::string where = "ERROR (AssignPipeModelRadii): ";
  if (output == nullptr) return Status::InvalidInput(where + "output is null");
  std::string error;
  if (!options.IsValid(&error)) {
    return Status::InvalidInput(where + "invalid PipeModelOptions: " + error);
  }
  if (!input.IsValid(&error)) {
    return Status::InvalidInput(where + "invalid plant: " + error);
  }
  if (output != &input) *output = input;
  PlantGraph* plant = output;
  PipeModelSummary local;
  PipeModelSummary& summary = summary_out ? *summary_out : local;
  summary = PipeModelSummary();
  const int n = plant->size();
  summary.num_nodes = n;
  if (n == 0) return Status::Ok();

  // Sum of the squared radii of each node's children, filled as children are
  // visited (children have larger indices than their parent).
  std::vector<double> sum_sq(n, 0.0);
  std::vector<int> num_children(n, 0);
  std::vector<int> single_child(n, -1);
  for (int i = 1; i < n; ++i) {
    const int parent = plant->node(i).parent;
    ++num_children[parent];
    single_child[parent] = i;
  }
  for (int i = n - 1; i >= 0; --i) {
    PlantNode& node = plant->mutable_node(i);
    double r;
    if (options.keep_measured_radii && node.radius > 0.0) {
      r = node.radius;
      ++summary.num_measured_kept;
      if (num_children[i] == 0) ++summary.num_tips;
    } else {
      if (num_children[i] == 0) {
        r = options.TipRadius(node.branch_type);
        ++summary.num_tips;
      } else if (num_children[i] == 1) {
        const int c = single_child[i];
        r = std::sqrt(sum_sq[i]) + options.taper * plant->InternodeLength(c);
      } else {
        r = std::sqrt(sum_sq[i]);
      }
      node.radius = r;
      node.radius_source = ValueSource::kDerived;
      ++summary.num_assigned;
    }
    if (node.parent >= 0) sum_sq[node.parent] += r * r;
  }
  summary.root_radius = plant->node(0).radius;
  return Status::Ok();
}

}  // namespace plantkit
