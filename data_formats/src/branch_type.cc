#include "plantkit/data_formats/branch_type.h"

#include <cstdlib>

namespace plantkit {

std::string ToString(BranchType type) {
  switch (type) {
    case BranchType::kTrunk:
      return "trunk";
    case BranchType::kMainBranch:
      return "main_branch";
    case BranchType::kLateralBranch:
      return "lateral_branch";
    case BranchType::kLeafClusterBranch:
      return "leaf_cluster_branch";
    case BranchType::kShoot:
      return "shoot";
    default:
      return "user_" + std::to_string(static_cast<int>(type));
  }
}

bool FromString(const std::string& name, BranchType* type) {
  static const struct {
    const char* name;
    BranchType type;
  } kNames[] = {{"trunk", BranchType::kTrunk},
                {"main_branch", BranchType::kMainBranch},
                {"lateral_branch", BranchType::kLateralBranch},
                {"leaf_cluster_branch", BranchType::kLeafClusterBranch},
                {"shoot", BranchType::kShoot}};
  for (const auto& entry : kNames) {
    if (name == entry.name) {
      *type = entry.type;
      return true;
    }
  }
  if (name.rfind("user_", 0) == 0 && name.size() > 5) {
    char* end = nullptr;
    const long value = std::strtol(name.c_str() + 5, &end, 10);
    if (*end == '\0' && value >= static_cast<long>(BranchType::kUserDefined) &&
        value < 1000000) {
      *type = static_cast<BranchType>(value);
      return true;
    }
  }
  return false;
}

BranchType DefaultBranchTypeForOrder(int order) {
  if (order <= 0) return BranchType::kTrunk;
  if (order == 1) return BranchType::kMainBranch;
  if (order == 2) return BranchType::kLateralBranch;
  return BranchType::kShoot;
}

}  // namespace plantkit
