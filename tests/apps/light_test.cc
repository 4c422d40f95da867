// End-to-end tests of `plantkit light` on a model written here (a crowded
// horizontal shoot whose leaf nodes carry organ = leaf) and on a skeleton
// dressed by the bundled apple species.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "common/test_util.h"
#include "plantkit/data_formats/scene.h"
#include "plantkit/data_formats/scene_io.h"

namespace plantkit {
namespace {

using testing::CommandResult;
using testing::PlantkitExecutable;
using testing::RunCommand;
using testing::TempDir;

constexpr double kPi = 3.14159265358979323846;

CommandResult Light(const std::string& args) {
  return RunCommand("'" + PlantkitExecutable() + "' light " + args);
}

bool Exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// One branch node and 24 leaf nodes sharing one blade mesh, each blade
// roofing the centre of the one before it.
Scene ShootModel(bool with_leaves) {
  Scene scene;
  TriangleMesh bark;
  bark.positions = {
      {0, -0.005f, 1}, {0.6f, -0.005f, 1}, {0.6f, 0.005f, 1}, {0, 0.005f, 1}};
  bark.indices = {0, 1, 2, 0, 2, 3};
  SceneNode axis;
  axis.name = "axis_0";
  axis.organ = OrganType::kBranch;
  axis.mesh = scene.AddMesh(bark, -1, "axis_0");
  const int parent = scene.AddNode(axis);
  TriangleMesh blade;
  blade.positions = {
      {0, -0.02f, 0}, {0.08f, -0.02f, 0}, {0.08f, 0.02f, 0}, {0, 0.02f, 0}};
  blade.indices = {0, 1, 2, 0, 2, 3};
  const int leaf_mesh = scene.AddMesh(blade, -1, "leaf_template");
  for (int k = 0; k < 24; ++k) {
    SceneNode leaf;
    leaf.name = "leaf_" + std::to_string(k);
    leaf.parent = parent;
    leaf.organ = with_leaves ? OrganType::kLeaf : OrganType::kBud;
    leaf.mesh = leaf_mesh;
    leaf.transform.translation = {0.02 * k, 0, 1.0};
    const double side = (k % 2 == 0) ? 1.0 : -1.0;
    leaf.transform.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(
                                  side * 0.3, Eigen::Vector3d::UnitZ())) *
                              Eigen::Quaterniond(Eigen::AngleAxisd(
                                  20 * kPi / 180, Eigen::Vector3d::UnitY()));
    leaf.number_metadata["rank"] = 24 - k;
    scene.AddNode(leaf);
  }
  return scene;
}

TEST(LightCommand, ModelReportHtmlAndOptimizedModel) {
  const std::string dir = TempDir("light_model");
  const std::string model = dir + "/shoot.glb";
  ASSERT_TRUE(WriteScene(model, ShootModel(true), SceneWriteOptions()).ok());
  const CommandResult r =
      Light("'" + model + "' -o '" + dir + "/light.json' --html '" + dir +
            "/light.html' --model-out '" + dir + "/optimized.glb' --cells 20");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(Slurp(dir + "/light.json"));
  EXPECT_EQ(j["kind"], "model");
  EXPECT_EQ(j["leaves"], 24);
  EXPECT_EQ(j["visibility"]["hemisphere_triangles"], 64);
  EXPECT_EQ(j["visibility"]["leaves_optimized"], 24);
  const long before = j["visibility"]["total_before"];
  const long after = j["visibility"]["total_after"];
  EXPECT_GT(after, before);
  ASSERT_EQ(j["per_leaf"].size(), 24u);
  long sum_before = 0, sum_after = 0;
  for (const nlohmann::json& leaf : j["per_leaf"]) {
    sum_before += leaf["visibility_before"].get<long>();
    sum_after += leaf["visibility_after"].get<long>();
    EXPECT_GE(leaf["star_before"].get<double>(), 0.0);
    EXPECT_LE(leaf["star_before"].get<double>(), 1.0);
  }
  EXPECT_EQ(sum_before, before);
  EXPECT_EQ(sum_after, after);
  EXPECT_EQ(j["star"]["before"]["directions"].size(), 46u);
  EXPECT_EQ(j["star"]["weighting"], "uoc");
  const double star = j["star"]["before"]["mean_star"];
  EXPECT_GT(star, 0.0);
  EXPECT_LT(star, j["star"]["before"]["mean_projected_ratio"].get<double>());
  const std::string html = Slurp(dir + "/light.html");
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_NE(html.find("STAR by sky direction"), std::string::npos);
  const CommandResult valid = testing::ValidateGltf(dir + "/optimized.glb");
  EXPECT_EQ(valid.exit_code, 0) << valid.output;

  // The optimized model, analysed again without turning: its count is the
  // first run's "after".
  // (-o: the captured output interleaves the summary on stderr with stdout.)
  const CommandResult again =
      Light("'" + dir + "/optimized.glb' --no-optimize --cells 20 -o '" + dir +
            "/again.json'");
  ASSERT_EQ(again.exit_code, 0) << again.output;
  const nlohmann::json k = nlohmann::json::parse(Slurp(dir + "/again.json"));
  EXPECT_EQ(k["visibility"]["total_before"].get<long>(), after);
  EXPECT_EQ(k["visibility"]["total_after"].get<long>(), after);
}

TEST(LightCommand, BadInputExitsTwoAndWritesNothing) {
  const std::string dir = TempDir("light_bad");
  const std::string bare = dir + "/bare.glb";
  ASSERT_TRUE(WriteScene(bare, ShootModel(false), SceneWriteOptions()).ok());
  CommandResult r = Light("'" + bare + "' -o '" + dir + "/out.json' --html '" +
                          dir + "/out.html'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("bare.glb"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("leaf"), std::string::npos) << r.output;
  EXPECT_FALSE(Exists(dir + "/out.json"));
  EXPECT_FALSE(Exists(dir + "/out.html"));

  const std::string model = dir + "/shoot.glb";
  ASSERT_TRUE(WriteScene(model, ShootModel(true), SceneWriteOptions()).ok());
  r = Light("'" + model + "' --engine optix -o '" + dir + "/out.json'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--engine"), std::string::npos) << r.output;
  r = Light("'" + model + "' --hemisphere-subdivisions 9");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("hemisphere_subdivisions"), std::string::npos);
  r = Light("'" + model + "' -o '" + dir + "/out.txt'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = Light("'" + dir + "/missing.glb'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(Exists(dir + "/out.json"));
  // Never overwrites its input.
  const std::string bytes = Slurp(model);
  r = Light("'" + model + "' --model-out '" + model + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(Slurp(model), bytes);
}

}  // namespace
}  // namespace plantkit
