#ifndef PLANTKIT_FITTING_PLANT_LAW_FIT_H_
#define PLANTKIT_FITTING_PLANT_LAW_FIT_H_

#include <string>

#include "plantkit/data_formats/measurement_table.h"
#include "plantkit/data_formats/plant_graph.h"
#include "plantkit/data_formats/species.h"
#include "plantkit/data_formats/status.h"
#include "plantkit/fitting/curve_fit.h"
#include "plantkit/fitting/plant_measurements.h"

namespace plantkit {

/// Measure a plant, fit its law, write the report: the `plantkit demo` step
/// and what `plantkit fit PLANT` does.
struct PlantLawFitOptions {
  /// "internode-length" (quadratic law, role internode_length) or
  /// "leaf-inclination" (exp-decay law, role leaf_inclination).
  std::string what = "internode-length";
  PlantMeasurementOptions measure;
  FitOptions fit;
  std::string report_path;    ///< HTML report to write; empty for none
  std::string fit_json_path;  ///< FIT.json to write; empty for none

  bool IsValid(std::string* error) const;
};

struct PlantLawFitSummary {
  MeasurementTable table;  ///< the measurements fitted
  FitSummary fit;          ///< check fit.converged
  Law law;                 ///< the fitted law in SI, ready for a species file
  std::string role;        ///< "internode_length" or "leaf_inclination"
};

/// The species-file law of a fit: `fit`'s parameters, given in `y_unit`
/// (the data's unit, e.g. "cm"), converted to SI once (MakeLaw); the file
/// keeps declaring `y_unit`. InvalidInput when the unit cannot be converted.
Status LawFromFit(const std::string& model_name,
                  const FitSummary& fit,
                  const std::string& x_unit,
                  const std::string& y_unit,
                  Law* law);

/// InvalidInput when nothing could be measured or fitted. A fit that did
/// not converge returns Ok with summary->fit.converged == false and writes
/// no file.
Status FitPlantLaw(const PlantGraph& plant,
                   const PlantLawFitOptions& options,
                   PlantLawFitSummary* summary);

}  // namespace plantkit

#endif  // PLANTKIT_FITTING_PLANT_LAW_FIT_H_
