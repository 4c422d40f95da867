#ifndef PLANTKIT_DATA_FORMATS_ORGAN_TYPE_H_
#define PLANTKIT_DATA_FORMATS_ORGAN_TYPE_H_

#include <string>

namespace plantkit {

/// What a piece of plant geometry is, botanically: the type of an organ a
/// plant node bears (PlantGraph's Organ) and the typed tag of a scene node
/// (glTF `extras.organ`). kNone (a grouping node: plant, axis) and kBranch
/// (axis geometry) are scene tags only, never an Organ's type. kOther is a
/// user-defined organ; a scene node keeps its name in its string metadata
/// under "organ" (e.g. "tendril", "pedicel").
enum class OrganType : int {
  kNone = 0,
  kBranch = 1,  ///< woody or green axis geometry (internodes, tips)
  kLeaf = 2,
  kLeaflet = 3,  ///< a leaflet of a compound leaf
  kBud = 4,
  kFlower = 5,
  kFruit = 6,
  kInflorescence = 7,
  kOther = 8,
};

/// "none", "branch", "leaf", "leaflet", "bud", "flower", "fruit",
/// "inflorescence", "other".
const char* ToString(OrganType type);
/// Inverse of ToString; false for an unknown name.
bool FromString(const std::string& name, OrganType* type);
/// True for the types an organ borne by a plant node may have (every type
/// but kNone and kBranch).
bool IsPlantOrganType(OrganType type);

}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_ORGAN_TYPE_H_
