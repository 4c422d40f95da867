// Regressions of the hostile-input review (issue "Hostile inputs"): each test
// is one defect that main had; the command must refuse in one line, exit with
// the contract's code (2 = usage/input, 1 = environment/IO) and leave no
// partial output and nothing destroyed.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "common/test_util.h"

namespace plantkit {
namespace {

using testing::DataPath;
using testing::PlantkitExecutable;
using testing::RunCommand;
using testing::TempDir;

bool Exists(const std::string& p) {
  struct stat st;
  return ::lstat(p.c_str(), &st) == 0;
}

std::string Slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void Write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

std::string Copy(const std::string& from,
                 const std::string& dir,
                 const std::string& name) {
  const std::string to = dir + "/" + name;
  Write(to, Slurp(from));
  return to;
}

// Lines of the output that are not empty.
int Lines(const std::string& text) {
  int n = 0;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) n += !line.empty();
  return n;
}

// Run with a wall-clock cap, so a hang fails the test instead of the suite.
testing::CommandResult Plantkit(const std::string& args) {
  return RunCommand("timeout 60 " + PlantkitExecutable() + " " + args);
}

std::string Nested(int depth) {
  return std::string(depth, '[') + "1" + std::string(depth, ']');
}

TEST(HostileCliTest, MeasureRefusesToOverwriteItsInput) {
  const std::string dir = TempDir("hostile_same_inode");
  const std::string tree = Copy(DataPath("mtg/agraf.mtg"), dir, "tree.mtg");
  const std::string before = Slurp(tree);
  // Same name (extension refused too) and a hard link named .csv.
  auto r = Plantkit("measure " + tree + " -o " + tree);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  ASSERT_EQ(::link(tree.c_str(), (dir + "/alias.csv").c_str()), 0);
  r = Plantkit("measure " + tree + " -o " + dir + "/alias.csv");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("input"), std::string::npos) << r.output;
  EXPECT_EQ(Slurp(tree), before);
}

TEST(HostileCliTest, MeasureNeverReplacesAFifoOrADevice) {
  const std::string dir = TempDir("hostile_fifo_out");
  const std::string fifo = dir + "/out.csv";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  auto r = Plantkit("measure " + DataPath("mtg/agraf.mtg") + " -o " + fifo);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  struct stat st;
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  // A symlink named .csv to a character device: refused, device intact.
  ASSERT_EQ(::symlink("/dev/null", (dir + "/null.csv").c_str()), 0);
  r = Plantkit("measure " + DataPath("mtg/agraf.mtg") + " -o " + dir + "/null.csv");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
}

TEST(HostileCliTest, MeasureWritesThroughASymlink) {
  const std::string dir = TempDir("hostile_symlink_out");
  Write(dir + "/real.csv", "stale\n");
  ASSERT_EQ(::symlink("real.csv", (dir + "/link.csv").c_str()), 0);
  auto r =
      Plantkit("measure " + DataPath("mtg/agraf.mtg") + " -o " + dir + "/link.csv");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  struct stat st;
  ASSERT_EQ(::lstat((dir + "/link.csv").c_str(), &st), 0);
  EXPECT_TRUE(S_ISLNK(st.st_mode));
  // The target got the table; no temporary left beside the link.
  EXPECT_NE(Slurp(dir + "/real.csv").find("internode_length"),
            std::string::npos);
  EXPECT_EQ(RunCommand("ls -A " + dir + " | wc -l").output, "2\n");
}

TEST(HostileCliTest, MeasureAndFitCheckTheOutputExtension) {
  const std::string dir = TempDir("hostile_ext");
  auto r =
      Plantkit("measure " + DataPath("mtg/agraf.mtg") + " -o " + dir + "/t.mtg");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(".csv"), std::string::npos) << r.output;
  EXPECT_FALSE(Exists(dir + "/t.mtg"));
  r = Plantkit("fit " + DataPath("mtg/agraf.mtg") + " --model quadratic -o " + dir +
          "/fit.csv");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(Exists(dir + "/fit.csv"));
}

