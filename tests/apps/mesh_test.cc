// End-to-end tests of `plantkit mesh`.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "common/test_util.h"
#include "plantkit/data_formats/plant_graph_json.h"
#include "plantkit/data_formats/scene_io.h"
#include "plantkit/modeling/branch_mesh.h"
#include "plantkit/reconstruct/read_plant.h"

namespace plantkit {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;
using testing::DataPath;
using testing::PlantkitExecutable;
using testing::RunCommand;
using testing::TempDir;
using testing::ValidateGltf;

CommandResult Mesh(const std::string& args) {
  return RunCommand("'" + PlantkitExecutable() + "' mesh " + args);
}

// The last line of the output that parses as a JSON object.
nlohmann::json JsonLine(const std::string& output) {
  size_t start = 0;
  nlohmann::json found;
  while (start < output.size()) {
    size_t end = output.find('\n', start);
    if (end == std::string::npos) end = output.size();
    const std::string line = output.substr(start, end - start);
    if (!line.empty() && line[0] == '{') {
      found = nlohmann::json::parse(line, nullptr, false);
    }
    start = end + 1;
  }
  return found;
}

int CountLines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

TEST(MeshCommandTest, DigitizedAppleToValidGlb) {
  const std::string dir = TempDir("mesh_apple");
  const std::string input = DataPath("digitizer/young_apple.txt");
  const std::string out = dir + "/apple.glb";
  const CommandResult r = Mesh("'" + input + "' -o '" + out + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(fs::exists(out));
  const CommandResult v = ValidateGltf(out);
  EXPECT_EQ(v.exit_code, 0) << v.output;

  PlantGraph plant;
  ASSERT_TRUE(ReadPlant(input, ReadPlantOptions(), &plant).ok());
  const nlohmann::json j = JsonLine(r.output);
  ASSERT_TRUE(j.is_object()) << r.output;
  EXPECT_EQ(j["axes"], plant.Axes().size());
  EXPECT_EQ(j["nodes"], plant.size());
  EXPECT_EQ(j["vertical_division"], BranchMeshOptions().vertical_division);
  EXPECT_EQ(j["posture"], "bend");

  Scene back;
  ASSERT_TRUE(ReadScene(out, &back).ok());
  EXPECT_EQ(back.nodes.size(), plant.Axes().size());
  EXPECT_EQ(back.num_triangles(), j["triangles"].get<long long>());
  EXPECT_EQ(back.nodes[0].name, "axis_0");
  // It said what it wrote.
  EXPECT_NE(r.output.find("-> " + out), std::string::npos) << r.output;
  // The output names its input by file name, without the user's directories.
  std::ifstream glb(out, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(glb)),
                          std::istreambuf_iterator<char>());
  EXPECT_NE(bytes.find("young_apple.txt"), std::string::npos);
  EXPECT_EQ(bytes.find(fs::path(input).parent_path().string()),
            std::string::npos);
}

TEST(MeshCommandTest, FlagsOverrideTheSpeciesFile) {
  const std::string dir = TempDir("mesh_species");
  const std::string species = dir + "/species.json";
  WriteText(species, R"({
  "name": "test species",
  "branch_types": [{"type": "trunk", "tip_radius": 0.004},
                   {"type": "main_branch", "tip_radius": 0.002}],
  "meshing": {"vertical_division": 2, "horizon_division": 6,
              "tip": "cuspidal", "merged": true, "posture": "straight"}
})");
  const std::string input = DataPath("digitizer/young_apple.txt");
  const std::string out = dir + "/apple.glb";
  const CommandResult r =
      Mesh("'" + input + "' -o '" + out + "' --species '" + species +
           "' --horizon-division 8 --posture bend --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = JsonLine(r.output);
  ASSERT_TRUE(j.is_object()) << r.output;
  EXPECT_EQ(j["vertical_division"], 2);  // from the file
  EXPECT_EQ(j["horizon_division"], 8);   // the flag wins
  EXPECT_EQ(j["posture"], "bend");       // the flag wins
  EXPECT_EQ(j["tip"], "cuspidal");
  EXPECT_EQ(j["merged"], true);
  EXPECT_EQ(j["scene_nodes"], 1);
  EXPECT_EQ(j["species"], "test species");
  EXPECT_EQ(ValidateGltf(out).exit_code, 0) << ValidateGltf(out).output;

  // The same mesh through the library with the same options.
  PlantGraph plant;
  ASSERT_TRUE(ReadPlant(input, ReadPlantOptions(), &plant).ok());
  BranchMeshOptions o;
  o.vertical_division = 2;
  o.horizon_division = 8;
  o.tip = TipPosture::kCuspidal;
  o.merged = true;
  Species sp;
  ASSERT_TRUE(ReadSpecies(species, &sp).ok());
  Scene scene;
  BranchMeshSummary summary;
  ASSERT_TRUE(BuildBranchMesh(plant, sp, o, &scene, &summary).ok());
  EXPECT_EQ(j["triangles"], summary.num_triangles);

  // --no-merged overrides "merged": true.
  const CommandResult r2 = Mesh("'" + input + "' -o '" + out + "' --species '" +
                                species + "' --no-merged --json");
  ASSERT_EQ(r2.exit_code, 0) << r2.output;
  EXPECT_EQ(JsonLine(r2.output)["merged"], false);
  EXPECT_EQ(JsonLine(r2.output)["scene_nodes"], plant.Axes().size());
  EXPECT_EQ(ValidateGltf(out).exit_code, 0);
}

TEST(MeshCommandTest, WritesEveryMeshFormat) {
  const std::string dir = TempDir("mesh_formats");
  // A small PlantGraph JSON input without radii (the pipe model fills them).
  PlantGraph g;
  g.AddRoot({0, 0, 0});
  int a = g.AddNode(0, EdgeType::kSuccessor, {0, 0, 0.3});
  g.AddNode(a, EdgeType::kSuccessor, {0.02, 0, 0.6});
  g.AddNode(a, EdgeType::kBranch, {0.2, 0, 0.45}, 0.0, BranchType::kMainBranch);
  const std::string input = dir + "/plant.json";
  ASSERT_TRUE(WritePlantGraphJson(input, g).ok());
  for (const char* ext : {"glb", "gltf", "obj", "ply"}) {
    const std::string out = dir + "/plant." + ext;
    const CommandResult r = Mesh("'" + input + "' -o '" + out +
                                 "' --tip cuspidal --convex-ratio 0.3 --json");
    ASSERT_EQ(r.exit_code, 0) << ext << ": " << r.output;
    ASSERT_TRUE(fs::exists(out)) << ext;
    const nlohmann::json j = JsonLine(r.output);
    EXPECT_EQ(j["radii_from_pipe_model"], 4);
    Scene back;
    ASSERT_TRUE(ReadScene(out, &back).ok()) << ext;
    EXPECT_EQ(back.num_triangles(), j["triangles"].get<long long>()) << ext;
    if (std::string(ext) == "glb" || std::string(ext) == "gltf") {
      const CommandResult v = ValidateGltf(out);
      EXPECT_EQ(v.exit_code, 0) << v.output;
    }
  }
}

TEST(MeshCommandTest, RadiiKeepOrRecomputeWithThePipeModel) {
  const std::string dir = TempDir("mesh_radii");
  PlantGraph g;
  g.AddRoot({0, 0, 0}, 0.05);  // measured
  const int a = g.AddNode(0, EdgeType::kSuccessor, {0, 0, 0.3});
  g.AddNode(a, EdgeType::kSuccessor, {0, 0, 0.6});
  g.AddNode(a, EdgeType::kBranch, {0.2, 0, 0.45}, 0.0, BranchType::kShoot);
  const std::string input = dir + "/plant.json";
  ASSERT_TRUE(WritePlantGraphJson(input, g).ok());
  const std::string out = dir + "/plant.glb";
  CommandResult r = Mesh("'" + input + "' -o '" + out + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(JsonLine(r.output)["radii_from_pipe_model"], 3);
  EXPECT_EQ(JsonLine(r.output)["radii"], "keep");
  r = Mesh("'" + input + "' -o '" + out + "' --radii pipe --taper 0.01 --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(JsonLine(r.output)["radii_from_pipe_model"], 4);
  EXPECT_EQ(JsonLine(r.output)["taper"], 0.01);
  EXPECT_EQ(ValidateGltf(out).exit_code, 0);
  r = Mesh("'" + input + "' -o '" + dir + "/x.glb' --taper -1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("taper"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir + "/x.glb"));
}

TEST(MeshCommandTest, BadInputIsOneLineExit2AndNoOutput) {
  const std::string dir = TempDir("mesh_bad");
  const std::string good = DataPath("digitizer/young_apple.txt");
  const std::string broken = dir + "/broken.json";
  WriteText(broken, "{\"format\": \"plantkit.plant_graph\", \"nodes\": [");
  const std::string bad_species = dir + "/bad_species.json";
  WriteText(bad_species, R"({"meshing": {"horizon_division": 2}})");
  PlantGraph lone;
  lone.AddRoot({0, 0, 0}, 0.01);
  const std::string lone_path = dir + "/lone.json";
  ASSERT_TRUE(WritePlantGraphJson(lone_path, lone).ok());
  const std::string out = dir + "/out.glb";
  const std::string cases[] = {
      "'" + lone_path + "' -o '" + out + "'",
      "'" + dir + "/missing.txt' -o '" + out + "'",
      "'" + broken + "' -o '" + out + "'",
      "'" + good + "' -o '" + dir + "/out.stl'",
      "'" + good + "' -o '" + out + "' --vertical-division 0",
      "'" + good + "' -o '" + out + "' --convex-ratio 2",
      "'" + good + "' -o '" + out + "' --species '" + bad_species + "'",
      "'" + good + "' -o '" + out + "' --species '" + dir + "/none.json'",
  };
  for (const std::string& args : cases) {
    const CommandResult r = Mesh(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
    EXPECT_EQ(CountLines(r.output), 1) << args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(out)) << args;
    EXPECT_FALSE(fs::exists(dir + "/out.stl")) << args;
  }
  // The species error names the field.
  const CommandResult r =
      Mesh("'" + good + "' -o '" + out + "' --species '" + bad_species + "'");
  EXPECT_NE(r.output.find("meshing/horizon_division"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("bad_species.json"), std::string::npos) << r.output;
}

TEST(MeshCommandTest, HelpListsTheMeshingFlags) {
  const CommandResult r = Mesh("--help");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  for (const char* flag :
       {"--posture", "--vertical-division", "--horizon-division",
        "--convex-ratio", "--tip", "--merged", "--species"}) {
    EXPECT_NE(r.output.find(flag), std::string::npos) << flag;
  }
}

// Units across commands: the same walnut-like plant in cm declared by a
// comment, and in mm with no declaration. info and mesh give the same
// height in metres; the assumed unit is printed once per command, only when
// nothing says; the GLB records the unit it was read in.
TEST(MeshCommandTest, UnitsDeclaredOrAssumedOncePerCommand) {
  const std::string dir = TempDir("mesh_units");
  auto plant = [](const std::string& comment, double scale) {
    auto n = [&](double cm) { return std::to_string(cm * scale); };
    return comment +
           "CODE:\tFORM-A\nCLASSES:\nSYMBOL\tSCALE\tDECOMPOSITION\t"
           "INDEXATION\tDEFINITION\n$\t0\tFREE\tFREE\tIMPLICIT\nP\t1\t"
           "CONNECTED\tFREE\tEXPLICIT\nE\t2\tNONE\tFREE\tEXPLICIT\n"
           "DESCRIPTION:\nLEFT\tRIGHT\tRELTYPE\tMAX\nFEATURES:\nNAME\tTYPE\n"
           "XX\tREAL\nYY\tREAL\nZZ\tREAL\nMTG:\nENTITY-CODE\t\tXX\tYY\tZZ\n"
           "/P1\t\t0\t0\t0\n^/E1\t\t0\t0\t" +
           n(40) + "\n^<E2\t\t0\t0\t" + n(80) + "\n\t+E3\t" + n(20) + "\t0\t" +
           n(100) + "\n^<E4\t\t0\t0\t" + n(120) + "\n";
  };
  std::ofstream(dir + "/cm.mtg") << plant("# units: cm\n", 1.0);
  std::ofstream(dir + "/none.mtg") << plant("", 10.0);
  auto count = [](const std::string& text, const std::string& what) {
    int n = 0;
    for (size_t p = text.find(what); p != std::string::npos;
         p = text.find(what, p + 1)) {
      ++n;
    }
    return n;
  };
  for (const char* name : {"cm", "none"}) {
    const std::string mtg = dir + "/" + name + ".mtg";
    const CommandResult info =
        RunCommand("'" + PlantkitExecutable() + "' info '" + mtg + "'");
    ASSERT_EQ(info.exit_code, 0) << info.output;
    EXPECT_NE(info.output.find("height_m        1.2000"), std::string::npos)
        << info.output;
    EXPECT_EQ(count(info.output, "assuming"), std::string(name) == "none")
        << info.output;
    const CommandResult mesh =
        Mesh("'" + mtg + "' -o '" + dir + "/" + name + ".glb'");
    ASSERT_EQ(mesh.exit_code, 0) << mesh.output;
    EXPECT_EQ(count(mesh.output, "assuming"), std::string(name) == "none")
        << mesh.output;
    EXPECT_EQ(ValidateGltf(dir + "/" + name + ".glb").exit_code, 0);
    Scene scene;
    ASSERT_TRUE(ReadScene(dir + "/" + name + ".glb", &scene).ok());
    ASSERT_TRUE(scene.metadata.count("source_units"));
    EXPECT_EQ(scene.metadata["source_units"].rfind(
                  std::string("XX YY ZZ in ") +
                      (std::string(name) == "cm" ? "cm" : "mm"),
                  0),
              0u)
        << scene.metadata["source_units"];
  }
  // --units on the undeclared file: no assumption, same plant.
  const CommandResult info =
      RunCommand("'" + PlantkitExecutable() + "' info '" + dir +
                 "/none.mtg' --units mm --json");
  ASSERT_EQ(info.exit_code, 0) << info.output;
  const nlohmann::json j = nlohmann::json::parse(info.output);
  EXPECT_NEAR(j["height_m"].get<double>(), 1.2, 1e-9);
  EXPECT_FALSE(j["units_assumed"].get<bool>());
  EXPECT_EQ(j["length_unit"], "mm");
}

}  // namespace
}  // namespace plantkit
