#include "plantkit/reconstruct/read_plant.h"

#include <cctype>

#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/data_formats/coordinate_bounds.h"
#include "plantkit/data_formats/plant_graph_json.h"
#include "plantkit/data_formats/ply_skeleton.h"
#include "plantkit/reconstruct/plant_from_hydroshoot.h"

namespace plantkit {

bool ReadPlantOptions::IsValid(std::string* error) const {
  std::string why;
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
    status = ReadPlantGraphFromDigitizerFile(path, options.regulation, &result);
  } else if (ext == "mtg") {
    s->format = "mtg";
    status = ReadPlantGraphFromMtgFile(path, options.mtg, &result, &s->mtg);
  } else if (ext == "svg") {
    s->format = "svg_sketch";
    status = ReadSketch(path, true, options, &result, s);
  } else if (ext == "json" && EndsWith(path, ".sketch.json")) {
    s->format = "json_sketch";
    status = ReadSketch(path, false, options, &result, s);
  } else if (ext == "json") {
    s->format = "plant_graph_json";
    status = ReadPlantGraphJson(path, &result);
  } else if (ext == "ply") {
    s->format = "ply_skeleton";
    status = ReadPlySkeleton(path, &result);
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
  } else {
    return Status::InvalidInput(
        path + ": unknown plant file extension '" +
        (ext.empty() ? std::string("(none)") : "." + ext) + "' (expected " +
        ReadPlantExtensions() + ")");
  }
  // Every format: no NaN, inf or absurd coordinate (kMaxAbsCoordinate).
  if (status.ok()) status = CheckPlantCoordinates(result, path);
  if (!status.ok()) return status;
  *graph = std::move(result);
  return Status::Ok();
}

}  // namespace plantkit
