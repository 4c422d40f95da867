#include "plantkit/fitting/plant_law_fit.h"

#include <ostream>

#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/fitting/fit_report.h"
#include "plantkit/fitting/model.h"

namespace plantkit {

bool PlantLawFitOptions::IsValid(std::string* error) const {
  if (what != "internode-length" && what != "leaf-inclination") {
    if (error)
      *error = "what = '" + what + "' (internode-length or leaf-inclination)";
    return false;
  }
  if (!measure.IsValid(error)) return false;
  return fit.IsValid(error);
}

Status LawFromFit(const std::string& model_name,
                  const FitSummary& fit,
                  const std::string& x_unit,
                  const std::string& y_unit,
                  Law* law) {
  return MakeLaw(model_name, fit.parameter_names, fit.parameters, x_unit,
                 y_unit, "fitted " + model_name + " law", law);
}

Status FitPlantLaw(const PlantGraph& plant,
                   const PlantLawFitOptions& options,
                   PlantLawFitSummary* summary) {
  std::string error;
  if (!options.IsValid(&error))
    return Status::InvalidInput("plant law fit options: " + error);
  PlantLawFitSummary out;
  const bool internodes = options.what == "internode-length";
  Status st = internodes
                  ? MeasureInternodeLengths(plant, options.measure, &out.table)
                  : MeasureLeafInclinations(plant, options.measure, &out.table);
  if (!st.ok()) return st;
  const std::string model_name = internodes ? "quadratic" : "exp-decay";
  auto model = CreateModel(model_name);
  FitData data;
  // A divided digitized segment is one mean of `count` internodes: weight it
  // by its count.
  const std::string weight = out.table.ColumnIndex("count") >= 0 ? "count" : "";
  st = FitDataFromTable(out.table, "rank", out.table.columns.back(), weight,
                        &data);
  if (!st.ok()) return st;
  st = FitCurve(*model, data, options.fit, &out.fit);
  if (!st.ok()) return st;
  out.role = SpeciesRoleOfModel(model_name);
  const std::string y_unit =
      internodes ? options.measure.length_unit_name : "deg";
  if (out.fit.converged) {
    st = LawFromFit(model_name, out.fit, "rank", y_unit, &out.law);
    if (!st.ok()) return st;
    if (!options.fit_json_path.empty()) {
      const std::string json = out.fit.ToJson();
      st = WriteFileAtomically(options.fit_json_path, [&](std::ostream& o) {
        o << json << "\n";
        return Status::Ok();
      });
      if (!st.ok()) return st;
    }
    if (!options.report_path.empty()) {
      FitReportOptions ro;
      ro.pooling = PoolingOfTable(out.table, "");
      ro.title = internodes ? "Internode length by rank from the axis top"
                            : "Leaf inclination by leaf rank";
      ro.x_unit = "rank";
      ro.y_unit = y_unit;
      st = WriteFitReport(options.report_path, *model, data, out.fit, {}, ro);
      if (!st.ok()) return st;
    }
  }
  *summary = std::move(out);
  return Status::Ok();
}

}  // namespace plantkit
