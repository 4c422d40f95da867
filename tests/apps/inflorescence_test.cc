// End-to-end tests of `plantkit inflorescence`.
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

CommandResult Inflorescence(const std::string& args) {
  return RunCommand("'" + testing::PlantkitExecutable() + "' inflorescence " +
                    args);
}

nlohmann::json LastJson(const std::string& output) {
  nlohmann::json found;
  size_t start = 0;
  while (start < output.size()) {
    size_t end = output.find('\n', start);
    if (end == std::string::npos) end = output.size();
    const std::string line = output.substr(start, end - start);
    if (!line.empty() && line[0] == '{')
      found = nlohmann::json::parse(line, nullptr, false);
    start = end + 1;
  }
  return found;
}

TEST(InflorescenceCommandTest, ListsPresetsAndBuildsOne) {
  CommandResult r = Inflorescence("--list-presets");
  ASSERT_EQ(r.exit_code, 0);
  for (const char* name :
       {"raceme", "spike", "umbel", "corymb", "dichasium", "drepanium",
        "compound-raceme", "compound-umbel", "head", "spadix", "catkin",
        "panicle", "thyrse", "pleiochasium", "rhipidium", "bostryx",
        "cincinnus"}) {
    EXPECT_NE(r.output.find(std::string(name) + " "), std::string::npos)
        << name;
  }
  const std::string dir = TempDir("inflorescence_cli");
  const std::string out = dir + "/umbel.glb";
  r = Inflorescence("--preset umbel -o '" + out + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(LastJson(r.output)["flowers"], 16);
  EXPECT_EQ(ValidateGltf(out).exit_code, 0);
}

TEST(InflorescenceCommandTest, BundledExamplesBuildValidGlbs) {
  const std::string dir = TempDir("inflorescence_examples");
  for (const char* name :
       {"lily_raceme", "lavender_spike", "carrot_compound_umbel",
        "lilac_thyrse", "forget_me_not_cincinnus", "sunflower_head"}) {
    const std::string spec = std::string(PLANTKIT_SOURCE_DIR) +
                             "/examples/data/inflorescences/" + name + ".json";
    const std::string out = dir + "/" + name + ".glb";
    const CommandResult r =
        Inflorescence("'" + spec + "' -o '" + out + "' --json");
    ASSERT_EQ(r.exit_code, 0) << name << "\n" << r.output;
    EXPECT_GT(LastJson(r.output)["flowers"].get<int>(), 5) << name;
    const CommandResult v = ValidateGltf(out);
    EXPECT_EQ(v.exit_code, 0) << name << "\n" << v.output;
    // Flower nodes carry their tags into the file.
    Scene scene;
    ASSERT_TRUE(ReadScene(out, &scene).ok());
    int tagged = 0;
    for (const SceneNode& n : scene.nodes) {
      tagged +=
          n.organ == OrganType::kFlower && n.number_metadata.count("order") &&
          n.number_metadata.count("age") && n.string_metadata.count("model");
    }
    EXPECT_GT(tagged, 5) << name;
  }
}

// Flowers are instanced in the GLB; `info` reports the drawn and the stored
// triangles, and the OBJ (instances expanded) has as many faces as drawn.
TEST(InflorescenceCommandTest, InstancedGlbExpandedObjAndInfoAgree) {
  const std::string dir = TempDir("inflorescence_instanced");
  const std::string glb = dir + "/lilac.glb", gpu = dir + "/lilac_gpu.glb",
                    obj = dir + "/lilac.obj";
  CommandResult r = Inflorescence("--preset thyrse -o '" + glb + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json built = LastJson(r.output);
  ASSERT_GT(built["flowers"].get<int>(), built["templates"].get<int>());
  EXPECT_EQ(ValidateGltf(glb).exit_code, 0);
  r = RunCommand("'" + testing::PlantkitExecutable() + "' info '" + glb +
                 "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json info = LastJson(r.output);
  EXPECT_EQ(info["triangles"].get<long long>(),
            built["triangles"].get<long long>());
  EXPECT_EQ(info["instanced_triangles"].get<long long>(),
            built["stored_triangles"].get<long long>());
  EXPECT_LT(info["instanced_triangles"].get<long long>(),
            info["triangles"].get<long long>());
  // Axes and curved pedicels own a mesh, straight pedicels share a unit
  // tube, flowers a few templates.
  EXPECT_GT(built["instanced_pedicels"].get<int>(), 0);
  EXPECT_EQ(built["pedicel_templates"].get<int>(), 1);
  EXPECT_EQ(info["meshes"].get<int>(),
            built["axes"].get<int>() - built["instanced_pedicels"].get<int>() +
                built["pedicel_templates"].get<int>() +
                built["templates"].get<int>());
  // The same inflorescence through EXT_mesh_gpu_instancing.
  r = Inflorescence("--preset thyrse -o '" + gpu + "' --gpu-instancing");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const CommandResult v = ValidateGltf(gpu);
  EXPECT_EQ(v.exit_code, 0) << v.output;
  std::ifstream gpu_file(gpu, std::ios::binary);
  const std::string gpu_bytes((std::istreambuf_iterator<char>(gpu_file)),
                              std::istreambuf_iterator<char>());
  EXPECT_NE(gpu_bytes.find("EXT_mesh_gpu_instancing"), std::string::npos);
  r = RunCommand("'" + testing::PlantkitExecutable() + "' info '" + gpu +
                 "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(LastJson(r.output)["triangles"], info["triangles"]);
  // OBJ expands every instance.
  r = Inflorescence("--preset thyrse -o '" + obj + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(obj);
  long long faces = 0;
  for (std::string line; std::getline(in, line);)
    faces += line.rfind("f ", 0) == 0;
  EXPECT_EQ(faces, info["triangles"].get<long long>());
}

TEST(InflorescenceCommandTest, BadInputNamesTheFieldAndWritesNothing) {
  const std::string dir = TempDir("inflorescence_bad");
  const std::string out = dir + "/x.glb";
  const std::string spec = dir + "/bad.json";
  std::ofstream(spec)
      << R"({"preset": "raceme", "levels": [{"laterals": "many"}]})";
  CommandResult r = Inflorescence("'" + spec + "' -o '" + out + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("field 'levels[0].laterals'"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out));
  r = Inflorescence("--preset nonesuch -o '" + out + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("nonesuch"), std::string::npos);
  r = Inflorescence("--preset raceme --flower /nonexistent/f.json -o '" + out +
                    "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(fs::exists(out));
  r = Inflorescence("--preset compound-dichasium --max-flowers 10 -o '" + out +
                    "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace plantkit
