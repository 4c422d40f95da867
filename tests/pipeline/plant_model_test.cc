#include "plantkit/pipeline/plant_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>

#include "common/test_util.h"
#include "plantkit/data_formats/scene_io.h"
#include "plantkit/reconstruct/read_plant.h"

namespace plantkit {
namespace {

// A straight vertical trunk of 1 m drawn with three points.
PlantGraph StraightTrunk() {
  PlantGraph g;
  g.AddRoot(Eigen::Vector3d(0, 0, 0), 0.0);
  g.AddNode(0, EdgeType::kSuccessor, Eigen::Vector3d(0, 0, 0.4), 0.0);
  g.AddNode(1, EdgeType::kSuccessor, Eigen::Vector3d(0, 0, 1.0), 0.0);
  return g;
}

std::vector<double> TrunkInternodes(const PlantGraph& g) {
  std::vector<double> lengths;
  const std::vector<Axis> axes = g.Axes();
  for (int k : axes[0].nodes)
    if (k != 0) lengths.push_back(g.InternodeLength(k));  // 0: the root
  return lengths;
}

// What the allometric rule makes of an axis of length L with y(x) [m]: ranks
// from the top while y > 0, N with the sum nearest L, scaled to fill it;
// returned from the base (rank N) to the tip (rank 1).
std::vector<double> ExpectedInternodes(const std::function<double(int)>& y,
                                       double L) {
  std::vector<double> law;
  double sum = 0.0;
  for (int x = 1; x <= 1000; ++x) {
    const double v = y(x);
    if (!(v > 0)) break;
    if (sum + v >= L) {
      if (x > 1 && L - sum < sum + v - L) break;
      law.push_back(v);
      sum += v;
      break;
    }
    law.push_back(v);
    sum += v;
  }
  std::vector<double> out;
  for (int x = static_cast<int>(law.size()); x >= 1; --x)
    out.push_back(law[x - 1] * L / sum);
  return out;
}

Species SpeciesFromFile(const std::string& text, const std::string& name) {
  const std::string path = testing::TempDir("plant_model") + "/" + name;
  std::ofstream(path) << text;
  Species s;
  const Status st = ReadSpecies(path, &s);
  EXPECT_TRUE(st.ok()) << st.ToString();
  return s;
}

PlantModelOptions OptionsOf(const Species& s) {
  PlantModelOptions o;
  const Status st = PlantModelOptionsFromSpecies(s, "species.json", &o);
  EXPECT_TRUE(st.ok()) << st.ToString();
  return o;
}

// The issue's test: a species file's law reaches segmentation. Two files with
// two laws give two different internode sets, each as its law says.
TEST(PlantModel, TheSpeciesLawDecidesTheInternodes) {
  const Species quadratic_cm = SpeciesFromFile(R"({"version": 2,
    "name": "quadratic in cm",
    "laws": {"internode_length": {"model": "quadratic",
      "params": {"p1": -0.06, "p2": 0.821, "p3": 3.707},
      "param_order": ["p1", "p2", "p3"], "x_unit": "rank", "y_unit": "cm"}},
    "segmentation": {"mode": "allometric"}})",
                                               "a.json");
  const Species linear_mm = SpeciesFromFile(R"({"version": 2,
    "name": "linear in mm",
    "laws": {"internode_length": {"model": "linear",
      "params": {"a": 20, "b": 15}, "param_order": ["a", "b"],
      "x_unit": "rank", "y_unit": "mm"}},
    "segmentation": {"mode": "allometric"}})",
                                            "b.json");
  const PlantGraph trunk = StraightTrunk();
  std::vector<std::vector<double>> sets;
  const std::function<double(int)> laws[] = {
      [](int x) { return (-0.06 * x * x + 0.821 * x + 3.707) / 100.0; },
      [](int x) { return (20.0 + 15.0 * x) / 1000.0; }};
  int i = 0;
  for (const Species* s : {&quadratic_cm, &linear_mm}) {
    const PlantModelOptions o = OptionsOf(*s);
    EXPECT_TRUE(o.segment);
    PlantModel model;
    PlantModelSummary summary;
    const Status st = BuildPlantModel(trunk, *s, o, &model, &summary);
    ASSERT_TRUE(st.ok()) << st.ToString();
    ASSERT_TRUE(summary.segmented);
    const std::vector<double> got = TrunkInternodes(model.plant);
    const std::vector<double> want = ExpectedInternodes(laws[i++], 1.0);
    ASSERT_EQ(got.size(), want.size()) << s->name;
    for (size_t k = 0; k < got.size(); ++k)
      EXPECT_NEAR(got[k], want[k], 1e-9) << s->name << " internode " << k;
    EXPECT_GT(model.scene.num_triangles(), 0);
    sets.push_back(got);
  }
  // By hand: the seed law is positive up to rank 17 and its 17 internodes sum
  // to 81.5 cm, so all 17 are stretched to 1 m; the linear law's sums are
  // 85.5 cm at rank 9 and 102.5 cm at rank 10, nearer 1 m.
  EXPECT_EQ(sets[0].size(), 17u);
  EXPECT_EQ(sets[1].size(), 10u);
  EXPECT_NE(sets[0], sets[1]);
}

