#ifndef PLANTKIT_DATA_FORMATS_SRC_SPECIES_CANOPY_JSON_H_
#define PLANTKIT_DATA_FORMATS_SRC_SPECIES_CANOPY_JSON_H_

// JSON of the species file's canopy sections ("organs", "seasons",
// "default_season"), internal to data_formats: species.cc calls these.

#include <nlohmann/json.hpp>
#include <string>

#include "plantkit/data_formats/species_canopy.h"
#include "plantkit/data_formats/status.h"

namespace plantkit {
namespace internal {

// "organs" object -> templates and rules; errors name the JSON path.
Status ParseCanopyOrgans(const nlohmann::json& organs,
                         const std::string& source,
                         CanopySpec* canopy);
// "seasons" array.
Status ParseCanopySeasons(const nlohmann::json& seasons,
                          const std::string& source,
                          CanopySpec* canopy);
// Cross references: rule templates and season rules exist, default season is
// defined, names unique.
Status CheckCanopyReferences(const CanopySpec& canopy,
                             const std::string& source);

// Writes the three members into `doc` when the canopy is not empty.
void CanopyToJson(const CanopySpec& canopy, nlohmann::json* doc);

}  // namespace internal
}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_SRC_SPECIES_CANOPY_JSON_H_
