#include "plantkit/data_formats/branch_type.h"

#include <cstdlib>

#include "plantkit/data_formats/enum_names.h"

namespace plantkit {

namespace {

constexpr EnumName<BranchType> kBranchTypeNames[] = {
    {BranchType::kTrunk, "trunk"},
    {BranchType::kMainBranch, "main_branch"},
    {BranchType::kLateralBranch, "lateral_branch"},
    {BranchType::kLeafClusterBranch, "leaf_cluster_branch"},
    {BranchType::kShoot, "shoot"}};

}  // namespace

std::string ToString(BranchType type) {
  const char* name = NameOf(kBranchTypeNames, type, nullptr);
  if (name) return name;
  return "user_" + std::to_string(static_cast<int>(type));
}

bool FromString(const std::string& name, BranchType* type) {
  if (ValueOf(kBranchTypeNames, name, type)) return true;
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
