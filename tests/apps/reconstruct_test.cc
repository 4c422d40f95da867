// End-to-end tests of `plantkit reconstruct`.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/test_util.h"
#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/data_formats/mtg.h"
#include "plantkit/data_formats/plant_graph_json.h"
#include "plantkit/data_formats/ply_skeleton.h"

namespace plantkit {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;
using testing::RunCommand;

std::string Plantkit() { return "'" + testing::PlantkitExecutable() + "'"; }
std::string YoungApple() {
  return "'" + testing::DataPath("digitizer/young_apple.txt") + "'";
}

std::string Slurp(const std::string& path) {
  std::string s;
  EXPECT_TRUE(ReadFileToString(path, &s).ok()) << path;
  return s;
}

int CountLines(const std::string& text) {
  int n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

TEST(ReconstructCommand, DigitizerToJsonAndPly) {
  const std::string dir = testing::TempDir("reconstruct_json_ply");
  CommandResult r = RunCommand(Plantkit() + " reconstruct " + YoungApple() +
                               " -o " + dir + "/tree.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  PlantGraph g;
  ASSERT_TRUE(ReadPlantGraphJson(dir + "/tree.json", &g).ok());
  // 8 trunk nodes + 1 split + 4 + 3 + 2 + 2 (see the fixture's README).
  EXPECT_EQ(g.size(), 20);
  EXPECT_EQ(g.Axes().size(), 5u);
  EXPECT_EQ(g.MaxBranchOrder(), 2);
  EXPECT_NEAR(g.node(8).position.z(), 1.14, 1e-12);  // trunk top, in metres

  for (const std::string flag : {"", " --ply-binary"}) {
    r = RunCommand(Plantkit() + " reconstruct " + YoungApple() + " -o " + dir +
                   "/tree.ply" + flag);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    PlantGraph p;
    ASSERT_TRUE(ReadPlySkeleton(dir + "/tree.ply", &p).ok());
    ASSERT_EQ(p.size(), g.size());
    for (int i = 0; i < g.size(); ++i) {
      EXPECT_EQ(p.node(i).position, g.node(i).position);
      EXPECT_EQ(p.node(i).parent, g.node(i).parent);
    }
  }
  const std::string ply = Slurp(dir + "/tree.ply");
  EXPECT_EQ(ply.rfind("ply\nformat binary_little_endian 1.0\n", 0), 0u);
  // The JSON reads back through the same command (json -> ply).
  r = RunCommand(Plantkit() + " reconstruct " + dir + "/tree.json -o " + dir +
                 "/again.ply");
  ASSERT_EQ(r.exit_code, 0) << r.output;
}

TEST(ReconstructCommand, DigitizerToMtgAndBack) {
  const std::string dir = testing::TempDir("reconstruct_mtg");
  CommandResult r = RunCommand(Plantkit() + " reconstruct " + YoungApple() +
                               " -o " + dir + "/tree.mtg");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string mtg = Slurp(dir + "/tree.mtg");
  EXPECT_NE(mtg.find("CODE"), std::string::npos);
  r = RunCommand(Plantkit() + " reconstruct " + dir + "/tree.mtg -o " + dir +
                 "/tree.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  PlantGraph g;
  ASSERT_TRUE(ReadPlantGraphJson(dir + "/tree.json", &g).ok());
  EXPECT_EQ(g.size(), 20);
  const std::vector<Axis> axes = g.Axes();
  ASSERT_EQ(axes.size(), 5u);
  EXPECT_EQ(axes[0].nodes.size(), 9u);
  EXPECT_EQ(g.MaxBranchOrder(), 2);
  // The MTG reader may number the nodes differently; compare geometry.
  EXPECT_NEAR(g.node(axes[0].nodes.back()).position.z(), 1.14, 1e-6);
  PlantGraph direct;
  r = RunCommand(Plantkit() + " reconstruct " + YoungApple() + " -o " + dir +
                 "/direct.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(ReadPlantGraphJson(dir + "/direct.json", &direct).ok());
  // mm with 4 decimals in the MTG: well under a micrometre per internode.
  EXPECT_NEAR(g.TotalLength(), direct.TotalLength(), 1e-5);
}

std::map<std::string, int> CountBySymbol(const MtgDocument& doc) {
  std::map<std::string, int> counts;
  for (const MtgVertex& v : doc.vertices) ++counts[v.symbol];
  return counts;
}

TEST(ReconstructCommand, MtgToMtgKeepsEveryScaleAndSaysWhatItKept) {
  // agraf -> MTG -> agraf again: the class counts of every scale, counted
  // in the original by the reader, survive both rewrites.
  const std::string dir = testing::TempDir("reconstruct_mtg_scales");
  const std::string agraf = testing::DataPath("mtg/agraf.mtg");
  MtgDocument original;
  ASSERT_TRUE(ReadMtg(agraf, &original).ok());
  const std::map<std::string, int> counts = CountBySymbol(original);
  EXPECT_EQ(counts.at("U") + counts.at("B") + counts.at("W") + counts.at("D"),
            484);
  CommandResult r = RunCommand(Plantkit() + " reconstruct '" + agraf + "' -o " +
                               dir + "/a.mtg --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("57 MTG vertices on axes without XX YY ZZ kept "
                          "unplaced"),
            std::string::npos)
      << r.output;
  MtgDocument once;
  ASSERT_TRUE(ReadMtg(dir + "/a.mtg", &once).ok());
  EXPECT_EQ(CountBySymbol(once), counts);
  r = RunCommand(Plantkit() + " reconstruct " + dir + "/a.mtg -o " + dir +
                 "/b.mtg");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  MtgDocument twice;
  ASSERT_TRUE(ReadMtg(dir + "/b.mtg", &twice).ok());
  EXPECT_EQ(CountBySymbol(twice), counts);
  // The second rewrite is the first one again.
  EXPECT_EQ(Slurp(dir + "/b.mtg"), Slurp(dir + "/a.mtg"));

  // To a mesh-bound output they are left out, counted in one line.
  r = RunCommand(Plantkit() + " reconstruct '" + agraf + "' -o " + dir +
                 "/a.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("57 MTG vertices without a place left out"),
            std::string::npos)
      << r.output;
  r = RunCommand(Plantkit() + " reconstruct '" + agraf + "' -o " + dir +
                 "/c.mtg --unplaced drop");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  MtgDocument dropped;
  ASSERT_TRUE(ReadMtg(dir + "/c.mtg", &dropped).ok());
  std::map<std::string, int> less = CountBySymbol(dropped);
  EXPECT_EQ(less["F"], 0);
  EXPECT_EQ(less["E"], counts.at("E") - 34);
  EXPECT_EQ(less["U"], counts.at("U"));  // the complexes stay
  // A segmentation makes new nodes without complexes: said in one line.
  r = RunCommand(Plantkit() + " reconstruct '" + agraf + "' -o " + dir +
                 "/s.mtg --segment equal --internode-length 0.05");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("the 485 MTG complexes (coarser scales) are not "
                          "written: --segment builds new nodes without them"),
            std::string::npos)
      << r.output;
  r = RunCommand(Plantkit() + " reconstruct '" + agraf + "' -o " + dir +
                 "/d.mtg --unplaced maybe");
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

TEST(ReconstructCommand, BadLineExitsTwoWithOneLineAndNoOutput) {
  const std::string dir = testing::TempDir("reconstruct_bad");
  const std::string input = dir + "/plant.txt";
  {
    std::ofstream out(input);
    out << "# units: cm\n0 0 0\n0 0 10\n0 0\n";
  }
  CommandResult r = RunCommand(Plantkit() + " reconstruct " + input + " -o " +
                               dir + "/out.json");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(r.output, "plantkit reconstruct: " + input +
                          ":4: expected 3 or 6 numbers, got 2\n");
  EXPECT_FALSE(fs::exists(dir + "/out.json"));
  EXPECT_EQ(
      std::distance(fs::directory_iterator(dir), fs::directory_iterator()),
      1);  // no temporary left either

  // An insertion point far from every axis.
  {
    std::ofstream out(input);
    out << "# units: cm\n0 0 0\n0 0 50\n0 0 50\n20 0 25\n25 0 30\n";
  }
  r = RunCommand(Plantkit() + " reconstruct " + input + " -o " + dir +
                 "/out.ply");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(CountLines(r.output), 1) << r.output;
  EXPECT_NE(r.output.find(input + ":5: insertion point is 20.00 cm"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir + "/out.ply"));
}

TEST(ReconstructCommand, BadArgumentsExitTwo) {
  const std::string dir = testing::TempDir("reconstruct_args");
  CommandResult r = RunCommand(Plantkit() + " reconstruct " + YoungApple() +
                               " -o " + dir + "/out.obj");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("out.obj: unknown output extension"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(dir + "/out.obj"));
  r = RunCommand(Plantkit() + " reconstruct " + dir + "/missing.txt -o " + dir +
                 "/out.json");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = RunCommand(Plantkit() + " reconstruct " + dir + "/tree.abc -o " + dir +
                 "/out.json");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("tree.abc: unknown plant file extension"),
            std::string::npos);
  r = RunCommand(Plantkit() + " reconstruct " + YoungApple() + " -o " + dir +
                 "/out.json --insertion-tolerance -1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("insertion_tolerance = -1"), std::string::npos);
  r = RunCommand(Plantkit() + " reconstruct " + YoungApple() + " -o " + dir +
                 "/out.json --segment allometric --variation 150");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("variation_percent = 150"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir + "/out.json"));
}

TEST(ReconstructCommand, TightToleranceRejectsTheFixture) {
  // The fixture's insertion points are 0.8-1.3 cm from their axes.
  const std::string dir = testing::TempDir("reconstruct_tight");
  CommandResult r =
      RunCommand(Plantkit() + " reconstruct " + YoungApple() + " -o " + dir +
                 "/t.json --insertion-tolerance 0.005");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("young_apple.txt:17: insertion point"),
            std::string::npos)
      << r.output;
}

TEST(ReconstructCommand, SegmentationIsSeededAndReported) {
  const std::string dir = testing::TempDir("reconstruct_segment");
  auto run = [&](const std::string& out, const std::string& flags) {
    return RunCommand("(" + Plantkit() + " reconstruct " + YoungApple() +
                      " -o " + dir + "/" + out + " --json " + flags +
                      " 2>/dev/null)");
  };
  CommandResult a =
      run("a.json", "--segment allometric --variation 15 --seed 3");
  ASSERT_EQ(a.exit_code, 0) << a.output;
  CommandResult b =
      run("b.json", "--segment allometric --variation 15 --seed 3");
  ASSERT_EQ(b.exit_code, 0) << b.output;
  CommandResult c =
      run("c.json", "--segment allometric --variation 15 --seed 4");
  ASSERT_EQ(c.exit_code, 0) << c.output;
  EXPECT_EQ(Slurp(dir + "/a.json"), Slurp(dir + "/b.json"));
  EXPECT_NE(Slurp(dir + "/a.json"), Slurp(dir + "/c.json"));

  const nlohmann::json j = nlohmann::json::parse(a.output);
  EXPECT_EQ(j["input_format"], "digitizer");
  EXPECT_EQ(j["nodes_read"], 20);
  EXPECT_EQ(j["axes"], 5);
  EXPECT_EQ(j["segmentation"]["axes"].size(), 5u);
  PlantGraph g;
  ASSERT_TRUE(ReadPlantGraphJson(dir + "/a.json", &g).ok());
  EXPECT_EQ(j["nodes"], g.size());
  EXPECT_GT(g.size(), 20);

  // Equal segmentation keeps every digitized node: same total length.
  CommandResult e = run("e.json", "--segment equal --internode-length 0.02");
  ASSERT_EQ(e.exit_code, 0) << e.output;
  const nlohmann::json je = nlohmann::json::parse(e.output);
  PlantGraph coarse;
  CommandResult r = RunCommand(Plantkit() + " reconstruct " + YoungApple() +
                               " -o " + dir + "/coarse.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(ReadPlantGraphJson(dir + "/coarse.json", &coarse).ok());
  EXPECT_NEAR(je["total_length_m"].get<double>(), coarse.TotalLength(), 1e-9);
}

}  // namespace
}  // namespace plantkit
