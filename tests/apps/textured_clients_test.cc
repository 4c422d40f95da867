// The textured demo in real clients: Blender 3.4 (Debian) imports the GLB and
// the OBJ with the images on the materials, and a headless-Chromium three.js
// render of the summer apple differs from the untextured one. Needs blender
// and chromium (scripts/install_deps.sh); a missing client fails the test.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/test_util.h"
#include "plantkit/data_formats/texture_image.h"

namespace plantkit {
namespace {

using testing::PlantkitExecutable;
using testing::RunCommand;
using testing::TempDir;

std::string Tool(const std::string& relative) {
  return std::string(PLANTKIT_SOURCE_DIR) + "/tools/" + relative;
}

bool HasProgram(const std::string& name) {
  return RunCommand("command -v " + name + " >/dev/null 2>&1").exit_code == 0;
}

// The demo written with textures and without, shared by the tests of this
// file: each CTest entry is its own process, so the outputs live in fixed
// folders of the build tree, rewritten under a lock when the plantkit
// executable is newer than them.
class TexturedClients : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string base = std::string(PLANTKIT_BINARY_DIR) + "/test_tmp";
    std::filesystem::create_directories(base);
    textured_ = base + "/clients_demo_textured";
    plain_ = base + "/clients_demo_plain";
    demo_output_.clear();
    demo_ok_ = Demo(textured_, "") && Demo(plain_, "--no-textures");
  }
  bool Demo(const std::string& dir, const std::string& flags) {
    const std::string exe = PlantkitExecutable();
    const std::string marker = dir + "/apple_summer.glb";
    const testing::CommandResult r = RunCommand(
        "flock '" + dir + ".lock' sh -c \"if [ ! -f '" + marker + "' ] || [ '" +
        exe + "' -nt '" + marker + "' ]; then rm -rf '" + dir +
        "' && mkdir -p '" + dir + "' && '" + exe + "' demo " + flags + " -o '" +
        dir + "' < /dev/null; fi\" 2>&1");
    demo_output_ += r.output;
    return r.exit_code == 0 && std::filesystem::exists(marker);
  }
  std::string textured_, plain_, demo_output_;
  bool demo_ok_ = false;
};

testing::CommandResult Blender(const std::string& model,
                               const std::string& render = "") {
  return RunCommand(
      "blender -b --factory-startup --python-exit-code 3 --python '" +
      Tool("blender/check_textured_import.py") + "' -- '" + model + "'" +
      (render.empty() ? "" : " --render '" + render + "'") + " 2>&1");
}

// The JSON line the Blender script prints.
std::string BlenderReport(const std::string& output) {
  const size_t at = output.find("PLANTKIT_BLENDER ");
  if (at == std::string::npos) return "";
  return output.substr(at, output.find('\n', at) - at);
}

TEST_F(TexturedClients, BlenderImportsTheGlbWithImagesOnTheMaterials) {
  ASSERT_TRUE(HasProgram("blender"))
      << "blender is not installed (scripts/install_deps.sh installs it)";
  ASSERT_TRUE(demo_ok_) << demo_output_;
  for (const char* name : {"apple_summer.glb", "branches.glb"}) {
    const testing::CommandResult r = Blender(textured_ + "/" + name);
    EXPECT_EQ(r.exit_code, 0) << name << "\n" << r.output;
    const std::string report = BlenderReport(r.output);
    EXPECT_NE(report.find("\"problems\": []"), std::string::npos) << report;
    // Every bark material of the tree carries its image.
    EXPECT_NE(report.find("\"bark_trunk\": [\"bark_trunk\""), std::string::npos)
        << report;
  }
  // The summer leaves are among the textured materials, with their image,
  // cut out by its alpha (glTF MASK).
  const testing::CommandResult r = Blender(textured_ + "/apple_summer.glb");
  const std::string summer = BlenderReport(r.output);
  EXPECT_NE(summer.find("\"organ_blade_mature_1\": ["), std::string::npos)
      << r.output;
  const size_t alpha = summer.find("\"alpha\": [");
  ASSERT_NE(alpha, std::string::npos) << summer;
  EXPECT_NE(summer.find("organ_blade_mature_1", alpha), std::string::npos)
      << summer;
  // The untextured model has no image at all (the script then fails).
  const testing::CommandResult plain = Blender(plain_ + "/branches.glb");
  EXPECT_EQ(plain.exit_code, 1) << plain.output;
  EXPECT_NE(BlenderReport(plain.output).find("\"textured\": 0"),
            std::string::npos)
      << plain.output;
}

