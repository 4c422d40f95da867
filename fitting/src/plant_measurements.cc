#include "plantkit/fitting/plant_measurements.h"

#include <cmath>
#include <iomanip>
#include <locale>
#include <sstream>

#include "plantkit/data_formats/branch_type.h"

namespace plantkit {
namespace {

std::string Number(double v) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s << std::setprecision(10) << v;
  return s.str();
}

bool ParseNumber(const std::string& text, double* v) {
  std::istringstream in(text);
  in.imbue(std::locale::classic());
  in >> *v;
  return in && (in >> std::ws).eof() && std::isfinite(*v);
}

// Common walk: calls `row` for every node with a parent on a selected axis.
template <typename RowFn>
Status ForSelectedNodes(const PlantGraph& plant,
                        const PlantMeasurementOptions& options,
                        RowFn row) {
  std::string error;
  if (!options.IsValid(&error))
    return Status::InvalidInput("measure options: " + error);
  if (plant.empty()) return Status::InvalidInput("plant: no nodes");
  if (!plant.IsValid(&error)) return Status::InvalidInput("plant: " + error);
  BranchType wanted = BranchType::kTrunk;
  if (!options.branch_type.empty() &&
      !FromString(options.branch_type, &wanted)) {
    return Status::InvalidInput("measure options: branch_type = '" +
                                options.branch_type + "' is not a branch type");
  }
  const std::vector<Axis> axes = plant.Axes();
  const std::vector<int> ranks = plant.RanksFromTop();
  for (size_t a = 0; a < axes.size(); ++a) {
    const Axis& axis = axes[a];
    if (options.branch_order >= 0 && axis.order != options.branch_order)
      continue;
    if (!options.branch_type.empty() && axis.branch_type != wanted) continue;
    for (int node : axis.nodes) {
      if (plant.node(node).parent < 0) continue;  // the root ends no internode
      row(static_cast<int>(a), axis, node, ranks[node]);
    }
  }
  return Status::Ok();
}

std::vector<std::string> BaseCells(
    const PlantGraph& plant, int a, const Axis& axis, int node, int rank) {
  return {std::to_string(a),          std::to_string(axis.order),
          ToString(axis.branch_type), std::to_string(node),
          plant.node(node).label,     std::to_string(rank)};
}

std::string Selection(const PlantMeasurementOptions& o) {
  std::string s;
  if (o.branch_order >= 0) s += " of order " + std::to_string(o.branch_order);
  if (!o.branch_type.empty()) s += " of type " + o.branch_type;
  return s;
}

}  // namespace

bool PlantMeasurementOptions::IsValid(std::string* error) const {
  if (branch_order < -1) {
    if (error)
      *error =
          "branch_order = " + std::to_string(branch_order) + " must be >= -1";
    return false;
  }
  if (!(length_unit > 0.0) || !std::isfinite(length_unit)) {
    if (error) *error = "length_unit = " + Number(length_unit) + " must be > 0";
    return false;
  }
  // From tenths of a degree (0.1) to radians (57.3): anything outside
  // (0, 1000] is a mistake, not a unit.
  if (!(leaf_inclination_factor > 0.0 && leaf_inclination_factor <= 1000.0)) {
    if (error)
      *error = "leaf_inclination_factor = " + Number(leaf_inclination_factor) +
               " must be in (0, 1000]";
    return false;
  }
  return true;
}

std::string InternodeMeasurementSummary::BriefReport() const {
  std::ostringstream out;
  out << rows << " observations from " << internodes << " internodes on "
      << axes << " axes (orders";
  for (size_t i = 0; i < orders.size(); ++i)
    out << (i ? "," : " ") << orders[i];
  out << "): " << measured << " end at a measured point";
  if (interpolated > 0) {
    out << ", " << interpolated << " interpolated";
    if (divided_segments > 0) {
      out << " (" << divided_segments << " divided segments)";
    }
  }
  if (extrapolated > 0) out << ", " << extrapolated << " extrapolated/derived";
  if (zero_length > 0) out << ", " << zero_length << " of zero length";
  return out.str();
}

