#include "plantkit/data_formats/organ_type.h"

namespace plantkit {
namespace {

constexpr const char* kNames[] = {"none",   "branch", "leaf", "bud",
                                  "flower", "fruit",  "other"};
constexpr int kCount = sizeof(kNames) / sizeof(kNames[0]);

}  // namespace

const char* ToString(OrganType type) {
  const int k = static_cast<int>(type);
  return k >= 0 && k < kCount ? kNames[k] : "other";
}

bool FromString(const std::string& name, OrganType* type) {
  for (int k = 0; k < kCount; ++k) {
    if (name == kNames[k]) {
      *type = static_cast<OrganType>(k);
      return true;
    }
  }
  return false;
}

}  // namespace plantkit
