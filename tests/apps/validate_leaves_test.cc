// End-to-end: plantkit validate --modelled compares a modelled plant with the
// digitized one leaf by leaf (HydroShoot grapevine, its 46 leaves).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "common/test_util.h"

namespace plantkit {
namespace {

using testing::DataPath;
using testing::PlantkitExecutable;
using testing::RunCommand;
using testing::TempDir;

TEST(ValidateCommandTest, ModelledPlantLeafByLeaf) {
  const std::string dir = TempDir("validate_leaves");
  const std::string vine = DataPath("mtg/hydroshoot_potted_grapevine_pot.csv");
  auto r = RunCommand(PlantkitExecutable() + " reconstruct " + vine + " -o " +
                      dir + "/vine.json 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The plant against its own copy: every leaf matched, no error.
  r = RunCommand(PlantkitExecutable() + " validate --modelled " + dir +
                 "/vine.json " + vine + " --json 2>/dev/null");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["inclination"]["matched"], 46);
  EXPECT_EQ(j["inclination"]["digitized_leaves"], 46);
  EXPECT_EQ(j["length"]["matched"], 46);
  EXPECT_NEAR(j["inclination"]["rmsd"].get<double>(), 0.0, 1e-6);
  EXPECT_NEAR(j["length"]["bias"].get<double>(), 0.0, 1e-9);

  // Neither or both of --fit and --modelled: bad input, exit 2.
  r = RunCommand(PlantkitExecutable() + " validate " + vine + " 2>&1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("give exactly one of --fit"), std::string::npos);
  // A plant without leaves against the vine: named, exit 2.
  r = RunCommand(PlantkitExecutable() + " validate --modelled " +
                 DataPath("digitizer/young_apple.txt") + " " + vine + " 2>&1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("the modelled plant has no leaf"), std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace plantkit
