// Plant readers facing hostile files: no silent collapse, linear unit
// detection in long comments, no absurd coordinates.
#include <gtest/gtest.h>

#include <fstream>

#include "common/test_util.h"
#include "plantkit/data_formats/mtg.h"
#include "plantkit/reconstruct/plant_from_mtg.h"
#include "plantkit/reconstruct/read_plant.h"

namespace plantkit {
namespace {

const char kHeader[] =
    "CODE:\tFORM-A\n\nCLASSES:\nSYMBOL\tSCALE\tDECOMPOSITION\tINDEXATION\t"
    "DEFINITION\n$\t0\tFREE\tFREE\tIMPLICIT\nP\t1\tCONNECTED\tFREE\tEXPLICIT\n"
    "E\t2\tNONE\tFREE\tEXPLICIT\n\nDESCRIPTION:\nLEFT\tRIGHT\tRELTYPE\tMAX\n"
    "E\tE\t<\t1\nE\tE\t+\t?\n\nFEATURES:\nNAME\tTYPE\nXX\tREAL\nYY\tREAL\n"
    "ZZ\tREAL\n\nMTG:\nENTITY-CODE\t\tXX\tYY\tZZ\n/P1\t\t0\t0\t0\n";

Status FromText(const std::string& text,
                PlantGraph* g,
                PlantFromMtgSummary* summary = nullptr) {
  MtgDocument doc;
  Status s = ParseMtg(text, "t.mtg", &doc);
  if (!s.ok()) return s;
  return PlantGraphFromMtg(doc, PlantFromMtgOptions(), g, summary);
}

TEST(HostilePlantsTest, MtgWithoutCoordinatesDoesNotCollapseSilently) {
  PlantGraph g;
  Status s = FromText(
      std::string(kHeader) + "^/E1\t\t\t\t\n^<E2\t\t\t\t\n^+E3\t\t\t\t\n", &g);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput) << g.size();
  EXPECT_NE(s.message().find("t.mtg: none of the 3 entities"),
            std::string::npos)
      << s.message();
}

TEST(HostilePlantsTest, UnitInALongCommentIsStillFound) {
  // "unit" thousands of times in one comment (was worse than quadratic), and
  // the real declaration at its end.
  std::string comment = "#";
  for (int i = 0; i < 20000; ++i) comment += "unitunit ";
  comment += " length_unit=cm\n";
  PlantGraph g;
  PlantFromMtgSummary summary;
  ASSERT_TRUE(
      FromText(comment + kHeader + "^/E1\t\t0\t0\t10\n^<E2\t\t0\t0\t20\n", &g,
               &summary)
          .ok());
  EXPECT_EQ(summary.length_unit, "cm");
  EXPECT_NEAR(g.node(g.size() - 1).position.z(), 0.2, 1e-12);
}

TEST(HostilePlantsTest, AbsurdCoordinatesAreRefusedByReadPlant) {
  const std::string dir = testing::TempDir("hostile_plants");
  std::ofstream(dir + "/p.mtg") << kHeader << "^/E1\t\t1e300\t0\t10\n";
  PlantGraph g;
  Status s = ReadPlant(dir + "/p.mtg", ReadPlantOptions(), &g);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("p.mtg"), std::string::npos) << s.message();
  std::ofstream(dir + "/p.txt") << "# units: m\n0 0 0\n0 0 1e9\n";
  s = ReadPlant(dir + "/p.txt", ReadPlantOptions(), &g);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("1e8 m"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace plantkit