TEST(PlantModel, WithoutSegmentationTheNodesAreMeshedAsRead) {
  // Same scene as the stages called one by one (the path `mesh` took before).
  PlantGraph plant;
  ASSERT_TRUE(ReadPlant(testing::DataPath("digitizer/young_apple.txt"),
                        ReadPlantOptions(), &plant)
                  .ok());
  const Species species = DefaultAppleSpecies();
  const PlantModelOptions o = OptionsOf(species);
  EXPECT_FALSE(o.segment);
  PlantModel model;
  PlantModelSummary summary;
  ASSERT_TRUE(BuildPlantModel(plant, species, o, &model, &summary).ok());
  EXPECT_EQ(model.plant.size(), plant.size());

  PlantGraph by_hand;
  PipeModelOptions pipe = PipeModelOptions::FromSpecies(species);
  PipeModelSummary radii;
  ASSERT_TRUE(AssignPipeModelRadii(plant, pipe, &by_hand, &radii).ok());
  Scene scene;
  ASSERT_TRUE(
      BuildBranchMesh(by_hand, species, BranchMeshOptions(), &scene, nullptr)
          .ok());
  EXPECT_EQ(summary.radii.num_assigned, radii.num_assigned);
  // Byte-equal files.
  const std::string dir = testing::TempDir("plant_model_same");
  ASSERT_TRUE(WriteScene(dir + "/a.glb", scene, SceneWriteOptions()).ok());
  ASSERT_TRUE(
      WriteScene(dir + "/b.glb", model.scene, SceneWriteOptions()).ok());
  auto bytes = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_GT(bytes(dir + "/a.glb").size(), 1000u);
  EXPECT_EQ(bytes(dir + "/a.glb"), bytes(dir + "/b.glb"));
}

TEST(PlantModel, MeshingSectionAndFlagsBuildTheOptions) {
  Species species = DefaultAppleSpecies();
  species.meshing.vertical_division = 6;
  species.meshing.horizon_division = 16;
  species.meshing.convex_ratio = 0.2;
  species.meshing.merged = true;
  species.meshing.posture = "straight";
  species.meshing.tip = "cuspidal";
  species.meshing.radii = "pipe";
  species.meshing.taper = 0.02;
  species.branch_types[0].tip_radius = 0.005;
  species.segmentation.mode = "equal";
  species.segmentation.internode_length = 0.05;
  species.segmentation.variation_percent = 5;
  species.segmentation.seed = 9;
  const PlantModelOptions o = OptionsOf(species);
  EXPECT_EQ(o.mesh.vertical_division, 6);
  EXPECT_EQ(o.mesh.horizon_division, 16);
  EXPECT_EQ(o.mesh.convex_ratio, 0.2);
  EXPECT_TRUE(o.mesh.merged);
  EXPECT_EQ(o.mesh.posture, BranchPosture::kStraight);
  EXPECT_EQ(o.mesh.tip, TipPosture::kCuspidal);
  EXPECT_EQ(o.radii, RadiiMode::kPipe);
  EXPECT_EQ(o.pipe.taper, 0.02);
  EXPECT_EQ(o.pipe.TipRadius(BranchType::kTrunk), 0.005);
  EXPECT_TRUE(o.segment);
  EXPECT_EQ(o.segmentation.mode, SegmentationMode::kEqual);
  EXPECT_EQ(o.segmentation.internode_length, 0.05);
  EXPECT_EQ(o.segmentation.variation_percent, 5);
  EXPECT_EQ(o.segmentation.seed, 9u);
  // The species has the seed's law, so it is ready should a flag switch to
  // allometric.
  ASSERT_TRUE(static_cast<bool>(o.segmentation.law));
  EXPECT_NEAR(o.segmentation.law(1), (-0.06 + 0.821 + 3.707) / 100, 1e-15);

  // Defaults of the stages where the species says nothing.
  const PlantModelOptions d = OptionsOf(Species());
  EXPECT_EQ(d.mesh.vertical_division, BranchMeshOptions().vertical_division);
  EXPECT_FALSE(d.segment);
  EXPECT_EQ(d.radii, RadiiMode::kKeep);
}

