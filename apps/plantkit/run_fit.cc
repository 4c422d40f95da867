// plantkit fit DATA -o FIT.json --model NAME [--x COL --y COL] [--group COL]
//   [--loss huber] [--report REPORT.html] [--species S.json]
#include <sys/stat.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli_util.h"
#include "commands.h"
#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/data_formats/csv_table.h"
#include "plantkit/data_formats/output_staging.h"
#include "plantkit/data_formats/species.h"
#include "plantkit/fitting/curve_fit.h"
#include "plantkit/fitting/fit_quality.h"
#include "plantkit/fitting/fit_report.h"
#include "plantkit/fitting/model.h"
#include "plantkit/fitting/plant_law_fit.h"
#include "plantkit/fitting/plant_measurements.h"
#include "plantkit/reconstruct/read_plant.h"

namespace plantkit {
namespace cli {
namespace {

bool IsTableFile(const std::string& path) {
  const std::string ext = FileExtension(path);
  return ext == "csv" || ext == "tsv";
}

// DATA is a CSV table or any plant file ReadPlant understands; a plant is
// measured first (internode lengths or leaf inclinations by rank).
Status LoadTable(const std::string& path,
                 const std::string& what,
                 const PlantMeasurementOptions& measure,
                 const ReadPlantOptions& read_options,
                 MeasurementTable* table) {
  if (IsTableFile(path)) return ReadCsvTable(path, table);
  PlantGraph plant;
  ReadPlantSummary read_summary;
  Status st = ReadPlant(path, read_options, &plant, &read_summary);
  if (!st.ok()) return st;
  ReportUnits(read_summary);
  st = what == "leaf-inclination"
           ? MeasureLeafInclinations(plant, measure, table)
           : MeasureInternodeLengths(plant, measure, table);
  if (!st.ok()) return Status(st.code(), path + ": " + st.message());
  table->source = path;
  return Status::Ok();
}

std::string UnitFromColumn(const std::string& column) {
  for (const char* u : {"cm", "mm", "m", "deg", "rad"}) {
    const std::string suffix = std::string("_") + u;
    if (column.size() > suffix.size() &&
        column.compare(column.size() - suffix.size(), suffix.size(), suffix) ==
            0)
      return u;
  }
  return "";
}

bool FileExists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

}  // namespace

int RunFit(int argc, char** argv) {
  CLI::App app{
      "Fit a law (internode length, leaf inclination, ...) to "
      "measurements, with uncertainty, statistics and a report",
      "fit"};
  std::string data_path, out_path, model_name, x_col, y_col, group_col,
      weight_col, loss_name = "none", report_path, species_path, role,
                  what = "internode-length", branch_type, y_unit;
  double loss_scale = 0.0, confidence = 0.95;
  int order = -1;
  bool json = false;
  app.add_option("DATA", data_path,
                 "measurements: a CSV table (header row) or a plant file (" +
                     ReadPlantExtensions() + ")")
      ->required();
  app.add_option("-o,--output", out_path, "FIT.json to write")->required();
  std::string names;
  for (const std::string& n : ModelNames())
    names += (names.empty() ? "" : ", ") + n;
  app.add_option("--model", model_name, "law to fit: " + names)->required();
  app.add_option("--x", x_col, "predictor column (default: rank)");
  app.add_option(
      "--y", y_col,
      "response column (default for a plant: the measured quantity)");
  app.add_option(
      "--group", group_col,
      "column naming the cultivar / plant / shoot: one fit per group "
      "plus the pooled fit");
  app.add_option("--weight", weight_col, "column of weights 1/sigma^2");
  app.add_option("--loss", loss_name, "none, huber, cauchy or soft-l1");
  app.add_option("--loss-scale", loss_scale,
                 "residual size where the robust loss starts (y units; default "
                 "from the data)");
  app.add_option("--confidence", confidence,
                 "confidence level of the intervals");
  app.add_option("--report", report_path, "write a self-contained HTML report");
  app.add_option("--species", species_path,
                 "write the fitted law into this species file (created from "
                 "the seed's apple defaults when absent)");
  app.add_option("--role", role,
                 "species law to set (default: internode_length for quadratic, "
                 "leaf_inclination for exp-decay)");
  app.add_option("--what", what,
                 "for a plant file: internode-length or leaf-inclination");
  app.add_option("--order", order,
                 "for a plant file: branch order to measure (-1 all)");
  app.add_option("--branch-type", branch_type,
                 "for a plant file: branch type to measure");
  app.add_option("--y-unit", y_unit,
                 "unit of y for the report and species file");
  app.add_flag("--json", json, "print the FIT.json object to stdout");
  ReadPlantOptions read_options;
  AddUnitOptions(app, &read_options);
  int exit_code = 0;
  if (!ParseArgs(app, argc, argv, &exit_code)) return exit_code;

  std::unique_ptr<Model> model = CreateModel(model_name);
  if (!model)
    return Fail("fit",
                Status::InvalidInput("--model: unknown model '" + model_name +
                                     "' (known: " + names + ")"));
  FitOptions options;
  if (!FromString(loss_name, &options.loss))
    return Fail("fit",
                Status::InvalidInput("--loss: unknown loss '" + loss_name +
                                     "' (none, huber, cauchy, soft-l1)"));
  if (!(loss_scale >= 0.0 && std::isfinite(loss_scale)))
    return Fail("fit", Status::InvalidInput(
                           "--loss-scale: " + std::to_string(loss_scale) +
                           " (must be a finite residual size >= 0; 0 picks "
                           "it from the data)"));
  options.loss_scale = loss_scale;
  options.confidence_level = confidence;
  std::string error;
  if (!options.IsValid(&error)) return Fail("fit", Status::InvalidInput(error));
  if (what != "internode-length" && what != "leaf-inclination")
    return Fail("fit", Status::InvalidInput(
                           "--what: '" + what +
                           "' (internode-length or leaf-inclination)"));
  if (role.empty()) role = SpeciesRoleOfModel(model_name);
  if (!species_path.empty() && role.empty())
    return Fail("fit", Status::InvalidInput(
                           "--species: model '" + model_name +
                           "' fills no species law by default; give --role"));

  // All outputs or none: staged beside their final places, checked now
  // (policy, extension, not the data file) before any work.
  OutputStaging staging;
  std::string staged_out, staged_report, staged_species;
  Status st = staging.Stage(out_path, &staged_out, {{"json"}, {data_path}});
  if (st.ok() && !report_path.empty())
    st = staging.Stage(report_path, &staged_report,
                       {{"html", "htm"}, {data_path}});
  if (st.ok() && !species_path.empty())
    st = staging.Stage(species_path, &staged_species, {{"json"}, {data_path}});
  if (!st.ok()) return Fail("fit", st);

  PlantMeasurementOptions measure;
  measure.branch_order = order;
  measure.branch_type = branch_type;
  MeasurementTable table;
  st = LoadTable(data_path, what, measure, read_options, &table);
  if (!st.ok()) return Fail("fit", st);
  if (!IsTableFile(data_path)) {
    if (x_col.empty()) x_col = "rank";
    if (y_col.empty()) y_col = table.columns.back();
    // A divided digitized segment is the mean of `count` internodes.
    if (weight_col.empty() && table.ColumnIndex("count") >= 0) {
      weight_col = "count";
    }
  }
  // A two-column table needs no flags: x is "rank" or the first column.
  if (table.columns.size() == 2) {
    if (x_col.empty())
      x_col =
          table.ColumnIndex("rank") == 1 ? table.columns[1] : table.columns[0];
    if (y_col.empty())
      y_col = table.columns[0] == x_col ? table.columns[1] : table.columns[0];
  }
  if (x_col.empty() && table.ColumnIndex("rank") >= 0) x_col = "rank";
  if (x_col.empty() || y_col.empty()) {
    std::string cols;
    for (const auto& c : table.columns) cols += (cols.empty() ? "" : ", ") + c;
    return Fail("fit",
                Status::InvalidInput(
                    data_path + ": give --x and --y (columns: " + cols + ")"));
  }
  FitData data;
  st = FitDataFromTable(table, x_col, y_col, weight_col, &data);
  if (!st.ok()) return Fail("fit", st);

  GroupedFit fit;
  if (!group_col.empty()) {
    std::vector<std::string> groups;
    st = table.TextColumn(group_col, &groups);
    if (!st.ok()) return Fail("fit", st);
    st = FitGroups(*model, data, groups, options, &fit);
  } else {
    st = FitCurve(*model, data, options, &fit.pooled);
  }
  if (!st.ok())
    return Fail("fit", Status::InvalidInput(data_path + ": " + st.message()));
  if (!fit.pooled.converged) {
    std::cerr << "plantkit fit: " << data_path << ": the " << model_name
              << " fit did not converge (" << fit.pooled.termination
              << "): " << fit.pooled.message << "; nothing written\n";
    return kExitFailure;
  }

  const std::string json_text =
      group_col.empty() ? fit.pooled.ToJson() : GroupedFitToJson(fit);
  if (y_unit.empty()) y_unit = UnitFromColumn(y_col);

  // Everything is computed before the first file is written.
  Species species;
  if (!species_path.empty()) {
    if (FileExists(species_path)) {
      st = ReadSpecies(species_path, &species);
      if (!st.ok()) return Fail("fit", st);
      ForgetInputFile(species_path);  // updated in place on purpose
    } else {
      species = DefaultAppleSpecies();
      std::cerr << "plantkit fit: " << species_path
                << " does not exist; starting from the seed's apple species\n";
    }
    Law law;
    st = LawFromFit(model_name, fit.pooled, x_col == "rank" ? "rank" : x_col,
                    y_unit, &law);
    if (!st.ok()) return Fail("fit", st);
    species.laws[role] = law;
  }
  st = WriteFileAtomically(staged_out, [&](std::ostream& out) {
    out << json_text << "\n";
    return Status::Ok();
  });
  if (!st.ok()) return Fail("fit", st);
  if (!report_path.empty()) {
    FitReportOptions ro;
    ro.title = "Fitted " + model_name + " law: " + y_col + " by " + x_col;
    ro.data_source = data_path;
    ro.x_unit = x_col == "rank" ? "rank" : "";
    ro.y_unit = y_unit;
    ro.pooling = PoolingOfTable(table, group_col);
    // An apple species: the seed's law beside the fitted one.
    if (!species_path.empty() && IsAppleSpeciesName(species.name) &&
        x_col == "rank") {
      SeedAppleLaw(role, model_name, y_unit, &ro.reference_parameters,
                   &ro.reference_label);
    }
    st =
        WriteFitReport(staged_report, *model, data, fit.pooled, fit.groups, ro);
    if (!st.ok()) return Fail("fit", st);
  }
  if (!species_path.empty()) {
    st = WriteSpecies(staged_species, species);
    if (!st.ok()) return Fail("fit", st);
  }
  {
    // The same poor-fit warning as the report, on the terminal.
    std::vector<double> xs, pred;
    const int d = model->NumInputs();
    const int n = static_cast<int>(data.y.size());
    for (int i = 0; i < n; ++i) {
      xs.push_back(data.x[static_cast<size_t>(i) * d]);
      pred.push_back(fit.pooled.Predict(
          *model, data.x.data() + static_cast<size_t>(i) * d));
    }
    const FitPooling pooling = PoolingOfTable(table, group_col);
    const FitQuality quality =
        AssessFitQuality(xs, data.y, pred, fit.pooled.r2, &pooling);
    for (const std::string& w : quality.warnings) {
      std::cerr << "plantkit fit: warning: " << w << "\n";
    }
  }
  st = staging.Commit();
  if (!st.ok()) return Fail("fit", st);
  if (json) {
    std::cout << json_text << "\n";
  } else {
    std::cout << fit.pooled.FullReport();
    for (const FitSummary& g : fit.groups) std::cout << g.BriefReport() << "\n";
  }
  std::cerr << "plantkit fit: wrote " << out_path
            << (report_path.empty() ? "" : ", " + report_path)
            << (species_path.empty() ? "" : ", " + species_path) << "\n";
  return kExitOk;
}

}  // namespace cli
}  // namespace plantkit
