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
  st = FitDataFromTable(out.table, "rank", out.table.columns.back(), "", &data);
  if (!st.ok()) return st;
  st = FitCurve(*model, data, options.fit, &out.fit);
  if (!st.ok()) return st;
  out.role = SpeciesRoleOfModel(model_name);
  const std::string y_unit =
      internodes ? options.measure.length_unit_name : "deg";
  out.law.model = model_name;
  out.law.names = out.fit.parameter_names;
  out.law.values = out.fit.parameters;
  out.law.x_unit = "rank";
  out.law.y_unit = y_unit;
  if (out.fit.converged) {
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
