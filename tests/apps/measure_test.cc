// End-to-end: plantkit measure on the digitized apple tree agraf.mtg.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include "common/test_util.h"
#include "plantkit/data_formats/csv_table.h"
#include "plantkit/data_formats/mtg.h"
#include "plantkit/reconstruct/read_plant.h"

namespace plantkit {
namespace {

using testing::DataPath;
using testing::PlantkitExecutable;
using testing::RunCommand;
using testing::TempDir;

TEST(MeasureCommandTest, InternodeLengthsOfAgraf) {
  const std::string dir = TempDir("measure_cmd");
  const auto r = RunCommand(PlantkitExecutable() + " measure " +
                            DataPath("mtg/agraf.mtg") + " -o " + dir +
                            "/t.csv --what internode-length --unit mm "
                            "--include-interpolated");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  MeasurementTable t;
  ASSERT_TRUE(ReadCsvTable(dir + "/t.csv", &t).ok());
  ASSERT_EQ(t.columns.back(), "internode_length_mm");
  // Same plant read directly: one row per internode of nonzero length,
  // lengths add up.
  PlantGraph plant;
  ASSERT_TRUE(
      ReadPlant(DataPath("mtg/agraf.mtg"), ReadPlantOptions(), &plant).ok());
  int zero = 0;
  for (int i = 1; i < plant.size(); ++i) zero += plant.InternodeLength(i) == 0;
  EXPECT_GT(zero, 0);
  EXPECT_EQ(t.num_rows(), plant.size() - 1 - zero);
  std::vector<double> len, rank;
  ASSERT_TRUE(t.NumericColumn("internode_length_mm", &len).ok());
  ASSERT_TRUE(t.NumericColumn("rank", &rank).ok());
  double total = 0;
  for (double v : len) total += v;
  EXPECT_NEAR(total, plant.TotalLength() * 1000.0, 1e-6 * total);
  for (double v : rank) EXPECT_GE(v, 1.0);
}

TEST(MeasureCommandTest, BadInput) {
  const std::string dir = TempDir("measure_bad");
  auto r = RunCommand(PlantkitExecutable() + " measure " +
                      DataPath("mtg/agraf.mtg") + " -o " + dir +
                      "/t.csv --what volume 2>&1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--what"), std::string::npos);
  r = RunCommand(PlantkitExecutable() + " measure " +
                 DataPath("mtg/agraf.mtg") + " -o " + dir +
                 "/t.csv --what leaf-inclination 2>&1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("leaf_inclination_deg"), std::string::npos)
      << r.output;
  struct stat st;
  EXPECT_NE(::stat((dir + "/t.csv").c_str(), &st), 0);
}

}  // namespace
}  // namespace plantkit

namespace plantkit {
namespace {

// agraf digitizes series of internodes: "^<E6<<E10" carries the top of E10
// only, so E6..E9 are equal parts of one segment. By default measure writes
// one observation per digitized segment (its mean, count = its internodes)
// and leaves the 24 zero-length ones out.
TEST(MeasureCommandTest, AgrafMeasuredObservationsOnly) {
  const std::string dir = TempDir("measure_measured");
  const auto r =
      RunCommand(PlantkitExecutable() + " measure " +
                 DataPath("mtg/agraf.mtg") + " -o " + dir + "/t.csv --unit mm");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  MeasurementTable t;
  ASSERT_TRUE(ReadCsvTable(dir + "/t.csv", &t).ok());
  std::vector<double> len, count;
  ASSERT_TRUE(t.NumericColumn("internode_length_mm", &len).ok());
  ASSERT_TRUE(t.NumericColumn("count", &count).ok());

  // From the file: the scale-3 vertices of P1 (E internodes, F flowers) that
  // carry XX YY ZZ end the digitized segments.
  MtgDocument doc;
  ASSERT_TRUE(ReadMtg(DataPath("mtg/agraf.mtg"), &doc).ok());
  int with_xyz = 0;
  for (const MtgVertex& v : doc.vertices) {
    if (v.scale == 3 && v.features.count("XX") && v.features.count("YY") &&
        v.features.count("ZZ")) {
      ++with_xyz;
    }
  }
  PlantGraph plant;
  ReadPlantSummary summary;
  ASSERT_TRUE(
      ReadPlant(DataPath("mtg/agraf.mtg"), ReadPlantOptions(), &plant, &summary)
          .ok());
  EXPECT_EQ(summary.mtg.with_coordinates, with_xyz);
  // Segments of zero length (a point digitized twice), walking up from each
  // measured node through the interpolated ones to the segment's base.
  int zero_segments = 0, segments = 0, internodes_in_segments = 0;
  for (int i = 1; i < plant.size(); ++i) {
    if (plant.node(i).position_source != PositionSource::kMeasured) continue;
    int j = i, k = 1;  // j: first internode of the segment, on i's axis
    while (plant.node(j).edge == EdgeType::kSuccessor) {
      const int p = plant.node(j).parent;
      if (p <= 0 ||
          plant.node(p).position_source != PositionSource::kInterpolated) {
        break;
      }
      j = p;
      ++k;
    }
    const int base = plant.node(j).parent;
    if (plant.node(i).position == plant.node(base).position) {
      ++zero_segments;
    } else {
      ++segments;
      internodes_in_segments += k;
    }
  }
  EXPECT_EQ(with_xyz + summary.mtg.from_branch_base - zero_segments,
            t.num_rows());
  EXPECT_EQ(segments, t.num_rows());
  double counted = 0;
  for (double c : count) counted += c;
  EXPECT_EQ(static_cast<int>(counted), internodes_in_segments);
  // The divided segments are one row each, far fewer than the internodes.
  EXPECT_LT(t.num_rows(), plant.size() / 2);
  for (double v : len) EXPECT_GT(v, 0.0);
  EXPECT_NE(r.output.find("interpolated"), std::string::npos) << r.output;
  // The unit the plant was read in is recorded.
  std::vector<std::string> units;
  ASSERT_TRUE(t.TextColumn("source_units", &units).ok());
  EXPECT_EQ(units.front(), "mm (assumed)");
}

}  // namespace
}  // namespace plantkit
