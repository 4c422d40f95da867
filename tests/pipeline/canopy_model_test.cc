#include "plantkit/pipeline/canopy_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "common/test_util.h"
#include "modeling/canopy/canopy_test_plant.h"
#include "plantkit/data_formats/scene_io.h"
#include "plantkit/pipeline/light_analysis.h"
#include "plantkit/reconstruct/read_plant.h"

namespace plantkit {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

Species Apple() {
  Species s;
  const Status st =
      ReadSpecies(PLANTKIT_SOURCE_DIR "/examples/data/species/apple.json", &s);
  EXPECT_TRUE(st.ok()) << st.ToString();
  // The hand-built plant's nodes are its internodes: no resegmentation.
  s.segmentation.mode = "none";
  return s;
}

CanopyResult Build(const Species& species,
                   const std::string& season,
                   uint64_t seed = 1) {
  CanopyOptions o;
  o.species_source = "apple.json";
  Status s = PlantModelOptionsFromSpecies(species, "apple.json", &o.plant);
  EXPECT_TRUE(s.ok()) << s.ToString();
  o.season = season;
  o.seed = seed;
  CanopyResult r;
  s = BuildCanopy(testing::CanopyTestPlant(), species, o, &r);
  EXPECT_TRUE(s.ok()) << s.ToString();
  return r;
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream b;
  b << in.rdbuf();
  return b.str();
}

TEST(CanopyModel, SummerCountsFollowTheAppleRules) {
  const Species apple = Apple();
  const CanopyResult r = Build(apple, "summer");
  EXPECT_EQ(r.season, "summer");
  // Leaves on every internode of the shoot and the lateral (not the trunk);
  // one fruit at the shoot top and one at the lateral's (fruits: laterals,
  // leaf clusters and shoots).
  EXPECT_EQ(r.counts.at("leaf"),
            testing::kShootInternodes + testing::kLateralInternodes);
  EXPECT_EQ(r.counts.at("fruit"), 2);
  EXPECT_EQ(r.counts.count("flower"), 0u);
  EXPECT_EQ(r.placement.leaves_by_law, testing::kLateralInternodes);
  EXPECT_EQ(r.placement.leaves_to_optimize, testing::kShootInternodes);
  // Summer uses mature and old blades only.
  for (const canopy::PlacedOrgan& o : r.organs) {
    const std::string& stage = r.templates[o.templ].stage;
    if (o.organ == "leaf") EXPECT_TRUE(stage == "mature" || stage == "old");
  }
  // Steep-axis leaves keep the law's inclination in the scene's extras.
  const Law* law = apple.FindLaw(kLeafInclinationLaw);
  ASSERT_NE(law, nullptr);
  for (const canopy::PlacedOrgan& o : r.organs) {
    if (!o.by_law) continue;
    const double want =
        (law->Get("a0") * std::exp(-o.rank / law->Get("a1")) + law->Get("a2")) /
        kDeg;
    EXPECT_NEAR(o.inclination_deg, want, 0.1);
  }
}

// The canopy's visibility pass counts what `plantkit light` recounts from
// the model it wrote: the same leaf meshes (petioles included) and centres,
// so with the same skeleton the totals agree on the dressed young apple.
TEST(CanopyModel, VisibilityAgreesWithTheLightRecountOfTheModel) {
  Species apple;
  ASSERT_TRUE(ReadSpecies(PLANTKIT_SOURCE_DIR
                          "/examples/data/species/apple.json",
                          &apple)
                  .ok());
  PlantGraph tree;
  ASSERT_TRUE(ReadPlant(testing::DataPath("digitizer/young_apple.txt"),
                        ReadPlantOptions(), &tree)
                  .ok());
  for (const char* season : {"summer", "flowering"}) {
    SCOPED_TRACE(season);
    CanopyOptions o;
    o.species_source = "apple.json";
    ASSERT_TRUE(
        PlantModelOptionsFromSpecies(apple, "apple.json", &o.plant).ok());
    o.plant.textures = false;
    o.season = season;
    CanopyResult r;
    const Status s = BuildCanopy(tree, apple, o, &r);
    ASSERT_TRUE(s.ok()) << s.ToString();
    ASSERT_TRUE(r.visibility_run);
    EXPECT_GT(r.visibility_after, r.visibility_before);
    std::vector<SceneLeaf> leaves;
    std::vector<Eigen::Vector3d> points;
    ASSERT_TRUE(LeavesFromScene(r.model.scene, "model", &leaves, nullptr).ok());
    for (const PlantNode& n : r.model.plant.nodes())
      points.push_back(n.position);
    EXPECT_EQ(leaves.size(), static_cast<size_t>(r.counts.at("leaf")));
    LightAnalysisOptions light;
    light.optimize = false;
    LightAnalysis a;
    ASSERT_TRUE(AnalyzeLight(std::move(leaves), points, light, &a).ok());
    EXPECT_EQ(a.visibility.total_before, r.visibility_after);
  }
}

TEST(CanopyModel, SeasonsChangeTheOrgans) {
  const Species apple = Apple();
  const CanopyResult winter = Build(apple, "winter");
  EXPECT_EQ(winter.counts.count("leaf"), 0u);
  EXPECT_GT(winter.counts.at("bud"), 0);
  const CanopyResult flowering = Build(apple, "flowering");
  // A cluster of 5 blossoms (the apple's corymb-like cyme) at the shoot and
  // the lateral tops.
  EXPECT_EQ(flowering.counts.at("flower"), 2);
  int blossoms = 0;
  for (const canopy::PlacedOrgan& o : flowering.organs)
    if (o.organ == "flower") blossoms += flowering.templates[o.templ].flowers;
  EXPECT_EQ(blossoms, 10);
  for (const canopy::PlacedOrgan& o : flowering.organs)
    if (o.organ == "leaf")
      EXPECT_EQ(flowering.templates[o.templ].stage, "tender");
  CanopyOptions o;
  o.season = "autumn";
  CanopyResult r;
  const Status s = BuildCanopy(testing::CanopyTestPlant(), apple, o, &r);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("no season 'autumn'"), std::string::npos)
      << s.message();
}