TEST(HostileCliTest, MissingOutputDirectoryIsBadInput) {
  const std::string dir = TempDir("hostile_missing_dir");
  auto r = Plantkit("measure " + DataPath("mtg/agraf.mtg") + " -o " + dir +
               "/no/such/t.csv");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(Lines(r.output), 1) << r.output;
}

TEST(HostileCliTest, FitWritesAllOrNothing) {
  const std::string dir = TempDir("hostile_fit_staged");
  // The report cannot be written (its directory is missing): FIT.json must
  // not be left behind either.
  auto r = Plantkit("fit " + DataPath("mtg/agraf.mtg") + " --model quadratic -o " +
               dir + "/fit.json --report " + dir + "/missing/report.html");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(Exists(dir + "/fit.json"));
  // A species path that is a directory: same.
  ASSERT_EQ(::mkdir((dir + "/species.json").c_str(), 0755), 0);
  r = Plantkit("fit " + DataPath("mtg/agraf.mtg") + " --model quadratic -o " + dir +
          "/fit.json --species " + dir + "/species.json");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(Exists(dir + "/fit.json"));
  // And the happy path writes all three, with no staging left.
  r = Plantkit("fit " + DataPath("mtg/agraf.mtg") + " --model quadratic -o " + dir +
          "/fit.json --report " + dir + "/r.html --species " + dir + "/s.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(Exists(dir + "/fit.json"));
  EXPECT_TRUE(Exists(dir + "/r.html"));
  EXPECT_TRUE(Exists(dir + "/s.json"));
  EXPECT_EQ(RunCommand("ls -A " + dir + " | grep -c staging").output, "0\n");
  // Updating the species file in place is allowed (read, then rewritten).
  r = Plantkit("fit " + DataPath("mtg/agraf.mtg") + " --model quadratic -o " + dir +
          "/fit2.json --species " + dir + "/s.json");
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST(HostileCliTest, FitAndMeasureRefuseOutOfRangeFactors) {
  const std::string dir = TempDir("hostile_ranges");
  auto r = Plantkit("fit " + DataPath("mtg/agraf.mtg") +
               " --model quadratic --loss huber --loss-scale -3 -o " + dir +
               "/fit.json");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--loss-scale"), std::string::npos) << r.output;
  r = Plantkit("fit " + DataPath("mtg/agraf.mtg") +
          " --model quadratic --loss huber --loss-scale inf -o " + dir +
          "/fit.json");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = Plantkit("measure " + DataPath("mtg/agraf.mtg") +
          " --what leaf-inclination --leaf-factor 0 -o " + dir + "/t.csv");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("leaf_inclination_factor"), std::string::npos)
      << r.output;
  EXPECT_FALSE(Exists(dir + "/t.csv"));
  EXPECT_FALSE(Exists(dir + "/fit.json"));
}

TEST(HostileCliTest, DemoRefusesAnEmptyOrRootOutputDirectory) {
  for (const std::string& dir : {std::string("''"), std::string("/")}) {
    auto r = Plantkit("demo -o " + dir);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_EQ(Lines(r.output), 1) << r.output;
  }
  EXPECT_FALSE(Exists("/skeleton.json"));
}

TEST(HostileCliTest, DemoLeavesNothingWhenAStepFails) {
  const std::string dir = TempDir("hostile_demo_staged");
  // A directory where the GLB goes: the last step fails, so none of the
  // earlier outputs may remain.
  ASSERT_EQ(::mkdir((dir + "/out").c_str(), 0755), 0);
  ASSERT_EQ(::mkdir((dir + "/out/branches.glb").c_str(), 0755), 0);
  auto r = Plantkit("demo -o " + dir + "/out --input " + DataPath("mtg/agraf.mtg"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(Exists(dir + "/out/skeleton.json"));
  EXPECT_FALSE(Exists(dir + "/out/internode_fit.json"));
  EXPECT_EQ(RunCommand("ls -A " + dir + "/out").output, "branches.glb\n");
}

TEST(HostileCliTest, HugeSegmentationIsRefusedByTheOutputBudget) {
  const std::string dir = TempDir("hostile_budget");
  // Was: 7.6 GB then std::bad_alloc.
  auto r = Plantkit("reconstruct " + DataPath("digitizer/young_apple.txt") + " -o " +
               dir +
               "/p.json --segment equal --internode-count "
               "1000000");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(Lines(r.output), 1) << r.output;
  EXPECT_NE(r.output.find("--max-nodes"), std::string::npos) << r.output;
  EXPECT_FALSE(Exists(dir + "/p.json"));
  // Raising the budget is the documented way out (small count: it works).
  r = Plantkit("reconstruct " + DataPath("digitizer/young_apple.txt") + " -o " +
          dir + "/p.json --segment equal --internode-count 10 --max-nodes 500");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  // The mesh budget.
  r = Plantkit("mesh " + dir + "/p.json -o " + dir +
          "/m.glb --vertical-division 1000 --horizon-division 1000");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--max-triangles"), std::string::npos) << r.output;
  EXPECT_FALSE(Exists(dir + "/m.glb"));
}

TEST(HostileCliTest, DeeplyNestedSpeciesFileIsRefused) {
  const std::string dir = TempDir("hostile_deep_species");
  // Was: a segfault in the recursive JSON dump.
  Write(dir + "/deep.json",
        "{\"name\": \"deep\", \"x\": " + Nested(100000) + "}");
  auto r = Plantkit("mesh " + DataPath("mtg/agraf.mtg") + " -o " + dir +
               "/m.glb --species " + dir + "/deep.json");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("deep.json:1: JSON nested deeper"), std::string::npos)
      << r.output;
  r = Plantkit("fit " + DataPath("mtg/agraf.mtg") + " --model quadratic -o " + dir +
          "/f.json --species " + dir + "/deep.json");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(Exists(dir + "/f.json"));
}

TEST(HostileCliTest, GltfLongChildrenChainAndDeepExtras) {
  const std::string dir = TempDir("hostile_gltf");
  // 200000 nodes, each the child of the previous (was: stack overflow in the
  // recursive node walk).
  std::string nodes;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    nodes += (i ? "," : "") + std::string("{\"children\":[") +
             (i + 1 < n ? std::to_string(i + 1) : "") + "]}";
  }
  Write(dir + "/chain.gltf",
        "{\"asset\":{\"version\":\"2.0\"},\"scenes\":[{\"nodes\":[0]}],"
        "\"nodes\":[" +
            nodes + "]}");
  auto r = Plantkit("info " + dir + "/chain.gltf");
  EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 2) << r.output;
  EXPECT_LE(Lines(r.output), 20) << r.output.substr(0, 2000);
  // Extras nested 100000 levels (was: stack overflow inside tinygltf).
  Write(dir + "/extras.gltf",
        "{\"asset\":{\"version\":\"2.0\",\"extras\":" + Nested(100000) + "}}");
  r = Plantkit("info " + dir + "/extras.gltf");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("nested deeper"), std::string::npos) << r.output;
}

