// End-to-end tests of the sketch path: SVG strokes -> 3D skeleton -> mesh,
// and `plantkit edit`.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/test_util.h"
#include "plantkit/data_formats/plant_graph_json.h"

namespace plantkit {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;
using testing::RunCommand;

std::string Plantkit() { return "'" + testing::PlantkitExecutable() + "'"; }
std::string Sketch() {
  return "'" + testing::DataPath("sketch/young_apple_sketch.svg") + "'";
}

TEST(SketchCommand, InkscapeSketchReconstructsIn3d) {
  const std::string dir = testing::TempDir("sketch_reconstruct");
  CommandResult r = RunCommand(Plantkit() + " reconstruct " + Sketch() +
                               " -o " + dir + "/t.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("from 25 strokes"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("data-scale"), std::string::npos) << r.output;
  PlantGraph g;
  ASSERT_TRUE(ReadPlantGraphJson(dir + "/t.json", &g).ok());
  const auto axes = g.Axes();
  ASSERT_EQ(axes.size(), 25u);
  int by_type[5] = {0, 0, 0, 0, 0};
  for (const Axis& a : axes) ++by_type[static_cast<int>(a.branch_type)];
  EXPECT_EQ(by_type[0], 1);   // trunk
  EXPECT_EQ(by_type[1], 6);   // main branches
  EXPECT_EQ(by_type[2], 12);  // laterals
  EXPECT_EQ(by_type[4], 6);   // shoots
  // 1.9 m tall (190 units x 1 cm), and lifted out of the drawing plane.
  double top = 0, max_y = 0;
  for (const PlantNode& n : g.nodes()) {
    top = std::max(top, n.position.z());
    max_y = std::max(max_y, std::abs(n.position.y()));
  }
  EXPECT_NEAR(top, 1.90, 0.1);
  EXPECT_GT(max_y, 0.2);
  // Same seed, same bytes; --flat keeps the drawing plane.
  r = RunCommand(Plantkit() + " reconstruct " + Sketch() + " -o " + dir +
                 "/u.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream a(dir + "/t.json"), b(dir + "/u.json");
  std::string sa((std::istreambuf_iterator<char>(a)), {}),
      sb((std::istreambuf_iterator<char>(b)), {});
  EXPECT_EQ(sa, sb);
  r = RunCommand(Plantkit() + " reconstruct " + Sketch() + " --flat -o " + dir +
                 "/f.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  PlantGraph f;
  ASSERT_TRUE(ReadPlantGraphJson(dir + "/f.json", &f).ok());
  for (const PlantNode& n : f.nodes()) EXPECT_EQ(n.position.y(), 0.0);
}

TEST(SketchCommand, SketchMeshesToAValidGlb) {
  const std::string dir = testing::TempDir("sketch_mesh");
  CommandResult r =
      RunCommand(Plantkit() + " mesh " + Sketch() + " -o " + dir + "/t.glb");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const CommandResult v = testing::ValidateGltf(dir + "/t.glb");
  EXPECT_EQ(v.exit_code, 0) << v.output;
  r = RunCommand(Plantkit() + " info " + Sketch() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("\"axes\":25"), std::string::npos) << r.output;
}

TEST(SketchCommand, BadSketchesExit2WithNoOutput) {
  const std::string dir = testing::TempDir("sketch_bad");
  const std::string bad = dir + "/bad.svg";
  std::ofstream(bad)
      << "<svg data-scale='0.01'>\n<path class='trunk' d='M0 0 L0 -100'/>\n"
         "<path id='stray' class='main-branch' d='M50 -50 L80 -90'/>\n</svg>\n";
  CommandResult r = RunCommand(Plantkit() + " reconstruct '" + bad + "' -o " +
                               dir + "/o.json");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("id 'stray', line 3"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir + "/o.json"));
  std::ofstream(dir + "/noscale.svg") << "<svg><path d='M0 0 L0 -100'/></svg>";
  r = RunCommand(Plantkit() + " reconstruct '" + dir + "/noscale.svg' -o " +
                 dir + "/o.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--scale"), std::string::npos) << r.output;
  r = RunCommand(Plantkit() + " reconstruct '" + dir +
                 "/noscale.svg' --scale 0.01 -o " + dir + "/o.json");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  std::ofstream(dir + "/broken.svg")
      << "<svg data-scale='1'><path d='M0 0 L1 1'></svg>";
  r = RunCommand(Plantkit() + " reconstruct '" + dir + "/broken.svg' -o " +
                 dir + "/p.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("not well-formed XML"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir + "/p.json"));
}

// Branch type of every meshed axis of a .gltf, in axis order.
std::vector<std::string> AxisTypes(const std::string& gltf) {
  std::ifstream in(gltf);
  const nlohmann::json j = nlohmann::json::parse(in);
  std::vector<std::string> types;
  for (const nlohmann::json& n : j["nodes"])
    if (n.contains("extras") && n["extras"].contains("branch_type"))
      types.push_back(n["extras"]["branch_type"]);
  return types;
}

// Stroke colours map to branch types from the species file's
// branch_types[i].sketch_colours; a --colour-type flag wins over it.
TEST(SketchCommand, SpeciesSketchColoursGiveTheBranchTypes) {
  const std::string dir = testing::TempDir("sketch_species_colours");
  std::ofstream(dir + "/s.svg")
      << "<svg data-scale='0.01'>\n"
         "<path class='trunk' d='M0 0 L0 -100'/>\n"
         "<path stroke='#228B22' d='M0 -40 L40 -80'/>\n"
         "<path style='stroke:#228b22' d='M0 -70 L-30 -100'/>\n</svg>\n";
  std::ofstream(dir + "/species.json")
      << R"({"version": 2, "branch_types": [{"type": "trunk"},
           {"type": "main_branch"}, {"type": "lateral_branch"},
           {"type": "shoot", "sketch_colours": ["#228b22"]}]})";
  const std::string svg = "'" + dir + "/s.svg'";
  CommandResult r =
      RunCommand(Plantkit() + " mesh " + svg + " -o '" + dir + "/a.gltf'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(AxisTypes(dir + "/a.gltf"),
            (std::vector<std::string>{"trunk", "main_branch", "main_branch"}));
  r = RunCommand(Plantkit() + " mesh " + svg + " --species '" + dir +
                 "/species.json' -o '" + dir + "/b.gltf'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(AxisTypes(dir + "/b.gltf"),
            (std::vector<std::string>{"trunk", "shoot", "shoot"}));
  r = RunCommand(Plantkit() + " mesh " + svg + " --species '" + dir +
                 "/species.json' --colour-type '#228b22=lateral-branch' -o '" +
                 dir + "/c.gltf'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(
      AxisTypes(dir + "/c.gltf"),
      (std::vector<std::string>{"trunk", "lateral_branch", "lateral_branch"}));
}

}  // namespace
}  // namespace plantkit
