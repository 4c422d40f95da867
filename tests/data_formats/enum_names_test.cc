#include "plantkit/data_formats/enum_names.h"

#include <gtest/gtest.h>

#include "plantkit/data_formats/branch_type.h"
#include "plantkit/data_formats/status.h"

namespace plantkit {
namespace {

enum class Fruit { kApple, kPear, kQuince };
constexpr EnumName<Fruit> kFruitNames[] = {
    {Fruit::kApple, "apple"}, {Fruit::kApple, "malus"}, {Fruit::kPear, "pear"}};

TEST(EnumNamesTest, NamesValuesAliasesAndLists) {
  static_assert(NameOf(kFruitNames, Fruit::kPear)[0] == 'p',
                "usable in constant expressions");
  EXPECT_STREQ(NameOf(kFruitNames, Fruit::kApple), "apple");  // first row
  EXPECT_STREQ(NameOf(kFruitNames, Fruit::kQuince), "unknown");
  EXPECT_EQ(NameOf(kFruitNames, Fruit::kQuince, nullptr), nullptr);
  Fruit f = Fruit::kQuince;
  EXPECT_TRUE(ValueOf(kFruitNames, "malus", &f));
  EXPECT_EQ(f, Fruit::kApple);
  EXPECT_FALSE(ValueOf(kFruitNames, "Pear", &f));  // case-sensitive
  EXPECT_EQ(f, Fruit::kApple);
  EXPECT_EQ(NameList(kFruitNames), "apple or pear");
}

TEST(EnumNamesTest, ConvertedTablesRoundTrip) {
  for (BranchType t :
       {BranchType::kTrunk, BranchType::kMainBranch, BranchType::kLateralBranch,
        BranchType::kLeafClusterBranch, BranchType::kShoot,
        static_cast<BranchType>(static_cast<int>(BranchType::kUserDefined) +
                                3)}) {
    BranchType back = BranchType::kTrunk;
    ASSERT_TRUE(FromString(ToString(t), &back)) << ToString(t);
    EXPECT_EQ(back, t);
  }
  EXPECT_STREQ(ToString(StatusCode::kIoError), "I/O error");
  EXPECT_EQ(Status::InvalidInput("x").ToString(), "invalid input: x");
}

}  // namespace
}  // namespace plantkit
