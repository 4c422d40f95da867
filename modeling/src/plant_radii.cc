#include "plantkit/modeling/plant_radii.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <locale>
#include <sstream>

#include "plantkit/data_formats/check.h"

namespace plantkit {
namespace {

double Median(std::vector<double> v) {
  const size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + m, v.end());
  if (v.size() % 2 == 1) return v[m];
  const double hi = v[m];
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + m));
}

// A node counts as measured when the file flagged its radius source; files
// without any flag (old JSON, PLY) count every radius > 0.
std::vector<char> MeasuredNodes(const PlantGraph& plant) {
  std::vector<char> measured(plant.size(), 0);
  bool any_flag = false;
  for (const PlantNode& n : plant.nodes())
    any_flag |= n.radius_source != ValueSource::kUnknown;
  for (int i = 0; i < plant.size(); ++i) {
    const PlantNode& n = plant.node(i);
    measured[i] = n.radius > 0.0 &&
                  (any_flag ? n.radius_source == ValueSource::kMeasured : true);
  }
  return measured;
}

std::string Mm(double metres) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s << std::setprecision(3) << metres * 1000.0 << " mm";
  return s.str();
}

}  // namespace

int EstimateTipRadii(const PlantGraph& plant,
                     std::map<BranchType, double>* tip_radius) {
  PLANTKIT_CHECK(tip_radius != nullptr) << "tip_radius is null";
  tip_radius->clear();
  const int n = plant.size();
  if (n == 0) return 0;
  // Tips in the subtree of every node (children come after their parent).
  std::vector<int> tips(n, 0);
  std::vector<int> children(n, 0);
  for (int i = 1; i < n; ++i) ++children[plant.node(i).parent];
  for (int i = n - 1; i >= 0; --i) {
    if (children[i] == 0) tips[i] = 1;
    if (i > 0) tips[plant.node(i).parent] += tips[i];
  }
  const std::vector<char> measured = MeasuredNodes(plant);
  std::map<BranchType, std::vector<double>> per_type;
  std::vector<double> all;
  for (int i = 0; i < n; ++i) {
    if (!measured[i]) continue;
    const double t = plant.node(i).radius / std::sqrt(double(tips[i]));
    per_type[plant.node(i).branch_type].push_back(t);
    all.push_back(t);
  }
  if (all.empty()) return 0;
  const double plant_wide = Median(all);
  for (const PlantNode& node : plant.nodes()) {
    const auto it = per_type.find(node.branch_type);
    (*tip_radius)[node.branch_type] =
        it != per_type.end() ? Median(it->second) : plant_wide;
  }
  return static_cast<int>(all.size());
}

namespace {

int LimitLaterals(PlantGraph* plant, const std::vector<char>& measured) {
  const int n = plant->size();
  std::vector<double> factor(n, 1.0);
  int limited = 0;
  for (int i = 1; i < n; ++i) {
    PlantNode& node = plant->mutable_node(i);
    const PlantNode& parent = plant->node(node.parent);
    double f = factor[node.parent];
    if (node.edge == EdgeType::kBranch &&
        !(measured[i] && measured[node.parent])) {
      const double r = node.radius * f;
      if (r > parent.radius && parent.radius > 0.0) {
        f *= parent.radius / r;
        ++limited;
      }
    }
    factor[i] = f;
    // A measured radius keeps its value; what it bears keeps the factor.
    if (!measured[i] && f != 1.0) {
      node.radius *= f;
      node.radius_source = ValueSource::kDerived;
    }
  }
  return limited;
}

}  // namespace

int LimitLateralRadii(PlantGraph* plant) {
  PLANTKIT_CHECK(plant != nullptr) << "plant is null";
  return LimitLaterals(plant, MeasuredNodes(*plant));
}

std::string PlantRadiiSummary::BriefReport() const {
  std::ostringstream out;
  out << "radii: " << measured << " measured";
  if (!tip_radius.empty()) {
    out << "; tip radii";
    bool first = true;
    for (const auto& [type, r] : tip_radius) {
      out << (first ? " " : ", ") << ToString(type) << " " << Mm(r) << " ("
          << tip_radius_source.at(type) << ")";
      first = false;
    }
  }
  if (laterals_limited > 0) {
    out << "; " << laterals_limited << " laterals limited to their bearer";
  }
  out << "; " << pipe.num_assigned << " radii from the pipe model";
  return out.str();
}

Status AssignPlantRadii(const PlantGraph& input,
                        const PlantRadiiOptions& options,
                        PlantGraph* output,
                        PlantRadiiSummary* summary_out) {
  const std::string where = "ERROR (AssignPlantRadii): ";
  if (output == nullptr) return Status::InvalidInput(where + "output is null");
  std::string error;
  if (!options.pipe.IsValid(&error)) {
    return Status::InvalidInput(where + "invalid PipeModelOptions: " + error);
  }
  if (!input.IsValid(&error)) {
    return Status::InvalidInput(where + "invalid plant: " + error);
  }
  PlantRadiiSummary summary;
  PipeModelOptions pipe = options.pipe;
  const std::vector<char> measured = MeasuredNodes(input);
  summary.measured =
      static_cast<int>(std::count(measured.begin(), measured.end(), 1));
  std::map<BranchType, double> estimate;
  if (options.tip_radii_from_plant) EstimateTipRadii(input, &estimate);
  std::vector<BranchType> defaulted;
  for (const PlantNode& node : input.nodes()) {
    const BranchType t = node.branch_type;
    if (summary.tip_radius.count(t)) continue;
    const auto it = estimate.find(t);
    if (it != estimate.end()) {
      pipe.tip_radius[t] = it->second;
      summary.tip_radius_source[t] = "plant";
    } else {
      summary.tip_radius_source[t] = "species default";
      defaulted.push_back(t);
    }
    summary.tip_radius[t] = pipe.TipRadius(t);
  }
  // Checked before *output changes (the plant's estimates are in it now).
  if (!pipe.IsValid(&error)) {
    return Status::InvalidInput(where + "tip radii from the plant: " + error);
  }
  if (output != &input) *output = input;
  PlantGraph* plant = output;
  const Status status =
      AssignPipeModelRadii(*plant, pipe, plant, &summary.pipe);
  if (!status.ok()) return status;
  if (!pipe.keep_measured_radii) {
    // Every radius was recomputed: none is a measurement any more.
    for (int i = 0; i < plant->size(); ++i) {
      plant->mutable_node(i).radius_source = ValueSource::kDerived;
    }
  }
  if (options.limit_laterals) {
    summary.laterals_limited = LimitLaterals(
        plant, pipe.keep_measured_radii ? measured
                                        : std::vector<char>(plant->size(), 0));
  }
  if (!defaulted.empty() && summary.pipe.num_assigned > 0) {
    const std::string species =
        options.species_name.empty() ? "the species" : options.species_name;
    if (!options.plant_species.empty() &&
        options.plant_species != options.species_name) {
      summary.warnings.push_back(
          "tip radii of " + species + " (species default) used on a plant of " +
          options.plant_species + "; give --species or measured diameters");
    }
  }
  if (summary_out) *summary_out = std::move(summary);
  return Status::Ok();
}

}  // namespace plantkit
