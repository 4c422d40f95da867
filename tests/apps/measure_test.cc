// End-to-end: plantkit measure on the digitized apple tree agraf.mtg.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include "common/test_util.h"
#include "plantkit/data_formats/csv_table.h"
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
                            "/t.csv --what internode-length --unit mm");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  MeasurementTable t;
  ASSERT_TRUE(ReadCsvTable(dir + "/t.csv", &t).ok());
  ASSERT_EQ(t.columns.back(), "internode_length_mm");
  // Same plant read directly: one row per internode, lengths add up.
  PlantGraph plant;
  ASSERT_TRUE(
      ReadPlant(DataPath("mtg/agraf.mtg"), ReadPlantOptions(), &plant).ok());
  EXPECT_EQ(t.num_rows(), plant.size() - 1);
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
