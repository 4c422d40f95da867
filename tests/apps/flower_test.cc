// End-to-end tests of `plantkit flower`.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "common/test_util.h"
#include "plantkit/data_formats/scene_io.h"

namespace plantkit {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;
using testing::RunCommand;
using testing::TempDir;
using testing::ValidateGltf;

CommandResult Flower(const std::string& args) {
  return RunCommand("'" + testing::PlantkitExecutable() + "' flower " + args);
}

std::string Example(const std::string& name) {
  return std::string(PLANTKIT_SOURCE_DIR) + "/examples/data/flowers/" + name;
}

std::map<std::string, int> OrgansIn(const std::string& path) {
  Scene scene;
  const Status s = ReadScene(path, &scene);
  EXPECT_TRUE(s.ok()) << s.message();
  std::map<std::string, int> n;
  for (const SceneNode& node : scene.nodes) {
    auto organ = node.string_metadata.find("organ");
    if (organ == node.string_metadata.end()) continue;
    auto part = node.string_metadata.find("part");
    if (part != node.string_metadata.end() && part->second == "anther")
      continue;
    auto count = node.number_metadata.find("count");
    n[organ->second] += count != node.number_metadata.end()
                            ? static_cast<int>(count->second)
                            : 1;
  }
  return n;
}

TEST(FlowerCommandTest, EveryBundledExampleBuildsAValidGlb) {
  const std::string dir = TempDir("flower_examples");
  for (const char* name : {"lily", "brassica_rapa", "ranunculus_acris",
                           "apple_blossom", "campanula"}) {
    const std::string out = dir + "/" + name + ".glb";
    const CommandResult r = Flower("'" + Example(std::string(name) + ".json") +
                                   "' -o '" + out + "' --json");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const CommandResult v = ValidateGltf(out);
    EXPECT_EQ(v.exit_code, 0) << name << "\n" << v.output;
  }
  // Organ counts of the floral diagrams (Ijiri et al. 2005 fig. 5).
  std::map<std::string, int> brassica = OrgansIn(dir + "/brassica_rapa.glb");
  EXPECT_EQ(brassica["sepal"], 4);
  EXPECT_EQ(brassica["petal"], 4);
  EXPECT_EQ(brassica["stamen"], 6);
  EXPECT_EQ(brassica["pistil"], 1);
  std::map<std::string, int> lily = OrgansIn(dir + "/lily.glb");
  EXPECT_EQ(lily["petal"], 6);
  EXPECT_EQ(lily["stamen"], 6);
  EXPECT_EQ(lily["pistil"], 1);
  std::map<std::string, int> ranunculus =
      OrgansIn(dir + "/ranunculus_acris.glb");
  EXPECT_EQ(ranunculus["petal"], 5);
  EXPECT_GT(ranunculus["stamen"], 20);
  EXPECT_GT(ranunculus["pistil"], 8);
  std::map<std::string, int> campanula = OrgansIn(dir + "/campanula.glb");
  EXPECT_EQ(campanula["petal"], 5);
}

TEST(FlowerCommandTest, FormulaToGlbObjPly) {
  const std::string dir = TempDir("flower_formula");
  for (const char* ext : {"glb", "gltf", "obj", "ply"}) {
    const std::string out = dir + "/buttercup." + ext;
    const CommandResult r =
        Flower("--formula '* K5 C5 A∞ G∞' -o '" + out + "'");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(fs::exists(out));
    if (std::string(ext) == "glb" || std::string(ext) == "gltf") {
      const CommandResult v = ValidateGltf(out);
      EXPECT_EQ(v.exit_code, 0) << v.output;
    }
  }
  std::map<std::string, int> n = OrgansIn(dir + "/buttercup.glb");
  EXPECT_EQ(n["sepal"], 5);
  EXPECT_EQ(n["petal"], 5);
  EXPECT_GT(n["stamen"], 20);
}

TEST(FlowerCommandTest, DescribePrintsADescriptionThatReadsBack) {
  const std::string dir = TempDir("flower_describe");
  const CommandResult r =
      Flower("--formula '* K(5) [C(5) A5] G(5)' --describe");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << r.output;
  EXPECT_EQ(j["whorls"].size(), 4u);
  EXPECT_EQ(j["whorls"][2]["adnate_to"], 1);
  EXPECT_EQ(j["whorls"][1]["connate"], true);
  const std::string description = dir + "/primula.json";
  std::ofstream(description) << r.output;
  const std::string out = dir + "/primula.glb";
  const CommandResult b = Flower("'" + description + "' -o '" + out + "'");
  ASSERT_EQ(b.exit_code, 0) << b.output;
  std::map<std::string, int> n = OrgansIn(out);
  EXPECT_EQ(n["stamen"], 5);
  EXPECT_EQ(n["petal"], 5);
}

TEST(FlowerCommandTest, BadInputNamesThePlaceExitsTwoAndWritesNothing) {
  const std::string dir = TempDir("flower_bad");
  const std::string out = dir + "/f.glb";
  CommandResult r = Flower("--formula 'K5 C5 X3' -o '" + out + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("column 7"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  const std::string bad_field = dir + "/bad.json";
  std::ofstream(bad_field) << R"({"formula": "K5 C5", "petal": {"width": -2}})";
  r = Flower("'" + bad_field + "' -o '" + out + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("field 'petal.width'"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out));
  const std::string typo = dir + "/typo.json";
  std::ofstream(typo) << R"({"whorls": [{"organ": "petal", "cuont": 5}]})";
  r = Flower("'" + typo + "' -o '" + out + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("field 'whorls[0].cuont': unknown key"),
            std::string::npos)
      << r.output;
  const std::string syntax = dir + "/syntax.json";
  std::ofstream(syntax) << "{\n  \"formula\": \"K5\",\n  oops\n}";
  r = Flower("'" + syntax + "' -o '" + out + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("syntax.json:3:"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  // A stroke naming an SVG element that is not there: the field and the
  // reference in the message, exit 2, no file.
  std::ofstream(dir + "/petal.svg")
      << "<svg data-scale='0.001'><path id='vein' d='M0 0 L0 -30'/></svg>";
  const std::string lily = dir + "/lily.json";
  std::ofstream(lily) << R"j({"formula": "* P3+3 A3+3 G(3)", "tepal": )j"
                      << R"j({"left": "petal.svg#left", "right": [[0, 1]]}})j";
  r = Flower("'" + lily + "' -o '" + out + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("lily.json: field 'tepal.left': 'petal.svg#left': "
                          "no element with id 'left'"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out));
  r = Flower("--formula 'K5' -o '" + dir + "/f.stl'");
  EXPECT_EQ(r.exit_code, 2);
  r = Flower("-o '" + out + "'");
  EXPECT_EQ(r.exit_code, 2);
  // An existing output is kept when the input is bad.
  std::ofstream(out) << "keep";
  r = Flower("--formula 'K5 C(5' -o '" + out + "'");
  EXPECT_EQ(r.exit_code, 2);
  std::ifstream in(out);
  std::string kept;
  in >> kept;
  EXPECT_EQ(kept, "keep");
}

}  // namespace
}  // namespace plantkit
