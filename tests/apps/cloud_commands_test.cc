// End-to-end tests of the point-cloud path: `plantkit reconstruct CLOUD`,
// `info` forestry figures, `compare` against a QSM, and the skeleton through
// `mesh` unchanged.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/test_util.h"
#include "plantkit/data_formats/plant_graph_json.h"
#include "plantkit/data_formats/qsm_cylinders.h"

namespace plantkit {
namespace {

using testing::CommandResult;
using testing::RunCommand;

std::string Plantkit() { return "'" + testing::PlantkitExecutable() + "'"; }
std::string Fixture(const std::string& name) {
  return "'" + testing::DataPath("clouds/" + name) + "'";
}

nlohmann::json LastJsonLine(const std::string& output) {
  const size_t brace = output.rfind("\n{");
  const std::string line =
      output.substr(brace == std::string::npos ? 0 : brace + 1);
  return nlohmann::json::parse(line.substr(0, line.find('\n')));
}

TEST(CloudCommands, AdtreeTreeToSkeletonMeshAndInfo) {
  const std::string dir = testing::TempDir("cloud_adtree");
  CommandResult r = RunCommand(
      Plantkit() + " reconstruct " + Fixture("adtree_tree1.xyz") + " -o " +
      dir + "/tree1.json --cylinders " + dir + "/cylinder_tree1.txt  --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = LastJsonLine(r.output);
  EXPECT_EQ(j["points"], 11855);
  EXPECT_FALSE(j["recentred"].get<bool>());
  // AdTree on this cloud: 2,509 tips, 320.8 m; RayExtract 29 tips, 42.9 m
  // (both measured on this cloud, see docs/point_clouds.md). Ours lies
  // between, far from AdTree's over-fragmentation.
  EXPECT_GT(j["tips"].get<int>(), 29);
  EXPECT_LT(j["tips"].get<int>(), 250);
  EXPECT_GT(j["total_length_m"].get<double>(), 42.9);
  EXPECT_LT(j["total_length_m"].get<double>(), 160.0);
  // DBH: AdTree 0.189 m, RayExtract 0.154 m.
  EXPECT_GT(j["dbh_m"].get<double>(), 0.15);
  EXPECT_LT(j["dbh_m"].get<double>(), 0.21);

  PlantGraph g;
  ASSERT_TRUE(ReadPlantGraphJson(dir + "/tree1.json", &g).ok());
  std::string error;
  ASSERT_TRUE(g.IsValid(&error)) << error;

  // info adds the forestry figures for any skeleton.
  r = RunCommand(Plantkit() + " info " + dir + "/tree1.json --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json info = nlohmann::json::parse(r.output);
  EXPECT_EQ(info["tips"], j["tips"]);
  EXPECT_EQ(info["branches"], j["branches"]);
  EXPECT_NEAR(info["dbh_m"].get<double>(), j["dbh_m"].get<double>(), 1e-12);
  EXPECT_NEAR(info["volume_m3"].get<double>(), j["volume_m3"].get<double>(),
              1e-12);

  // The cylinder table reads back with the skeleton's length and volume.
  std::vector<QsmCylinder> cylinders;
  ASSERT_TRUE(ReadQsmCylinders(dir + "/cylinder_tree1.txt", &cylinders).ok());
  EXPECT_EQ(static_cast<int>(cylinders.size()), g.size() - 1);
  const QsmFigures f = ComputeQsmFigures(cylinders);
  EXPECT_NEAR(f.length, j["total_length_m"].get<double>(), 1e-3);
  EXPECT_NEAR(f.volume, j["volume_m3"].get<double>(),
              1e-3 * j["volume_m3"].get<double>());

  // The skeleton goes through mesh unchanged; the GLB validates.
  r = RunCommand(Plantkit() + " mesh " + dir + "/tree1.json -o " + dir +
                 "/tree1.glb");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const CommandResult v = testing::ValidateGltf(dir + "/tree1.glb");
  EXPECT_EQ(v.exit_code, 0) << v.output;
}

TEST(CloudCommands, GymnocladusAgainstSimpleForestQsm) {
  const std::string dir = testing::TempDir("cloud_gymnocladus");
  CommandResult r = RunCommand(Plantkit() + " reconstruct --cloud " +
                               Fixture("rtwig_gymnocladus_cloud.txt") + " -o " +
                               dir + "/gymnocladus.json --cylinders " + dir +
                               "/cylinder_gymno.txt 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = RunCommand(Plantkit() + " compare " + dir + "/gymnocladus.json " +
                 Fixture("rtwig_gymnocladus_SimpleForest_QSM.csv") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json c = nlohmann::json::parse(r.output);
  // The reference as the README of the fixture states it.
  EXPECT_EQ(c["b"]["format"], "qsm_cylinders");
  EXPECT_NEAR(c["b"]["volume_m3"].get<double>(), 0.0300, 0.0005);
  EXPECT_NEAR(c["b"]["dbh_m"].get<double>(), 0.0786, 0.0005);
  EXPECT_NEAR(c["b"]["total_length_m"].get<double>(), 31.4, 0.1);
  EXPECT_EQ(c["b"]["tips"], 69);
  // Recorded (see docs/point_clouds.md): length 28.4 m (-9.7 %), DBH
  // 7.21 cm (-8.3 %), volume 0.0212 m3 (-29.2 %), 48 tips (0.70x); with one
  // bin everywhere 27.7 m, 43 tips; before the bark-relative pruning and the
  // tip ends 25.9 m, 0.0208 m3, 35 tips.
  // The targets: tips within 2x, length +-30 %, DBH +-10 %.
  const nlohmann::json& rel = c["a_relative_to_b"];
  EXPECT_LE(std::abs(rel["total_length"].get<double>()), 0.30);
  EXPECT_LE(std::abs(rel["dbh"].get<double>()), 0.10);
  EXPECT_LE(std::abs(rel["volume"].get<double>()), 0.35);
  const double tips = c["a"]["tips"].get<double>();
  EXPECT_GE(tips, 69 / 2.0);
  EXPECT_LE(tips, 69 * 2.0);
  // Both skeletons on the same stems: node distances a few bin widths.
  EXPECT_LT(c["a_to_b"]["rmsd_m"].get<double>(), 0.10);
  EXPECT_LT(c["b_to_a"]["p95_m"].get<double>(), 0.30);

  // Our own cylinder table compares as a QSM too, distances ~0 to itself.
  r = RunCommand(Plantkit() + " compare " + dir + "/cylinder_gymno.txt " + dir +
                 "/gymnocladus.json --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json self = nlohmann::json::parse(r.output);
  EXPECT_EQ(self["a"]["format"], "qsm_cylinders");
  EXPECT_LT(self["a_to_b"]["max_m"].get<double>(), 1e-4);
  EXPECT_EQ(self["a"]["tips"], self["b"]["tips"]);

  // A headerless table as wide as TreeQSM's that does not parse says why as
  // a cylinder table (it used to fall through to the digitizer reader:
  // "expected 3 or 6 numbers, got 15").
  {
    std::ofstream bad(dir + "/bad_qsm.txt");
    bad << "0.1 1 0 0 0 0 0 1 0 0 1 0.5 1 0.5 1\n";
  }
  r = RunCommand(Plantkit() + " compare " + dir + "/gymnocladus.json " + dir +
                 "/bad_qsm.txt 2>&1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("bad_qsm.txt:1: parent, extension, branch"),
            std::string::npos)
      << r.output;
}

TEST(CloudCommands, UnitsAndBadClouds) {
  const std::string dir = testing::TempDir("cloud_bad");
  // The same cloud in millimetres with --units mm gives the same skeleton.
  {
    std::ifstream in(testing::DataPath("clouds/adtree_tree1.xyz"));
    std::ofstream out(dir + "/tree1_mm.xyz");
    double x, y, z;
    while (in >> x >> y >> z)
      out << x * 1000 << " " << y * 1000 << " " << z * 1000 << "\n";
  }
  CommandResult a =
      RunCommand(Plantkit() + " reconstruct " + dir +
                 "/tree1_mm.xyz --units mm -o " + dir + "/mm.json  --json");
  ASSERT_EQ(a.exit_code, 0) << a.output;
  CommandResult b =
      RunCommand(Plantkit() + " reconstruct " + Fixture("adtree_tree1.xyz") +
                 " -o " + dir + "/m.json  --json");
  ASSERT_EQ(b.exit_code, 0) << b.output;
  const nlohmann::json ja = LastJsonLine(a.output);
  const nlohmann::json jb = LastJsonLine(b.output);
  EXPECT_EQ(ja["tips"], jb["tips"]);
  EXPECT_NEAR(ja["total_length_m"].get<double>(),
              jb["total_length_m"].get<double>(), 1e-3);

  std::ofstream(dir + "/empty.xyz").close();
  CommandResult r = RunCommand(Plantkit() + " reconstruct " + dir +
                               "/empty.xyz -o " + dir + "/out.json 2>&1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("empty"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out.json"));
  {
    std::ofstream nan(dir + "/nan.xyz");
    nan << "0 0 0\n0 0 nan\n";
  }
  r = RunCommand(Plantkit() + " reconstruct " + dir + "/nan.xyz -o " + dir +
                 "/out.json 2>&1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out.json"));
}

}  // namespace
}  // namespace plantkit
