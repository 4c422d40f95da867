// End-to-end: plantkit measure --what leaf-* on the HydroShoot grapevine and
// on a digitizer session with leaf records; bad leaf records exit 2 and
// write nothing.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>
#include <map>

#include "common/test_util.h"
#include "plantkit/data_formats/csv_table.h"
#include "plantkit/reconstruct/read_plant.h"

namespace plantkit {
namespace {

using testing::DataPath;
using testing::PlantkitExecutable;
using testing::RunCommand;
using testing::TempDir;

bool Exists(const std::string& path) {
  struct stat st;
  return stat(path.c_str(), &st) == 0;
}

TEST(MeasureLeavesCommand, GrapevineLeavesByRankFromTheShootTop) {
  const std::string dir = TempDir("measure_leaves");
  const std::string csv = DataPath("mtg/hydroshoot_potted_grapevine_pot.csv");
  const auto r = RunCommand(PlantkitExecutable() + " measure " + csv + " -o " +
                            dir + "/li.csv --what leaf-inclination");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  MeasurementTable t;
  ASSERT_TRUE(ReadCsvTable(dir + "/li.csv", &t).ok());
  ASSERT_EQ(t.num_rows(), 46);
  EXPECT_EQ(t.columns.front(), "shoot");
  // Per shoot, ranks run 1..n and rank 1 is the leaf of the highest node
  // index (the shoot top).
  PlantGraph g;
  ASSERT_TRUE(ReadPlant(csv, ReadPlantOptions(), &g).ok());
  std::map<std::string, std::pair<int, int>> top;  // shoot -> (rank, node)
  std::map<std::string, int> count;
  for (const auto& row : t.rows) {
    ++count[row[0]];
    const int rank = std::stoi(row[6]), node = std::stoi(row[3]);
    if (rank == 1) top[row[0]] = {rank, node};
  }
  for (const auto& [shoot, n] : count) {
    ASSERT_TRUE(top.count(shoot));
    for (const auto& row : t.rows) {
      if (row[0] == shoot) EXPECT_LE(std::stoi(row[3]), top[shoot].second);
    }
    EXPECT_GT(n, 0);
  }
  const auto l = RunCommand(PlantkitExecutable() + " measure " + csv + " -o " +
                            dir + "/ll.csv --what leaf-length --unit mm");
  ASSERT_EQ(l.exit_code, 0) << l.output;
  ASSERT_TRUE(ReadCsvTable(dir + "/ll.csv", &t).ok());
  EXPECT_EQ(t.columns.back(), "leaf_length_mm");
  EXPECT_EQ(t.num_rows(), 46);
}

TEST(MeasureLeavesCommand, BadLeafRecordExitsTwoAndWritesNothing) {
  const std::string dir = TempDir("measure_leaves_bad");
  const std::string txt = dir + "/bad.txt";
  std::ofstream(txt) << "0 0 0\n0 0 0.1\nleaf_tip 0.05 0 0.1\n";
  const auto r = RunCommand(PlantkitExecutable() + " measure " + txt + " -o " +
                            dir + "/out.csv --what leaf-length");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.txt:3: leaf_tip without a leaf before it"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(Exists(dir + "/out.csv"));
}

TEST(MeasureLeavesCommand, DigitizedLeavesReconstructToMtgAndMeasure) {
  const std::string dir = TempDir("measure_leaves_txt");
  const std::string txt = dir + "/s.txt";
  std::ofstream(txt) << "# units: cm\n0 0 0\n0 0 10\nleaf 0 0 10\n"
                        "leaf_tip 5 0 15\n0 0 20\nleaf 0 0 20\n"
                        "leaf_tip 0 5 20\nleaf_width 2 2 20\n";
  auto r = RunCommand(PlantkitExecutable() + " reconstruct " + txt + " -o " +
                      dir + "/s.mtg");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = RunCommand(PlantkitExecutable() + " measure " + dir + "/s.mtg -o " + dir +
                 "/li.csv --what leaf-inclination");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  MeasurementTable t;
  ASSERT_TRUE(ReadCsvTable(dir + "/li.csv", &t).ok());
  ASSERT_EQ(t.num_rows(), 2);
  EXPECT_EQ(t.rows[0][6], "2");  // the lower leaf is rank 2 from the top
  ASSERT_EQ(t.columns.back(), "leaf_inclination_deg");
  EXPECT_NEAR(std::stod(t.rows[0].back()), 45.0, 1e-6);
  EXPECT_NEAR(std::stod(t.rows[1].back()), 0.0, 1e-6);
}

}  // namespace
}  // namespace plantkit