TEST(CanopyModel, OneMeshPerTemplateValidGlbAndExpandedObj) {
  const CanopyResult r = Build(Apple(), "flowering");
  const Scene& scene = r.model.scene;
  // Every organ node of a template references the same pool mesh.
  std::map<std::string, std::set<int>> meshes_of_template;
  long organ_nodes = 0;
  for (const SceneNode& n : scene.nodes) {
    auto it = n.string_metadata.find("template");
    if (it == n.string_metadata.end()) continue;
    ++organ_nodes;
    meshes_of_template[it->second].insert(n.mesh);
    EXPECT_TRUE(n.number_metadata.count("rank"));
    EXPECT_TRUE(n.number_metadata.count("axis"));
    EXPECT_TRUE(n.number_metadata.count("inclination_deg"));
    EXPECT_TRUE(n.string_metadata.count("stage"));
  }
  long organs = 0;
  for (const auto& [k, v] : r.counts) organs += v;
  EXPECT_EQ(organ_nodes, organs);
  for (const auto& [t, m] : meshes_of_template) EXPECT_EQ(m.size(), 1u) << t;
  // One pool mesh per template used, or per part of a multi-part one (the
  // flower cluster: one per material).
  int pool = 0;
  for (const auto& [name, m] : meshes_of_template) {
    for (const canopy::OrganTemplate& t : r.templates)
      if (t.name == name) pool += std::max<int>(1, t.parts.size());
  }
  EXPECT_EQ(r.scene.pool_meshes, pool);
  EXPECT_GT(pool, static_cast<int>(meshes_of_template.size()));

  const std::string dir = testing::TempDir("canopy_model_glb");
  const std::string glb = dir + "/flowering.glb";
  ASSERT_TRUE(WriteScene(glb, scene).ok());
  const testing::CommandResult v = testing::ValidateGltf(glb);
  EXPECT_EQ(v.exit_code, 0) << v.output;
  // Read back: organs tagged, one glTF mesh per template.
  Scene back;
  ASSERT_TRUE(ReadScene(glb, &back).ok());
  int leaves = 0;
  for (const SceneNode& n : back.nodes) {
    if (n.organ != OrganType::kLeaf) continue;
    ++leaves;
    EXPECT_TRUE(n.string_metadata.count("template"));
    EXPECT_TRUE(n.number_metadata.count("inclination_deg"));
  }
  EXPECT_EQ(leaves, r.counts.at("leaf"));
  EXPECT_EQ(back.num_triangles(), scene.num_triangles());
  EXPECT_EQ(back.num_stored_triangles(), scene.num_stored_triangles());
  // OBJ expands the instances: as many faces as the scene draws.
  const std::string obj = dir + "/flowering.obj";
  ASSERT_TRUE(WriteScene(obj, scene).ok());
  std::ifstream in(obj);
  long faces = 0;
  for (std::string line; std::getline(in, line);)
    faces += line.rfind("f ", 0) == 0;
  EXPECT_EQ(faces, scene.num_triangles());
  EXPECT_LT(scene.num_stored_triangles(), scene.num_triangles());
}

TEST(CanopyModel, SameSeedSameBytes) {
  const Species apple = Apple();
  const std::string dir = testing::TempDir("canopy_model_seed");
  ASSERT_TRUE(
      WriteScene(dir + "/a.glb", Build(apple, "summer", 5).model.scene).ok());
  ASSERT_TRUE(
      WriteScene(dir + "/b.glb", Build(apple, "summer", 5).model.scene).ok());
  ASSERT_TRUE(
      WriteScene(dir + "/c.glb", Build(apple, "summer", 6).model.scene).ok());
  EXPECT_EQ(ReadBytes(dir + "/a.glb"), ReadBytes(dir + "/b.glb"));
  EXPECT_NE(ReadBytes(dir + "/a.glb"), ReadBytes(dir + "/c.glb"));
  EXPECT_EQ(testing::ValidateGltf(dir + "/c.glb").exit_code, 0);
}

}  // namespace
}  // namespace plantkit
