// plantkit measure PLANT -o TABLE.csv --what
// internode-length|leaf-inclination|leaf-length|leaf-width
#include <iostream>
#include <string>

#include "cli_util.h"
#include "commands.h"
#include "organ_class_option.h"
#include "plantkit/data_formats/csv_table.h"
#include "plantkit/data_formats/output_path.h"
#include "plantkit/fitting/plant_measurements.h"
#include "plantkit/reconstruct/read_plant.h"

namespace plantkit {
namespace cli {

int RunMeasure(int argc, char** argv) {
  CLI::App app{
      "Extract a measurement table from a plant: internode length or "
      "leaf inclination by rank from the axis top",
      "measure"};
  std::string plant_path, out_path, what = "internode-length", branch_type,
                                    unit = "cm",
                                    leaf_feature = "leaf_inclination_deg";
  int order = -1;
  double leaf_factor = 1.0;
  bool include_interpolated = false;
  ReadPlantOptions read_options;
  app.add_option("PLANT", plant_path,
                 "plant file (" + ReadPlantExtensions() + ")")
      ->required();
  app.add_option("-o,--output", out_path, "TABLE.csv to write")->required();
  app.add_option("--what", what,
                 "internode-length, leaf-inclination, leaf-length or "
                 "leaf-width (leaves: by leaf rank from the shoot top)");
  app.add_option("--order", order,
                 "branch order of the axes to measure (-1: all)");
  app.add_option("--branch-type", branch_type,
                 "branch type of the axes to measure (trunk, main_branch, "
                 "lateral_branch, leaf_cluster_branch, shoot, user_<n>)");
  app.add_option("--unit", unit, "length unit of the table: m, cm or mm");
  app.add_option("--leaf-feature", leaf_feature,
                 "node feature holding the leaf inclination");
  app.add_option("--leaf-factor", leaf_factor,
                 "factor from the feature to degrees (0.1 for tenths)");
  std::vector<std::string> organ_class_specs;
  app.add_option("--organ-class", organ_class_specs, kOrganClassHelp);
  app.add_flag("--include-interpolated", include_interpolated,
               "internode-length: one row per internode, interpolated and "
               "extrapolated ones too (default: measured observations only, "
               "a divided digitized segment as one row of its mean with its "
               "internode count in the `count` column)");
  AddUnitOptions(app, &read_options);
  int exit_code = 0;
  SketchFlags sketch_flags;
  AddSketchOptions(app, &read_options, &sketch_flags);
  if (!ParseArgs(app, argc, argv, &exit_code)) return exit_code;
  Status organ_status =
      ParseOrganClasses(organ_class_specs, &read_options.mtg.organ_classes);
  if (!organ_status.ok()) return Fail("measure", organ_status);
  if (what != "internode-length" && what != "leaf-inclination" &&
      what != "leaf-length" && what != "leaf-width")
    return Fail("measure",
                Status::InvalidInput("--what: '" + what +
                                     "' (internode-length, leaf-inclination, "
                                     "leaf-length or leaf-width)"));
  PlantMeasurementOptions options;
  options.branch_order = order;
  options.branch_type = branch_type;
  options.leaf_inclination_feature = leaf_feature;
  options.leaf_inclination_factor = leaf_factor;
  std::string error;
  if (!options.IsValid(&error))
    return Fail("measure",
                Status::InvalidInput("--leaf-factor / --order: " + error));
  if (unit == "m") {
    options.length_unit = 1.0;
  } else if (unit == "cm") {
    options.length_unit = 0.01;
  } else if (unit == "mm") {
    options.length_unit = 0.001;
  } else {
    return Fail("measure",
                Status::InvalidInput("--unit: '" + unit + "' (m, cm or mm)"));
  }
  options.length_unit_name = unit;
  // Refuse a bad -o (device, the plant itself, not .csv) before any work.
  Status st = CheckOutputPath(out_path, {{"csv"}, {plant_path}});
  if (!st.ok()) return Fail("measure", st);
  PlantGraph plant;
  {
    const Status sketch_status = FinishSketchOptions(sketch_flags, &read_options);
    if (!sketch_status.ok()) return Fail("measure", sketch_status);
  }
  options.include_interpolated = include_interpolated;
  ReadPlantSummary read_summary;
  st = ReadPlant(plant_path, read_options, &plant, &read_summary);
  if (!st.ok()) return Fail("measure", st);
  MeasurementTable table;
  InternodeMeasurementSummary summary;
  // Leaf organs when the plant has them; the older node feature otherwise.
  bool has_leaves = false;
  for (OrganId id : plant.organ_ids()) {
    has_leaves |= plant.organ(id).type == OrganType::kLeaf;
  }
  if (what == "internode-length") {
    st = MeasureInternodeLengths(plant, options, &table, &summary);
  } else if (what == "leaf-inclination" && !has_leaves) {
    st = MeasureLeafInclinations(plant, options, &table);
  } else {
    st = MeasureLeaves(plant, options,
                       what == "leaf-inclination" ? LeafQuantity::kInclination
                       : what == "leaf-length"    ? LeafQuantity::kLength
                                                  : LeafQuantity::kWidth,
                       &table);
  }
  if (!st.ok())
    return Fail("measure", Status(st.code(), plant_path + ": " + st.message()));
  // Every output records the unit the plant was read in.
  table.columns.insert(table.columns.end() - 1, "source_units");
  for (auto& row : table.rows) {
    row.insert(row.end() - 1, read_summary.length_unit + " (" +
                                  (read_summary.assumed_units.empty()
                                       ? std::string("declared")
                                       : std::string("assumed")) +
                                  ")");
  }
  st = WriteCsvTable(out_path, table);
  // A failure is one line (the error); what was assumed and measured is
  // said only with a table written.
  if (!st.ok()) return Fail("measure", st);
  ReportUnits(read_summary);
  if (what == "internode-length") {
    std::cerr << "plantkit measure: " << plant_path << ": "
              << summary.BriefReport() << "\n";
  }
  std::cerr << "plantkit measure: " << table.num_rows() << " rows written to "
            << out_path << "\n";
  return kExitOk;
}

}  // namespace cli
}  // namespace plantkit