Status MeasureInternodeLengths(const PlantGraph& plant,
                               const PlantMeasurementOptions& options,
                               MeasurementTable* table,
                               InternodeMeasurementSummary* summary) {
  MeasurementTable out;
  out.columns = {"axis",
                 "order",
                 "branch_type",
                 "node",
                 "label",
                 "rank",
                 "count",
                 "position_source",
                 "internode_length_" + options.length_unit_name};
  InternodeMeasurementSummary sum;
  std::vector<char> order_seen;
  int last_axis = -1;
  // The current run of interpolated internodes on the axis being walked.
  int run_axis = -1, run_count = 0;
  double run_length = 0.0, run_rank = 0.0;
  auto add_row = [&](int a, const Axis& axis, int node, double rank,
                     double length, int count, PositionSource source) {
    std::vector<std::string> cells = BaseCells(plant, a, axis, node, 0);
    cells[5] = Number(rank);
    cells.push_back(std::to_string(count));
    cells.push_back(ToString(source));
    cells.push_back(Number(length / options.length_unit));
    out.rows.push_back(std::move(cells));
    if (a != last_axis) {
      ++sum.axes;
      last_axis = a;
    }
    if (axis.order >= static_cast<int>(order_seen.size())) {
      order_seen.resize(axis.order + 1, 0);
    }
    order_seen[axis.order] = 1;
  };
  Status st = ForSelectedNodes(
      plant, options, [&](int a, const Axis& axis, int node, int rank) {
        const PlantNode& n = plant.node(node);
        const double length = plant.InternodeLength(node);
        ++sum.internodes;
        if (a != run_axis) {  // a run never spans two axes
          run_axis = a;
          run_count = 0;
          run_length = run_rank = 0.0;
        }
        if (n.position_source == PositionSource::kInterpolated) {
          ++sum.interpolated;
        } else if (n.position_source == PositionSource::kMeasured) {
          ++sum.measured;
        } else {
          ++sum.extrapolated;
        }
        if (options.include_interpolated) {
          if (length > 0.0) {
            add_row(a, axis, node, rank, length, 1, n.position_source);
          } else {
            ++sum.zero_length;
          }
          return;
        }
        if (n.position_source == PositionSource::kInterpolated) {
          ++run_count;
          run_length += length;
          run_rank += rank;
          return;
        }
        if (n.position_source == PositionSource::kMeasured) {
          const int count = run_count + 1;
          const double total = run_length + length;
          if (count > 1) ++sum.divided_segments;
          if (total > 0.0) {
            add_row(a, axis, node, (run_rank + rank) / count, total / count,
                    count, PositionSource::kMeasured);
          } else {
            sum.zero_length += count;
          }
        }
        // Extrapolated or derived: not an observation; a run before it was
        // not closed by a measured point either.
        run_count = 0;
        run_length = run_rank = 0.0;
      });
  if (!st.ok()) return st;
  for (size_t o = 0; o < order_seen.size(); ++o) {
    if (order_seen[o]) sum.orders.push_back(static_cast<int>(o));
  }
  sum.rows = out.num_rows();
  if (summary) *summary = sum;
  if (out.rows.empty()) {
    return Status::InvalidInput(
        "plant: no measured internode on an axis" + Selection(options) +
        (options.include_interpolated || sum.internodes == 0
             ? std::string()
             : " (" + std::to_string(sum.internodes) +
                   " internodes, none ending at a measured point of nonzero "
                   "length; --include-interpolated keeps the others)"));
  }
  *table = std::move(out);
  return Status::Ok();
}