TEST(HostileCliTest, InputsThatAreNotFilesAreRefusedWithoutBlocking) {
  const std::string dir = TempDir("hostile_fifo_in");
  const std::string fifo = dir + "/plant.mtg";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  auto r = Plantkit("info " + fifo);
  EXPECT_EQ(r.exit_code, 2) << r.output;  // timeout would give 124
  EXPECT_NE(r.output.find("FIFO"), std::string::npos) << r.output;
  ASSERT_EQ(::mkdir((dir + "/d.mtg").c_str(), 0755), 0);
  r = Plantkit("info " + dir + "/d.mtg");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  // A glTF whose buffer URI is a FIFO, an OBJ whose mtllib is one.
  ASSERT_EQ(::mkfifo((dir + "/buf.bin").c_str(), 0600), 0);
  Write(dir + "/m.gltf",
        "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"uri\":\"buf.bin\","
        "\"byteLength\":12}]}");
  r = Plantkit("info " + dir + "/m.gltf");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  ASSERT_EQ(::mkfifo((dir + "/m.mtl").c_str(), 0600), 0);
  Write(dir + "/m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  r = Plantkit("info " + dir + "/m.obj");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  // A replay recording that is a FIFO.
  r = Plantkit("acquire --device replay:" + fifo + " -o " + dir + "/s.txt");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(Exists(dir + "/s.txt"));
}

TEST(HostileCliTest, AcquireWithGarbageReplayLeavesNoSession) {
  const std::string dir = TempDir("hostile_acquire");
  std::string garbage;
  for (int i = 0; i < 4096; ++i) garbage += static_cast<char>((i * 131) % 251);
  Write(dir + "/garbage.bin", garbage);
  auto r = Plantkit("acquire --device replay:" + dir + "/garbage.bin -o " + dir +
               "/s.txt");
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_FALSE(Exists(dir + "/s.txt")) << Slurp(dir + "/s.txt");
}

TEST(HostileCliTest, SimulatorNeverRemovesAFileItDidNotCreate) {
  const std::string dir = TempDir("hostile_sim_link");
  Write(dir + "/precious.txt", "keep me\n");
  auto r = Plantkit("simulate-polhemus --link " + dir + "/precious.txt");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(Slurp(dir + "/precious.txt"), "keep me\n");
}

TEST(HostileCliTest, NonFiniteAndAbsurdCoordinatesAreRefused) {
  const std::string dir = TempDir("hostile_numbers");
  Write(dir + "/huge.txt", "# units: m\n0 0 0\n1e300 0 1\n");
  auto r = Plantkit("measure " + dir + "/huge.txt -o " + dir + "/t.csv");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("huge.txt"), std::string::npos) << r.output;
  EXPECT_FALSE(Exists(dir + "/t.csv"));
  // NaN mesh vertices (PLY) and random bytes named .obj.
  Write(dir + "/nan.ply",
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty "
        "float y\nproperty float z\nelement face 1\nproperty list uchar int "
        "vertex_indices\nend_header\nnan 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  r = Plantkit("info " + dir + "/nan.ply");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  std::string noise;
  for (int i = 0; i < 4096; ++i)
    noise += static_cast<char>((i * 97 + 13) % 256);
  Write(dir + "/noise.obj", noise);
  r = Plantkit("info " + dir + "/noise.obj");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("noise.obj"), std::string::npos) << r.output;
}

