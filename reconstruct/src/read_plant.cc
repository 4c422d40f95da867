#include "plantkit/reconstruct/read_plant.h"

#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/data_formats/plant_graph_json.h"
#include "plantkit/data_formats/ply_skeleton.h"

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
  return true;
}

std::string ReadPlantExtensions() { return ".txt, .mtg, .json, .ply"; }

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
  } else if (ext == "json") {
    s->format = "plant_graph_json";
    status = ReadPlantGraphJson(path, &result);
  } else if (ext == "ply") {
    s->format = "ply_skeleton";
    status = ReadPlySkeleton(path, &result);
  } else {
    return Status::InvalidInput(
        path + ": unknown plant file extension '" +
        (ext.empty() ? std::string("(none)") : "." + ext) + "' (expected " +
        ReadPlantExtensions() + ")");
  }
  if (!status.ok()) return status;
  *graph = std::move(result);
  return Status::Ok();
}

}  // namespace plantkit
