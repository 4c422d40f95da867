#include "plantkit/reconstruct/read_plant.h"

#include <cctype>

#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/data_formats/coordinate_bounds.h"
#include "plantkit/data_formats/digitizer_text.h"
#include "plantkit/data_formats/plant_graph_json.h"
#include "plantkit/data_formats/ply_skeleton.h"
#include "plantkit/reconstruct/plant_from_hydroshoot.h"

namespace plantkit {

const char kSourceUnitsFeature[] = "source_units";
const char kSourceUnitsFromFeature[] = "source_units_from";

namespace {

bool IsUnitName(const std::string& unit, bool diameter) {
  return unit == "auto" || unit == "mm" || unit == "cm" || unit == "m" ||
         unit == "in" || (diameter && unit == "0.1mm");
}

// Digitizer text: the file's `# units:` wins, else the option, else metres
// (the format's documented default), assumed.
Status ReadDigitizer(const std::string& path,
                     const ReadPlantOptions& options,
                     PlantGraph* graph,
                     ReadPlantSummary* s) {
  DigitizerRecording recording;
  Status status = ReadDigitizerText(path, &recording);
  if (!status.ok()) return status;
  if (recording.unit_declared) {
    s->length_unit = ToString(recording.declared_unit);
    s->length_unit_source = "declared: '# units: " + s->length_unit + "'";
    if (options.length_unit != "auto" &&
        options.length_unit != s->length_unit) {
      s->option_overridden = path + ": --units " + options.length_unit +
                             " ignored: the file declares " + s->length_unit;
    }
  } else if (options.length_unit != "auto") {
    LengthUnit unit;
    FromString(options.length_unit, &unit);
    // Points were read as metres (the format's default); rescale them.
    const double f = MetresPerUnit(unit);
    for (DigitizerPoint& p : recording.points) p.position *= f;
    s->length_unit = options.length_unit;
    s->length_unit_source = "option";
  } else {
    s->length_unit = "m";
    s->length_unit_source =
        "assumed: a digitizer text file without '# units:' is in metres";
    s->assumed_units = path +
                       ": no '# units:' line: assuming x y z in m (the "
                       "format's default); use --units to say otherwise";
  }
  s->units = "x y z in " + s->length_unit + " (" + s->length_unit_source + ")";
  return PlantGraphFromDigitizer(recording, options.regulation, graph);
}

}  // namespace

bool ReadPlantOptions::IsValid(std::string* error) const {
  std::string why;
  if (!IsUnitName(length_unit, false)) {
    if (error) {
      *error =
          "length_unit = '" + length_unit + "' (must be auto, mm, cm, m or in)";
    }
    return false;
  }
  if (!IsUnitName(diameter_unit, true)) {
    if (error) {
      *error = "diameter_unit = '" + diameter_unit +
               "' (must be auto, 0.1mm, mm, cm, m or in)";
    }
    return false;
  }
  if (!regulation.IsValid(&why)) {
    if (error) *error = "regulation." + why;
    return false;
  }
  if (!mtg.IsValid(&why)) {
    if (error) *error = "mtg." + why;
    return false;
  }
  if (!sketch.IsValid(&why)) {
    if (error) *error = "sketch." + why;
    return false;
  }
  if (!sketch_skeleton.IsValid(&why)) {
    if (error) *error = "sketch_skeleton." + why;
    return false;
  }
  if (!lift.IsValid(&why)) {
    if (error) *error = "lift." + why;
    return false;
  }
  return true;
}

std::string ReadPlantExtensions() {
  return ".txt, .mtg, .json, .ply, .svg, .sketch.json, .csv (HydroShoot)";
}

namespace {

bool EndsWith(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  for (size_t i = 0; i < suffix.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(s[s.size() - suffix.size() + i])) != suffix[i])
      return false;
  }
  return true;
}

Status ReadSketch(const std::string& path, bool svg, const ReadPlantOptions& options,
                  PlantGraph* graph, ReadPlantSummary* s) {
  std::vector<SketchStroke> strokes;
  Status status = svg ? ReadSvgSketch(path, options.sketch, &strokes, &s->sketch)
                      : ReadJsonSketch(path, options.sketch, &strokes, &s->sketch);
  if (!status.ok()) return status;
  status = SkeletonFromStrokes(strokes, path, options.sketch_skeleton, graph, &s->sketch_skeleton);
  if (!status.ok()) return status;
  if (options.lift_sketch) return LiftSketchSkeleton(options.lift, graph, &s->lift);
  return Status::Ok();
}

}  // namespace