TEST(HostileCliTest, NoRawLibraryMessages) {
  const std::string dir = TempDir("hostile_messages");
  // A species file whose field has the wrong JSON type.
  Write(dir + "/s.json",
        "{\"name\": \"x\", \"meshing\": {\"vertical_division\": "
        "\"many\"}}");
  auto r = Plantkit("mesh " + DataPath("mtg/agraf.mtg") + " -o " + dir +
               "/m.glb --species " + dir + "/s.json");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(r.output.find("[json.exception"), std::string::npos) << r.output;
  // A 10 MB cell is not echoed whole.
  Write(dir + "/t.csv", "rank,y\n1," + std::string(10 << 20, 'x') + "\n");
  r = Plantkit("fit " + dir + "/t.csv --model quadratic -o " + dir + "/f.json");
  EXPECT_EQ(r.exit_code, 2) << r.output.substr(0, 500);
  EXPECT_LT(r.output.size(), 1000u);
}

TEST(HostileCliTest, CsvLineNumbersCountBlankLines) {
  const std::string dir = TempDir("hostile_csv_lines");
  Write(dir + "/t.csv", "rank,y\n1,2\n\n\n2,oops\n3,4\n");
  auto r = Plantkit("fit " + dir + "/t.csv --model quadratic -o " + dir + "/f.json");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("t.csv:5:"), std::string::npos) << r.output;
}

TEST(HostileCliTest, ExitCodeContract) {
  const std::string dir = TempDir("hostile_exit_codes");
  // 2: usage (an unknown flag, a bad value), a missing or bad input.
  EXPECT_EQ(Plantkit("measure --no-such-flag").exit_code, 2);
  EXPECT_EQ(
      Plantkit("measure " + dir + "/missing.mtg -o " + dir + "/t.csv").exit_code, 2);
  Write(dir + "/bad.mtg", "not an mtg\n");
  EXPECT_EQ(Plantkit("measure " + dir + "/bad.mtg -o " + dir + "/t.csv").exit_code,
            2);
  // 1: the environment. /proc takes no new files, even for root.
  auto r = Plantkit("measure " + DataPath("mtg/agraf.mtg") +
               " -o /proc/plantkit_hostile_test.csv");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_EQ(Lines(r.output), 1) << r.output;
}

}  // namespace
}  // namespace plantkit