TEST(PlantModel, UnusableLawIsAnErrorOnlyWhenSegmentationNeedsIt) {
  Species species;
  Law degrees;
  ASSERT_TRUE(MakeLaw("quadratic", {"p1", "p2", "p3"}, {0, 1, 2}, "rank", "deg",
                      "t", &degrees)
                  .ok());
  species.laws[kInternodeLengthLaw] = degrees;
  PlantModelOptions o;
  EXPECT_TRUE(PlantModelOptionsFromSpecies(species, "s.json", &o).ok());
  species.segmentation.mode = "allometric";
  const Status st = PlantModelOptionsFromSpecies(species, "s.json", &o);
  EXPECT_EQ(st.code(), StatusCode::kInvalidInput);
  EXPECT_NE(st.message().find("s.json: /laws/internode_length/y_unit: 'deg'"),
            std::string::npos)
      << st.message();
}

TEST(PlantModel, ProgressIsMonotoneAndCancels) {
  PlantGraph plant;
  ASSERT_TRUE(ReadPlant(testing::DataPath("digitizer/young_apple.txt"),
                        ReadPlantOptions(), &plant)
                  .ok());
  const Species species = DefaultAppleSpecies();
  PlantModelOptions o = OptionsOf(species);
  o.segment = true;
  std::vector<double> seen;
  std::vector<PlantModelStage> stages;
  o.progress = [&](PlantModelStage stage, double f) {
    seen.push_back(f);
    stages.push_back(stage);
    return true;
  };
  PlantModel model;
  ASSERT_TRUE(BuildPlantModel(plant, species, o, &model, nullptr).ok());
  ASSERT_GE(seen.size(), 3u);
  for (size_t i = 1; i < seen.size(); ++i) EXPECT_GE(seen[i], seen[i - 1]);
  EXPECT_EQ(stages.front(), PlantModelStage::kSegmentation);
  EXPECT_EQ(stages.back(), PlantModelStage::kBranchMesh);
  EXPECT_DOUBLE_EQ(seen.back(), 1.0);

  o.progress = [](PlantModelStage stage, double) {
    return stage != PlantModelStage::kBranchMesh;
  };
  PlantModel untouched;
  EXPECT_EQ(BuildPlantModel(plant, species, o, &untouched, nullptr).code(),
            StatusCode::kUnavailable);
  EXPECT_TRUE(untouched.scene.nodes.empty());
  EXPECT_TRUE(untouched.plant.empty());
}

TEST(PlantModel, BadOptionsAndEmptyPlantsAreInvalidInput) {
  const Species species = DefaultAppleSpecies();
  PlantModelOptions o;
  o.mesh.horizon_division = 2;
  PlantModel model;
  Status st = BuildPlantModel(StraightTrunk(), species, o, &model, nullptr);
  EXPECT_EQ(st.code(), StatusCode::kInvalidInput);
  EXPECT_NE(st.message().find("mesh.horizon_division"), std::string::npos)
      << st.message();
  st = BuildPlantModel(PlantGraph(), species, PlantModelOptions(), &model,
                       nullptr);
  EXPECT_EQ(st.code(), StatusCode::kInvalidInput);
  PlantGraph lone;
  lone.AddRoot(Eigen::Vector3d::Zero(), 0.01);
  st = BuildPlantModel(lone, species, PlantModelOptions(), &model, nullptr);
  EXPECT_EQ(st.code(), StatusCode::kInvalidInput);
  EXPECT_NE(st.message().find("no internode"), std::string::npos);
}

TEST(PlantModel, GlbOfASegmentedModelPassesTheValidator) {
  PlantGraph plant;
  ASSERT_TRUE(ReadPlant(testing::DataPath("digitizer/young_apple.txt"),
                        ReadPlantOptions(), &plant)
                  .ok());
  const Species species = DefaultAppleSpecies();
  PlantModelOptions o = OptionsOf(species);
  o.segment = true;
  PlantModel model;
  ASSERT_TRUE(BuildPlantModel(plant, species, o, &model, nullptr).ok());
  EXPECT_GT(model.plant.size(), plant.size());
  const std::string path =
      testing::TempDir("plant_model_glb") + "/young_apple.glb";
  ASSERT_TRUE(WriteScene(path, model.scene, SceneWriteOptions()).ok());
  const testing::CommandResult r = testing::ValidateGltf(path);
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

}  // namespace
}  // namespace plantkit
