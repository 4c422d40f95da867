// plantkit validate --fit FIT.json DATA [--cv K] [--x COL --y COL] [--json]
// plantkit validate --modelled MODEL_PLANT DIGITIZED_PLANT [--json]
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_util.h"
#include "commands.h"
#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/data_formats/csv_table.h"
#include "plantkit/fitting/cross_validation.h"
#include "plantkit/fitting/curve_fit.h"
#include "plantkit/fitting/leaf_comparison.h"
#include "plantkit/fitting/model.h"
#include "plantkit/fitting/plant_measurements.h"
#include "plantkit/fitting/validation_statistics.h"
#include "plantkit/reconstruct/read_plant.h"

namespace plantkit {
namespace cli {
namespace {

Status LoadTable(const std::string& path,
                 const std::string& what,
                 const ReadPlantOptions& read_options,
                 MeasurementTable* table) {
  const std::string ext = FileExtension(path);
  if (ext == "csv" || ext == "tsv") return ReadCsvTable(path, table);
  PlantGraph plant;
  ReadPlantSummary read_summary;
  Status st = ReadPlant(path, read_options, &plant, &read_summary);
  if (!st.ok()) return st;
  ReportUnits(read_summary);
  PlantMeasurementOptions measure;
  st = what == "leaf-inclination"
           ? MeasureLeafInclinations(plant, measure, table)
           : MeasureInternodeLengths(plant, measure, table);
  if (!st.ok()) return Status(st.code(), path + ": " + st.message());
  table->source = path;
  return Status::Ok();
}

// validate --modelled: the model's leaves against the digitized ones.
int CompareLeafByLeaf(const std::string& modelled_path,
                      const std::string& digitized_path,
                      const ReadPlantOptions& read_options,
                      bool json) {
  PlantGraph modelled, digitized;
  ReadPlantSummary summary;
  Status st = ReadPlant(digitized_path, read_options, &digitized, &summary);
  if (!st.ok()) return Fail("validate", st);
  ReportUnits(summary);
  st = ReadPlant(modelled_path, read_options, &modelled, &summary);
  if (!st.ok()) return Fail("validate", st);
  ReportUnits(summary);
  LeafComparison comparison;
  st = CompareLeaves(modelled, digitized, &comparison);
  if (!st.ok())
    return Fail("validate",
                Status(st.code(), modelled_path + " against " +
                                      digitized_path + ": " + st.message()));
  if (json) {
    std::cout << comparison.ToJson() << "\n";
  } else {
    std::cout << "Leaves of " << modelled_path << " (modelled) against "
              << digitized_path << " (digitized), matched by axis and rank:\n"
              << comparison.Report();
  }
  return kExitOk;
}

}  // namespace

int RunValidate(int argc, char** argv) {
  CLI::App app{
      "Compare a fitted law with measurements: Bias, MSD and its "
      "decompositions, RMSD, EF, d, ...; optionally cross-validate. Or "
      "compare a modelled plant with the digitized one leaf by leaf "
      "(--modelled)",
      "validate"};
  std::string fit_path, data_path, x_col, y_col, cv_group, what;
  int cv = 0;
  std::uint64_t seed = 1;
  bool json = false;
  std::string modelled_path;
  app.add_option("--fit", fit_path, "FIT.json written by 'plantkit fit'");
  app.add_option("--modelled", modelled_path,
                 "a modelled plant to compare with DATA (the digitized plant) "
                 "leaf by leaf, matched by axis and leaf rank: Bias, RMSD and "
                 "the MSD decompositions of inclination and length");
  app.add_option("DATA", data_path, "measurements: CSV table or plant file")
      ->required();
  app.add_option("--x", x_col,
                 "predictor column (default: the one in FIT.json)");
  app.add_option("--y", y_col,
                 "observed column (default: the one in FIT.json)");
  app.add_option("--cv", cv,
                 "also k-fold cross-validate the law on DATA (K >= 2)");
  app.add_option(
      "--cv-group", cv_group,
      "also leave-one-group-out cross-validate, groups from this column");
  app.add_option("--seed", seed, "seed of the k-fold assignment");
  app.add_option("--what", what,
                 "for a plant file: internode-length or leaf-inclination "
                 "(default from the law)");
  app.add_flag("--json", json, "print one JSON object to stdout");
  ReadPlantOptions read_options;
  AddUnitOptions(app, &read_options);
  int exit_code = 0;
  if (!ParseArgs(app, argc, argv, &exit_code)) return exit_code;
  if (fit_path.empty() == modelled_path.empty())
    return Fail("validate", Status::InvalidInput(
                                "give exactly one of --fit FIT.json (a law) "
                                "and --modelled PLANT (a modelled plant)"));
  if (!modelled_path.empty())
    return CompareLeafByLeaf(modelled_path, data_path, read_options, json);

  std::string text;
  Status st = ReadFileToString(fit_path, &text);
  if (!st.ok()) return Fail("validate", st);
  FitSummary fit;
  st = FitSummaryFromJson(text, fit_path, &fit);
  if (!st.ok()) return Fail("validate", st);
  std::unique_ptr<Model> model = CreateModel(fit.model);
  if (!model)
    return Fail(
        "validate",
        Status::InvalidInput(fit_path + ": unknown model '" + fit.model + "'"));
  if (!fit.converged)
    return Fail(
        "validate",
        Status::InvalidInput(
            fit_path + ": the fit did not converge; nothing to validate"));
  // Parameters in the model's order, by name.
  std::map<std::string, double> by_name;
  for (size_t k = 0; k < fit.parameters.size(); ++k)
    by_name[fit.parameter_names[k]] = fit.parameters[k];
  std::vector<double> params;
  for (const ParameterInfo& pi : model->Parameters()) {
    const auto it = by_name.find(pi.name);
    if (it == by_name.end())
      return Fail("validate",
                  Status::InvalidInput(fit_path + ": params." + pi.name +
                                       " missing for model " + fit.model));
    params.push_back(it->second);
  }
  fit.parameters = params;
  if (cv == 1 || cv < 0)
    return Fail("validate", Status::InvalidInput("--cv " + std::to_string(cv) +
                                                 ": K must be >= 2"));
  if (what.empty())
    what = fit.model == "exp-decay" ? "leaf-inclination" : "internode-length";

  MeasurementTable table;
  st = LoadTable(data_path, what, read_options, &table);
  if (!st.ok()) return Fail("validate", st);
  if (x_col.empty()) x_col = fit.x_name.empty() ? "rank" : fit.x_name;
  if (y_col.empty()) y_col = fit.y_name;
  FitData data;
  st = FitDataFromTable(table, x_col, y_col, "", &data);
  if (!st.ok()) return Fail("validate", st);

  std::vector<double> predicted(data.y.size());
  for (size_t i = 0; i < data.y.size(); ++i)
    predicted[i] = fit.Predict(*model, &data.x[i]);
  for (size_t i = 0; i < predicted.size(); ++i) {
    if (!std::isfinite(predicted[i]))
      return Fail("validate",
                  Status::InvalidInput(data_path + ":" + std::to_string(i + 2) +
                                       ": the law is not finite at " + x_col +
                                       " = " + std::to_string(data.x[i])));
  }
  ValidationStatistics stats;
  st = ComputeValidationStatistics(data.y, predicted, &stats);
  if (!st.ok())
    return Fail("validate",
                Status::InvalidInput(data_path + ": " + st.message()));

  CrossValidationSummary kfold, logo;
  if (cv >= 2) {
    CrossValidationOptions co;
    co.num_folds = cv;
    co.seed = seed;
    st = KFoldCrossValidation(*model, data, co, &kfold);
    if (!st.ok())
      return Fail("validate",
                  Status::InvalidInput(data_path + ": " + st.message()));
  }
  if (!cv_group.empty()) {
    std::vector<std::string> groups;
    st = table.TextColumn(cv_group, &groups);
    if (!st.ok()) return Fail("validate", st);
    st = LeaveOneGroupOutCrossValidation(*model, data, groups, FitOptions(),
                                         &logo);
    if (!st.ok())
      return Fail("validate",
                  Status::InvalidInput(data_path + ": " + st.message()));
  }

  if (json) {
    nlohmann::ordered_json j = nlohmann::ordered_json::parse(stats.ToJson());
    if (cv >= 2) {
      j["cross_validation"] =
          nlohmann::ordered_json::parse(kfold.statistics.ToJson());
      j["cross_validation"]["scheme"] = kfold.scheme;
      j["cross_validation"]["failed_folds"] = kfold.num_failed_folds;
    }
    if (!cv_group.empty()) {
      j["leave_one_group_out"] =
          nlohmann::ordered_json::parse(logo.statistics.ToJson());
      j["leave_one_group_out"]["groups"] = logo.num_folds;
      j["leave_one_group_out"]["failed_folds"] = logo.num_failed_folds;
    }
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "Law: " << fit.model << " from " << fit_path << " against "
              << y_col << " in " << data_path << "\n"
              << stats.Report();
    if (cv >= 2) std::cout << "\n" << kfold.Report();
    if (!cv_group.empty()) std::cout << "\n" << logo.Report();
  }
  return kExitOk;
}

}  // namespace cli
}  // namespace plantkit
