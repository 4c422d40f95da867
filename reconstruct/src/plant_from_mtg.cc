#include "plantkit/reconstruct/plant_from_mtg.h"

namespace plantkit {

Status PlantGraphFromMtg(const MtgDocument& document,
                         const PlantFromMtgOptions&,
                         PlantGraph*,
                         PlantFromMtgSummary*) {
  return Status::Internal(document.source_name +
                          ": MTG reconstruction not implemented yet");
}

Status ReadPlantGraphFromMtgFile(const std::string& path,
                                 const PlantFromMtgOptions&,
                                 PlantGraph*,
                                 PlantFromMtgSummary*) {
  return Status::Internal(path + ": MTG reconstruction not implemented yet");
}

}  // namespace plantkit
