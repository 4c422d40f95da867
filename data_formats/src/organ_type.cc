#include "plantkit/data_formats/organ_type.h"

#include "plantkit/data_formats/enum_names.h"

namespace plantkit {
namespace {

constexpr EnumName<OrganType> kOrganNames[] = {
    {OrganType::kNone, "none"},   {OrganType::kBranch, "branch"},
    {OrganType::kLeaf, "leaf"},   {OrganType::kLeaflet, "leaflet"},
    {OrganType::kBud, "bud"},     {OrganType::kFlower, "flower"},
    {OrganType::kFruit, "fruit"}, {OrganType::kInflorescence, "inflorescence"},
    {OrganType::kOther, "other"},
};

}  // namespace

const char* ToString(OrganType type) {
  return NameOf(kOrganNames, type, "other");
}

bool FromString(const std::string& name, OrganType* type) {
  return ValueOf(kOrganNames, name, type);
}

bool IsPlantOrganType(OrganType type) {
  return type != OrganType::kNone && type != OrganType::kBranch;
}

}  // namespace plantkit
