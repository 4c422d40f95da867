#ifndef PLANTKIT_APPS_PLANTKIT_ORGAN_CLASS_OPTION_H_
#define PLANTKIT_APPS_PLANTKIT_ORGAN_CLASS_OPTION_H_

// --organ-class CLASS=ORGAN (repeatable): MTG classes read as organs
// (PlantFromMtgOptions::organ_classes), e.g. --organ-class F=flower.
#include <map>
#include <string>
#include <vector>

#include "plantkit/data_formats/plant_graph.h"
#include "plantkit/data_formats/status.h"

namespace plantkit {
namespace cli {

inline Status ParseOrganClasses(const std::vector<std::string>& specs,
                                std::map<std::string, OrganType>* out) {
  for (const std::string& spec : specs) {
    const size_t eq = spec.find('=');
    OrganType type;
    if (eq == std::string::npos || eq == 0 ||
        !FromString(spec.substr(eq + 1), &type) || !IsPlantOrganType(type)) {
      return Status::InvalidInput(
          "--organ-class: '" + spec +
          "' (CLASS=ORGAN, ORGAN one of leaf, leaflet, bud, flower, fruit, "
          "inflorescence, other)");
    }
    (*out)[spec.substr(0, eq)] = type;
  }
  return Status::Ok();
}

constexpr char kOrganClassHelp[] =
    "MTG class read as organs, CLASS=ORGAN (leaf, leaflet, bud, flower, "
    "fruit, inflorescence, other); repeatable, e.g. --organ-class F=flower";

}  // namespace cli
}  // namespace plantkit

#endif  // PLANTKIT_APPS_PLANTKIT_ORGAN_CLASS_OPTION_H_
