#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "common/test_util.h"
#include "plantkit/data_formats/scene_io.h"
#include "plantkit/data_formats/species.h"
#include "plantkit/reconstruct/read_plant.h"

namespace plantkit {
namespace {

using testing::DataPath;
using testing::PlantkitExecutable;
using testing::RunCommand;
using testing::TempDir;
using testing::ValidateGltf;

// The main job end to end: every output exists, the GLB passes the Khronos
// validator, and the skeleton files read back as the same plant as the bundled
// MTG.
TEST(Demo, WritesValidOutputsForTheBundledAppleTree) {
  const std::string dir = TempDir("demo");
  const testing::CommandResult run = RunCommand(
      "'" + PlantkitExecutable() + "' demo -o '" + dir + "' < /dev/null");
  ASSERT_EQ(run.exit_code, 0) << run.output;

  for (const char* name : {"skeleton.json", "skeleton.ply", "skeleton.mtg",
                           "internode_lengths.csv", "internode_fit.json",
                           "internode_fit_report.html", "species.json",
                           "branches.glb", "branches.obj", "branches.mtl"}) {
    const std::string path = dir + "/" + name;
    EXPECT_TRUE(std::filesystem::exists(path)) << path;
    EXPECT_NE(run.output.find(name), std::string::npos)
        << "demo does not say it wrote " << name;
  }

  const testing::CommandResult valid = ValidateGltf(dir + "/branches.glb");
  EXPECT_EQ(valid.exit_code, 0) << valid.output;
  // The sketch step: the bundled Inkscape sketch lifted and meshed.
  ASSERT_TRUE(std::filesystem::exists(dir + "/sketch_tree.glb")) << run.output;
  const testing::CommandResult sketch_valid =
      ValidateGltf(dir + "/sketch_tree.glb");
  EXPECT_EQ(sketch_valid.exit_code, 0) << sketch_valid.output;
  PlantGraph sketched;
  ASSERT_TRUE(
      ReadPlant(dir + "/sketch_tree.json", ReadPlantOptions(), &sketched).ok());
  EXPECT_EQ(sketched.Axes().size(), 25u);
  // ... and dressed by the canopy: leaves and fruits on it, every one within
  // reach of the sketched skeleton (a petiole plus a blade from a node).
  ASSERT_TRUE(std::filesystem::exists(dir + "/sketch_apple_summer.glb"));
  EXPECT_EQ(ValidateGltf(dir + "/sketch_apple_summer.glb").exit_code, 0);
  Scene dressed;
  ASSERT_TRUE(ReadScene(dir + "/sketch_apple_summer.glb", &dressed).ok());
  const std::vector<Eigen::Affine3d> world = dressed.WorldTransforms();
  int leaves = 0, fruits = 0;
  for (size_t k = 0; k < dressed.nodes.size(); ++k) {
    const OrganType organ = dressed.nodes[k].organ;
    if (organ != OrganType::kLeaf && organ != OrganType::kFruit) continue;
    (organ == OrganType::kLeaf ? leaves : fruits) += 1;
    // ReadScene gives plantkit's Z-up frame, the skeleton's.
    const Eigen::Vector3d p = world[k].translation();
    double nearest = 1e9;
    for (int i = 0; i < static_cast<int>(sketched.size()); ++i)
      nearest = std::min(nearest, (sketched.node(i).position - p).norm());
    EXPECT_LT(nearest, 0.5) << dressed.nodes[k].name;
  }
  EXPECT_GT(leaves, 50) << run.output;
  EXPECT_GT(fruits, 0) << run.output;
  EXPECT_NE(run.output.find("sketch canopy "), std::string::npos);

  // The canopy step: the digitized tree in flower and in summer, organs
  // counted in the output, every GLB valid.
  for (const char* name : {"apple_flowering.glb", "apple_summer.glb"}) {
    ASSERT_TRUE(std::filesystem::exists(dir + "/" + name)) << run.output;
    EXPECT_EQ(ValidateGltf(dir + "/" + name).exit_code, 0) << name;
  }
  // In flower: clusters of 5 blossoms, each organ node drawing its first
  // part and its further parts as children, every part its own material.
  {
    Scene flowering;
    ASSERT_TRUE(ReadScene(dir + "/apple_flowering.glb", &flowering).ok());
    int clusters = 0, parts = 0;
    std::set<std::string> materials;
    for (const SceneNode& n : flowering.nodes) {
      if (n.organ == OrganType::kFlower) {
        ++clusters;
        EXPECT_EQ(n.number_metadata.at("flowers"), 5);
      }
      if (n.parent >= 0 &&
          flowering.nodes[n.parent].organ == OrganType::kFlower)
        ++parts;
    }
    for (const Material& m : flowering.materials) materials.insert(m.name);
    EXPECT_GT(clusters, 0);
    EXPECT_EQ(parts % clusters, 0);
    EXPECT_GE(parts / clusters, 4);  // petal, sepal, stamen, pistil, stem
    EXPECT_TRUE(materials.count("organ_blossom_cluster/petal"));
    EXPECT_TRUE(materials.count("organ_blossom_cluster/stem"));
  }
  EXPECT_NE(run.output.find("flowering: "), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("(flower "), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("summer: "), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("fruit "), std::string::npos) << run.output;

  PlantGraph original;
  ASSERT_TRUE(
      ReadPlant(DataPath("mtg/agraf.mtg"), ReadPlantOptions(), &original).ok());
  for (const char* name : {"skeleton.json", "skeleton.ply", "skeleton.mtg"}) {
    PlantGraph back;
    const Status s = ReadPlant(dir + "/" + name, ReadPlantOptions(), &back);
    ASSERT_TRUE(s.ok()) << s.ToString();
    EXPECT_EQ(back.size(), original.size()) << name;
    EXPECT_EQ(back.Axes().size(), original.Axes().size()) << name;
    EXPECT_NEAR(back.TotalLength(), original.TotalLength(), 1e-3) << name;
  }

  // The species file carries the law fitted on this tree, not the seed's
  // default.
  Species species;
  ASSERT_TRUE(ReadSpecies(dir + "/species.json", &species).ok());
  ASSERT_EQ(species.laws.count("internode_length"), 1u);
  const Law& law = species.laws.at("internode_length");
  EXPECT_EQ(law.model, "quadratic");
  EXPECT_NE(law.Get("p3"),
            DefaultAppleSpecies().laws.at("internode_length").Get("p3"));

  Scene scene;
  ASSERT_TRUE(ReadScene(dir + "/branches.glb", &scene).ok());
  EXPECT_GT(scene.num_triangles(), 0);
  // One scene node per axis that has at least one internode of non-zero length.
  size_t meshable = 0;
  for (const Axis& axis : original.Axes()) {
    Eigen::Vector3d previous = axis.base_node >= 0
                                   ? original.node(axis.base_node).position
                                   : original.node(axis.nodes.front()).position;
    bool has_length = false;
    for (int k : axis.nodes) {
      has_length |= (original.node(k).position - previous).norm() > 0.0;
      previous = original.node(k).position;
    }
    meshable += has_length ? 1 : 0;
  }
  EXPECT_EQ(scene.nodes.size(), meshable);
}

TEST(Demo, MissingInputIsBadInputWithNoOutput) {
  const std::string dir = TempDir("demo_bad");
  const testing::CommandResult run =
      RunCommand("'" + PlantkitExecutable() + "' demo --input '" + dir +
                 "/missing.mtg' -o '" + dir + "/out' < /dev/null");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("missing.mtg"), std::string::npos) << run.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/branches.glb"));
}

}  // namespace
}  // namespace plantkit
