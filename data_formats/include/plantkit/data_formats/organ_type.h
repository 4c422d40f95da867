#ifndef PLANTKIT_DATA_FORMATS_ORGAN_TYPE_H_
#define PLANTKIT_DATA_FORMATS_ORGAN_TYPE_H_

#include <string>

namespace plantkit {

/// What a piece of plant geometry is, botanically. Scene nodes carry it as a
/// typed tag (glTF `extras.organ`); kNone is a grouping node (plant, axis).
/// kOther is a user-defined organ whose name the node keeps in its string
/// metadata under "organ" (e.g. "tendril").
enum class OrganType : int {
  kNone = 0,
  kBranch = 1,  ///< woody or green axis geometry (internodes, tips)
  kLeaf = 2,
  kBud = 3,
  kFlower = 4,
  kFruit = 5,
  kOther = 6,
};

/// "none", "branch", "leaf", "bud", "flower", "fruit", "other".
const char* ToString(OrganType type);
/// Inverse of ToString; false for an unknown name.
bool FromString(const std::string& name, OrganType* type);

}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_ORGAN_TYPE_H_
