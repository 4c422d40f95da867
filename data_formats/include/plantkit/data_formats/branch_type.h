#ifndef PLANTKIT_DATA_FORMATS_BRANCH_TYPE_H_
#define PLANTKIT_DATA_FORMATS_BRANCH_TYPE_H_

#include <string>

namespace plantkit {

/// The seed's five branch types. Values from kUserDefined upward are
/// species-defined types whose names and properties come from the species file
/// (SpeciesParameters::branch_types).
enum class BranchType : int {
  kTrunk = 0,
  kMainBranch = 1,
  kLateralBranch = 2,
  kLeafClusterBranch = 3,
  kShoot = 4,
  kUserDefined = 100,
};

/// "trunk", "main_branch", "lateral_branch", "leaf_cluster_branch", "shoot",
/// "user_<n>".
std::string ToString(BranchType type);
/// Inverse of ToString; false for an unknown name.
bool FromString(const std::string& name, BranchType* type);

/// The default branch type of an axis of the given branch order (0 = trunk):
/// order 1 main branches, order 2 lateral branches, deeper orders shoots.
BranchType DefaultBranchTypeForOrder(int order);

}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_BRANCH_TYPE_H_
