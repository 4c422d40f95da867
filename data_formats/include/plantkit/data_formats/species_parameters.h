#ifndef PLANTKIT_DATA_FORMATS_SPECIES_PARAMETERS_H_
#define PLANTKIT_DATA_FORMATS_SPECIES_PARAMETERS_H_

/// \file
/// Former name of the species file API, kept so code written against it
/// still compiles while the wave lands; new code includes species.h. To be
/// removed once no file includes it.

#include "plantkit/data_formats/species.h"

namespace plantkit {

using SpeciesParameters = Species;
using LawParameters = Law;

inline Status ReadSpeciesParameters(const std::string& path, Species* species) {
  return ReadSpecies(path, species);
}
inline Status ParseSpeciesParameters(const std::string& json_text,
                                     const std::string& source_name,
                                     Species* species) {
  return ParseSpecies(json_text, source_name, species);
}
inline std::string SpeciesParametersToJson(const Species& species) {
  return SpeciesToJson(species);
}
inline Status WriteSpeciesParameters(const std::string& path,
                                     const Species& species) {
  return WriteSpecies(path, species);
}

}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_SPECIES_PARAMETERS_H_