Status ReadPlant(const std::string& path,
                 const ReadPlantOptions& options,
                 PlantGraph* graph,
                 ReadPlantSummary* summary) {
  ReadPlantSummary local;
  ReadPlantSummary* s = summary ? summary : &local;
  *s = ReadPlantSummary();
  std::string error;
  if (!options.IsValid(&error)) {
    return Status::InvalidInput("read plant options: " + error);
  }
  const std::string ext = FileExtension(path);
  PlantGraph result;
  Status status;
  if (ext == "txt") {
    s->format = "digitizer";
    status = ReadDigitizer(path, options, &result, s);
  } else if (ext == "mtg") {
    s->format = "mtg";
    PlantFromMtgOptions mtg = options.mtg;
    if (mtg.length_unit == "auto") mtg.length_unit = options.length_unit;
    if (mtg.diameter_unit == "auto") mtg.diameter_unit = options.diameter_unit;
    status = ReadPlantGraphFromMtgFile(path, mtg, &result, &s->mtg);
    if (status.ok()) {
      s->length_unit = s->mtg.length_unit;
      s->length_unit_source = s->mtg.length_unit_source;
      s->units = s->mtg.UnitsReport();
      const std::string assumed = s->mtg.AssumedUnitsLine();
      if (!assumed.empty()) s->assumed_units = path + ": " + assumed;
      if (!s->mtg.unit_option_overridden.empty()) {
        s->option_overridden = path + ": " + s->mtg.unit_option_overridden;
      }
    }
  } else if (ext == "svg" || (ext == "json" && EndsWith(path, ".sketch.json"))) {
    const bool svg = ext == "svg";
    s->format = svg ? "svg_sketch" : "json_sketch";
    status = ReadSketch(path, svg, options, &result, s);
    s->length_unit = "m";
    s->length_unit_source =
        "format: a sketch is scaled to metres by --scale or its data-scale";
    s->units = "positions in m (" + s->length_unit_source + ")";
    if (options.length_unit != "auto") {
      s->option_overridden = path + ": --units " + options.length_unit +
                             " ignored: a sketch is scaled by --scale";
    }
  } else if (ext == "json" || ext == "ply") {
    s->format = ext == "json" ? "plant_graph_json" : "ply_skeleton";
    status = ext == "json" ? ReadPlantGraphJson(path, &result)
                           : ReadPlySkeleton(path, &result);
    s->length_unit = "m";
    s->length_unit_source = "format: plantkit " + s->format + " is in metres";
    s->units = "positions and radii in m (" + s->length_unit_source + ")";
    if (options.length_unit != "auto" && options.length_unit != "m") {
      s->option_overridden = path + ": --units " + options.length_unit +
                             " ignored: the format is in metres";
    }
  } else if (ext == "csv") {
    s->format = "hydroshoot_csv";
    std::string text;
    status = ReadFileToString(path, &text);
    if (status.ok() && !LooksLikeHydroShootCsv(text)) {
      return Status::InvalidInput(
          path +
          ": a .csv plant must be a HydroShoot digitizing file (header "
          "Plant;TRONC;ELMNT;SAR;RAM;RANG;Xabs;Yabs;Zabs;DIAM)");
    }
    if (status.ok()) {
      status =
          ParseHydroShootCsv(text, path, PlantFromHydroShootOptions(), &result);
    }
    s->length_unit = "cm";
    s->length_unit_source = "format: HydroShoot CSV coordinates are in cm";
    s->units = "Xabs Yabs Zabs and DIAM in cm (" + s->length_unit_source + ")";
    if (options.length_unit != "auto" && options.length_unit != "cm") {
      s->option_overridden = path + ": --units " + options.length_unit +
                             " ignored: HydroShoot CSV is in cm";
    }
  } else {
    return Status::InvalidInput(
        path + ": unknown plant file extension '" +
        (ext.empty() ? std::string("(none)") : "." + ext) + "' (expected " +
        ReadPlantExtensions() + ")");
  }
  // Every format: no NaN, inf or absurd coordinate (kMaxAbsCoordinate).
  if (status.ok()) status = CheckPlantCoordinates(result, path);
  if (!status.ok()) return status;
  if (!result.empty()) {
    // Recorded on the root so that every output of the plant says it.
    auto& f = result.mutable_node(0).features;
    if (f.count(kSourceUnitsFeature) == 0) {
      f[kSourceUnitsFeature] = s->length_unit;
      const std::string& why = s->length_unit_source;
      f[kSourceUnitsFromFeature] = why.rfind("assumed", 0) == 0  ? "assumed"
                                   : why.rfind("option", 0) == 0 ? "option"
                                   : why.rfind("format", 0) == 0 ? "format"
                                                                 : "declared";
    }
  }
  *graph = std::move(result);
  return Status::Ok();
}

}  // namespace plantkit
