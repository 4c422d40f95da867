#include "plantkit/fitting/leaf_comparison.h"

#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>

#include "plantkit/fitting/plant_measurements.h"

namespace plantkit {
namespace {

using Key = std::pair<int, int>;  // axis, rank

// MeasureLeaves as (axis, rank) -> value; an empty map when the plant has no
// leaf with the quantity.
Status Values(const PlantGraph& plant,
              LeafQuantity quantity,
              std::map<Key, double>* out) {
  out->clear();
  PlantMeasurementOptions options;
  options.length_unit = 1.0;
  options.length_unit_name = "m";
  MeasurementTable table;
  const Status st = MeasureLeaves(plant, options, quantity, &table);
  if (!st.ok()) return Status::Ok();  // no such leaf: counted as 0
  std::vector<double> axis, rank, value;
  Status s = table.NumericColumn("shoot", &axis);
  if (s.ok()) s = table.NumericColumn("rank", &rank);
  if (s.ok()) s = table.NumericColumn(table.columns.back(), &value);
  if (!s.ok()) return s;
  for (size_t i = 0; i < value.size(); ++i) {
    (*out)[{static_cast<int>(axis[i]), static_cast<int>(rank[i])}] = value[i];
  }
  return Status::Ok();
}

Status Compare(const PlantGraph& modelled,
               const PlantGraph& digitized,
               LeafQuantity quantity,
               LeafQuantityComparison* c) {
  std::map<Key, double> model_values, plant_values;
  Status st = Values(modelled, quantity, &model_values);
  if (!st.ok()) return st;
  st = Values(digitized, quantity, &plant_values);
  if (!st.ok()) return st;
  c->name = quantity == LeafQuantity::kInclination ? "leaf_inclination_deg"
                                                   : "leaf_length_m";
  c->digitized_leaves = static_cast<int>(plant_values.size());
  c->modelled_leaves = static_cast<int>(model_values.size());
  std::vector<double> observed, predicted;
  for (const auto& [key, value] : plant_values) {
    const auto it = model_values.find(key);
    if (it == model_values.end()) continue;
    c->pairs.push_back({key.first, key.second, value, it->second});
    observed.push_back(value);
    predicted.push_back(it->second);
  }
  if (c->pairs.size() < 2) {
    c->note = std::to_string(c->pairs.size()) +
              " leaf matched: no statistics (at least 2 needed)";
    return Status::Ok();
  }
  st = ComputeValidationStatistics(observed, predicted, &c->statistics);
  if (!st.ok()) c->note = st.message();
  return Status::Ok();
}

nlohmann::ordered_json QuantityJson(const LeafQuantityComparison& c) {
  nlohmann::ordered_json j =
      c.statistics.n > 0 ? nlohmann::ordered_json::parse(c.statistics.ToJson())
                         : nlohmann::ordered_json::object();
  j["matched"] = c.pairs.size();
  j["digitized_leaves"] = c.digitized_leaves;
  j["modelled_leaves"] = c.modelled_leaves;
  if (!c.note.empty()) j["note"] = c.note;
  return j;
}

}  // namespace

Status CompareLeaves(const PlantGraph& modelled,
                     const PlantGraph& digitized,
                     LeafComparison* comparison) {
  LeafComparison out;
  Status st = Compare(modelled, digitized, LeafQuantity::kInclination,
                      &out.inclination);
  if (st.ok())
    st = Compare(modelled, digitized, LeafQuantity::kLength, &out.length);
  if (!st.ok()) return st;
  for (const LeafQuantityComparison* c : {&out.inclination, &out.length}) {
    if (c->digitized_leaves == 0 && c->modelled_leaves == 0) continue;
    if (c->digitized_leaves == 0)
      return Status::InvalidInput("the digitized plant has no leaf with a " +
                                  c->name);
    if (c->modelled_leaves == 0)
      return Status::InvalidInput("the modelled plant has no leaf with a " +
                                  c->name);
  }
  if (out.inclination.digitized_leaves == 0 && out.length.digitized_leaves == 0)
    return Status::InvalidInput(
        "neither plant has leaves (were they digitized / modelled?)");
  if (out.inclination.pairs.empty() && out.length.pairs.empty())
    return Status::InvalidInput(
        "no leaf matched by axis and rank: are these the same plant?");
  *comparison = std::move(out);
  return Status::Ok();
}

std::string LeafComparison::Report() const {
  std::ostringstream o;
  for (const LeafQuantityComparison* c : {&inclination, &length}) {
    o << c->name << ": " << c->pairs.size() << " leaves matched by axis and "
      << "rank (" << c->digitized_leaves << " digitized, " << c->modelled_leaves
      << " modelled)\n";
    if (c->statistics.n > 0) {
      o << c->statistics.Report();
    } else if (!c->note.empty()) {
      o << "  " << c->note << "\n";
    }
  }
  return o.str();
}

std::string LeafComparison::ToJson() const {
  nlohmann::ordered_json j;
  j["inclination"] = QuantityJson(inclination);
  j["length"] = QuantityJson(length);
  return j.dump(2);
}

}  // namespace plantkit
