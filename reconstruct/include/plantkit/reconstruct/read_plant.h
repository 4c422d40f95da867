#ifndef PLANTKIT_RECONSTRUCT_READ_PLANT_H_
#define PLANTKIT_RECONSTRUCT_READ_PLANT_H_

/// \file
/// One entry point for every plant file: the format follows the extension
/// (case-insensitive):
///   .txt   digitizer text, through the measurement regulation
///          (plantkit/reconstruct/measurement_regulation.h)
///   .mtg   MTG coding file (plantkit/reconstruct/plant_from_mtg.h)
///   .json  PlantGraph JSON (plantkit/data_formats/plant_graph_json.h)
///   .ply   PLY skeleton (plantkit/data_formats/ply_skeleton.h)
///   .svg   2D sketch strokes, joined and lifted to 3D
///          (plantkit/reconstruct/sketch_skeleton.h); also `*.sketch.json`
///          for JSON polylines
///   .csv   HydroShoot digitizing CSV with leaves
///          (plantkit/reconstruct/plant_from_hydroshoot.h)
/// Any other extension: kInvalidInput naming the file.

#include <string>

#include "plantkit/data_formats/plant_graph.h"
#include "plantkit/data_formats/status.h"
#include "plantkit/reconstruct/measurement_regulation.h"
#include "plantkit/reconstruct/plant_from_mtg.h"
#include "plantkit/reconstruct/sketch_skeleton.h"
#include "plantkit/reconstruct/sketch_strokes.h"

namespace plantkit {

struct ReadPlantOptions {
  MeasurementRegulationOptions regulation;  ///< for .txt
  PlantFromMtgOptions mtg;                  ///< for .mtg
  SketchReadOptions sketch;                 ///< for .svg / .sketch.json
  SketchSkeletonOptions sketch_skeleton;    ///< for .svg / .sketch.json
  LiftOptions lift;                         ///< for .svg / .sketch.json
  bool lift_sketch = true;  ///< false keeps the flat x-z skeleton
  /// Unit of the coordinates when the file declares none (the CLI's
  /// --units): "mm", "cm", "m", "in", or "auto" (default: the format's
  /// assumption, mm for MTG, m for digitizer text). A file's declaration
  /// (digitizer `# units:`, an MTG units comment) always wins. For .mtg it
  /// is used when mtg.length_unit is "auto". PlantGraph JSON and PLY
  /// skeletons are metres by definition.
  std::string length_unit = "auto";
  /// Unit of MTG diameters when neither the file nor its .drf says (the
  /// CLI's --diameter-units): "0.1mm", "mm", "cm", "m", "in" or "auto".
  std::string diameter_unit = "auto";

  /// False with the bad field ("regulation.insertion_tolerance = -1 ...").
  bool IsValid(std::string* error) const;
};

/// What ReadPlant did.
struct ReadPlantSummary {
  /// "digitizer", "mtg", "plant_graph_json", "ply_skeleton", "svg_sketch",
  /// "json_sketch", "hydroshoot_csv".
  std::string format;
  PlantFromMtgSummary mtg;  ///< filled for .mtg
  SketchReadSummary sketch;              ///< filled for sketches
  SketchSkeletonSummary sketch_skeleton;  ///< filled for sketches
  LiftSummary lift;                      ///< filled for lifted sketches
  /// Unit of the file's coordinates ("mm", "cm", "m", "in") and why
  /// ("declared: # units: line 2", "option", "assumed: ...", "format").
  std::string length_unit;
  std::string length_unit_source;
  /// "XX YY ZZ in cm (comment line 2), TopDia in mm (walnut.drf line 3:
  /// DiameterUnit = 10)": every unit used and why, for logs and outputs.
  std::string units;
  /// One line naming the unit(s) assumed and why when nothing declared
  /// them, prefixed with the file ("tree.mtg: no unit declared ...");
  /// empty when every unit was declared by the file or an option.
  std::string assumed_units;
  /// A unit option the file's declaration overrode (one line), or empty.
  std::string option_overridden;
};

/// Root-node features ReadPlant sets so every output of the plant records
/// what it was read in: "source_units" (e.g. "cm") and "source_units_from"
/// ("declared", "option", "assumed" or "format").
extern const char kSourceUnitsFeature[];
extern const char kSourceUnitsFromFeature[];

/// The file extensions ReadPlant understands, e.g. for a --help text:
/// ".txt, .mtg, .json, .ply".
std::string ReadPlantExtensions();

/// Reads any plant file into *graph (replaced). Errors name the file and,
/// when the format has them, the line.
Status ReadPlant(const std::string& path,
                 const ReadPlantOptions& options,
                 PlantGraph* graph,
                 ReadPlantSummary* summary = nullptr);

}  // namespace plantkit

#endif  // PLANTKIT_RECONSTRUCT_READ_PLANT_H_