Status MeasureLeafInclinations(const PlantGraph& plant,
                               const PlantMeasurementOptions& options,
                               MeasurementTable* table) {
  MeasurementTable out;
  out.columns = {"axis",  "order", "branch_type",         "node",
                 "label", "rank",  "leaf_inclination_deg"};
  std::string bad;
  Status st = ForSelectedNodes(
      plant, options, [&](int a, const Axis& axis, int node, int rank) {
        const auto& f = plant.node(node).features;
        const auto it = f.find(options.leaf_inclination_feature);
        if (it == f.end() || it->second.empty()) return;
        double v = 0.0;
        if (!ParseNumber(it->second, &v)) {
          if (bad.empty())
            bad = "node " + std::to_string(node) + " (" +
                  plant.node(node).label + "): feature " +
                  options.leaf_inclination_feature + " = '" + it->second +
                  "' is not a number";
          return;
        }
        std::vector<std::string> cells = BaseCells(plant, a, axis, node, rank);
        cells.push_back(Number(v * options.leaf_inclination_factor));
        out.rows.push_back(std::move(cells));
      });
  if (!st.ok()) return st;
  if (!bad.empty()) return Status::InvalidInput("plant: " + bad);
  if (out.rows.empty())
    return Status::InvalidInput(
        "plant: no node carries the leaf feature '" +
        options.leaf_inclination_feature + "'" +
        (Selection(options).empty() ? "" : " on an axis" + Selection(options)) +
        " (were the leaves digitized?)");
  *table = std::move(out);
  return Status::Ok();
}

Status MeasureLeaves(const PlantGraph& plant,
                     const PlantMeasurementOptions& options,
                     LeafQuantity quantity,
                     MeasurementTable* table) {
  MeasurementTable out;
  const std::string value_column =
      quantity == LeafQuantity::kInclination ? "leaf_inclination_deg"
      : quantity == LeafQuantity::kLength
          ? "leaf_length_" + options.length_unit_name
          : "leaf_width_" + options.length_unit_name;
  out.columns = {"shoot", "order", "branch_type", "node",
                 "leaf",  "label", "rank",        value_column};
  // Leaves of each axis in node order, base to tip.
  std::vector<std::vector<std::pair<int, OrganId>>> leaves_of_axis;
  std::vector<const Axis*> axis_of_index;
  const std::vector<Axis> axes = plant.Axes();
  Status st = ForSelectedNodes(
      plant, options, [&](int, const Axis&, int, int) {});  // validates
  if (!st.ok()) return st;
  BranchType wanted = BranchType::kTrunk;
  if (!options.branch_type.empty()) FromString(options.branch_type, &wanted);
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  for (size_t a = 0; a < axes.size(); ++a) {
    const Axis& axis = axes[a];
    if (options.branch_order >= 0 && axis.order != options.branch_order)
      continue;
    if (!options.branch_type.empty() && axis.branch_type != wanted) continue;
    std::vector<std::pair<int, OrganId>> leaves;
    for (int node : axis.nodes) {
      for (int o : plant.organs_of(plant.id_of(node))) {
        if (plant.organ(OrganId(o)).type == OrganType::kLeaf)
          leaves.emplace_back(node, OrganId(o));
      }
    }
    const int count = static_cast<int>(leaves.size());
    for (int k = 0; k < count; ++k) {
      const auto [node, id] = leaves[k];
      const Organ& leaf = plant.organ(id);
      double value = 0.0;
      bool known = false;
      if (quantity == LeafQuantity::kInclination) {
        if (leaf.inclination) {
          value = *leaf.inclination * kDeg;
          known = true;
        } else if (leaf.tip && (*leaf.tip - leaf.position).norm() > 0.0) {
          const Eigen::Vector3d d = (*leaf.tip - leaf.position).normalized();
          value = std::asin(std::max(-1.0, std::min(1.0, d.z()))) * kDeg;
          known = true;
        }
      } else {
        const double v =
            quantity == LeafQuantity::kLength ? leaf.length : leaf.width;
        known = v > 0.0;
        value = v / options.length_unit;
      }
      if (!known) continue;
      out.rows.push_back({std::to_string(a), std::to_string(axis.order),
                          ToString(axis.branch_type), std::to_string(node),
                          std::to_string(id.value), leaf.label,
                          std::to_string(count - k), Number(value)});
    }
  }
  if (out.rows.empty()) {
    return Status::InvalidInput("plant: no leaf with a " + value_column +
                                (Selection(options).empty()
                                     ? std::string()
                                     : " on an axis" + Selection(options)) +
                                " (were the leaves digitized?)");
  }
  *table = std::move(out);
  return Status::Ok();
}

}  // namespace plantkit