TEST_F(TexturedClients, BlenderImportsTheObjWithItsMapKdImages) {
  ASSERT_TRUE(HasProgram("blender"))
      << "blender is not installed (scripts/install_deps.sh installs it)";
  ASSERT_TRUE(demo_ok_) << demo_output_;
  const std::string obj = textured_ + "/branches.obj";
  const testing::CommandResult r = Blender(obj);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const std::string report = BlenderReport(r.output);
  EXPECT_NE(report.find("\"problems\": []"), std::string::npos) << report;
  // The images the MTL names are the PNG files beside it.
  EXPECT_NE(report.find("branches_bark_trunk.png"), std::string::npos)
      << report;

  // Leaves through OBJ: map_Kd and map_d of a dressed young apple, the
  // blade's alpha wired to the BSDF's Alpha.
  const std::string dir = TempDir("clients_canopy_obj");
  const testing::CommandResult canopy = RunCommand(
      "'" + PlantkitExecutable() + "' canopy '" +
      testing::DataPath("digitizer/young_apple.txt") +
      "' --species apple --season summer -o '" + dir + "/summer.obj' 2>&1");
  ASSERT_EQ(canopy.exit_code, 0) << canopy.output;
  const testing::CommandResult leaves = Blender(dir + "/summer.obj");
  EXPECT_EQ(leaves.exit_code, 0) << leaves.output;
  const std::string leaf_report = BlenderReport(leaves.output);
  EXPECT_NE(leaf_report.find("\"organ_blade_mature_1\": [\"summer_organ_blade_"
                             "mature_1.png\""),
            std::string::npos)
      << leaf_report;
  const size_t alpha = leaf_report.find("\"alpha\": [");
  ASSERT_NE(alpha, std::string::npos) << leaf_report;
  EXPECT_NE(leaf_report.find("organ_blade_mature_1", alpha), std::string::npos)
      << leaf_report;
}

double MeanDifference(const TextureImage& a, const TextureImage& b) {
  double sum = 0;
  for (size_t i = 0; i < a.pixels.size(); ++i)
    sum += std::abs(int(a.pixels[i]) - int(b.pixels[i]));
  return sum / a.pixels.size();
}

// Fraction of pixels that are not the page background (a drawn plant).
double Covered(const TextureImage& im) {
  const std::uint8_t* bg = im.At(0, 0);
  size_t n = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const std::uint8_t* p = im.At(x, y);
      n += std::abs(p[0] - bg[0]) + std::abs(p[1] - bg[1]) +
               std::abs(p[2] - bg[2]) >
           12;
    }
  return double(n) / (im.width * im.height);
}

TEST_F(TexturedClients, ChromiumRenderOfTheTexturedDemoDiffersFromPlain) {
  ASSERT_TRUE(HasProgram("chromium"))
      << "chromium is not installed (scripts/install_deps.sh installs it)";
  ASSERT_TRUE(demo_ok_) << demo_output_;
  const std::string shots = TempDir("clients_renders");
  TextureImage images[2];
  const std::string dirs[2] = {textured_, plain_};
  for (int k = 0; k < 2; ++k) {
    const std::string png =
        shots + (k == 0 ? "/summer_textured.png" : "/summer_plain.png");
    const testing::CommandResult r =
        RunCommand("node '" + Tool("render_gltf.js") + "' '" + dirs[k] +
                   "/apple_summer.glb' '" + png + "' --size 512 2>&1");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    // three.js sees the images on the materials only in the textured file.
    if (k == 0)
      EXPECT_EQ(r.output.find("\"textured_materials\":0"), std::string::npos)
          << r.output;
    else
      EXPECT_NE(r.output.find("\"textured_materials\":0,\"images\":0"),
                std::string::npos)
          << r.output;
    ASSERT_TRUE(ReadImageFile(png, &images[k]).ok()) << png;
    ASSERT_EQ(images[k].width, 512);
    // A tree is drawn, not an empty page.
    EXPECT_GT(Covered(images[k]), 0.05) << png;
  }
  ASSERT_EQ(images[0].pixels.size(), images[1].pixels.size());
  // Same camera, same geometry: what differs is the images on it.
  EXPECT_GT(MeanDifference(images[0], images[1]), 2.0);
}

}  // namespace
}  // namespace plantkit
