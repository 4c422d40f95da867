// End to end: the law `plantkit fit --species` writes is the law `plantkit
// mesh --segment allometric` segments with.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "common/test_util.h"
#include "plantkit/data_formats/plant_graph_json.h"
#include "plantkit/data_formats/species.h"
#include "plantkit/pipeline/plant_model.h"
#include "plantkit/reconstruct/read_plant.h"

namespace plantkit {
namespace {

using testing::CommandResult;
using testing::DataPath;
using testing::PlantkitExecutable;
using testing::RunCommand;
using testing::TempDir;

nlohmann::json LastJsonLine(const std::string& output) {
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

// The internodes the library makes of the young apple with this species.
int LibraryInternodes(const std::string& species_path) {
  Species species;
  EXPECT_TRUE(ReadSpecies(species_path, &species).ok());
  PlantModelOptions o;
  EXPECT_TRUE(PlantModelOptionsFromSpecies(species, species_path, &o).ok());
  o.segment = true;
  o.segmentation.mode = SegmentationMode::kAllometric;
  PlantGraph plant;
  EXPECT_TRUE(ReadPlant(DataPath("digitizer/young_apple.txt"),
                        ReadPlantOptions(), &plant)
                  .ok());
  PlantModel model;
  PlantModelSummary summary;
  EXPECT_TRUE(BuildPlantModel(plant, species, o, &model, &summary).ok());
  int n = 0;
  for (const AxisSegmentation& a : summary.segmentation.axes) n += a.internodes;
  return n;
}

TEST(FitThenMesh, TheFittedLawSegmentsTheNextPlant) {
  const std::string dir = TempDir("fit_then_mesh");
  const std::string species = dir + "/apple.json";
  const std::string exe = "'" + PlantkitExecutable() + "'";
  const CommandResult fit =
      RunCommand(exe + " fit '" + DataPath("mtg/agraf.mtg") + "' -o '" + dir +
                 "/fit.json' --model quadratic --species '" + species + "'");
  ASSERT_EQ(fit.exit_code, 0) << fit.output;

  const std::string apple = DataPath("digitizer/young_apple.txt");
  const CommandResult fitted = RunCommand(
      exe + " mesh '" + apple + "' -o '" + dir +
      "/a.glb' --segment allometric --json --species '" + species + "'");
  ASSERT_EQ(fitted.exit_code, 0) << fitted.output;
  const CommandResult seed =
      RunCommand(exe + " mesh '" + apple + "' -o '" + dir +
                 "/b.glb' --segment allometric --json");
  ASSERT_EQ(seed.exit_code, 0) << seed.output;
  const nlohmann::json a = LastJsonLine(fitted.output);
  const nlohmann::json b = LastJsonLine(seed.output);
  ASSERT_TRUE(a.is_object() && b.is_object()) << fitted.output << seed.output;
  EXPECT_EQ(a["segment"], "allometric");
  // agraf's internodes are short (about 1 cm against the seed's 4-6 cm), so
  // the fitted law makes many more internodes than the seed's.
  EXPECT_GT(a["internodes"].get<int>(), 2 * b["internodes"].get<int>());
  EXPECT_EQ(a["internodes"].get<int>(), LibraryInternodes(species));

  // Edit the law in the file: the internodes follow.
  Species s;
  ASSERT_TRUE(ReadSpecies(species, &s).ok());
  Law linear;
  ASSERT_TRUE(
      MakeLaw("linear", {"a", "b"}, {5.0, 0.0}, "rank", "cm", "test", &linear)
          .ok());
  s.laws[kInternodeLengthLaw] = linear;
  s.segmentation.mode = "allometric";  // now the file asks for it
  ASSERT_TRUE(WriteSpecies(species, s).ok());
  const CommandResult edited =
      RunCommand(exe + " mesh '" + apple + "' -o '" + dir +
                 "/c.glb' --json --species '" + species + "'");
  ASSERT_EQ(edited.exit_code, 0) << edited.output;
  const nlohmann::json c = LastJsonLine(edited.output);
  EXPECT_EQ(c["segment"], "allometric");
  EXPECT_EQ(c["internodes"].get<int>(), LibraryInternodes(species));
  EXPECT_NE(c["internodes"], a["internodes"]);
  EXPECT_NE(c["internodes"], b["internodes"]);

  // A law that is not a length is refused, naming the file and the field.
  std::ofstream(dir + "/deg.json") << R"({"version": 2, "laws": {
    "internode_length": {"model": "linear", "params": {"a": 1, "b": 2},
    "y_unit": "deg"}}})";
  const CommandResult bad = RunCommand(
      exe + " mesh '" + apple + "' -o '" + dir +
      "/d.glb' --segment allometric --species '" + dir + "/deg.json'");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("deg.json: /laws/internode_length/y_unit"),
            std::string::npos)
      << bad.output;
}

}  // namespace
}  // namespace plantkit
