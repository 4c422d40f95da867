#include "plantkit/reconstruct/read_plant.h"

#include <gtest/gtest.h>

#include <fstream>

#include "common/test_util.h"
#include "plantkit/data_formats/mtg.h"
#include "plantkit/data_formats/plant_graph_json.h"
#include "plantkit/data_formats/ply_skeleton.h"

namespace plantkit {
namespace {

TEST(ReadPlant, SamePlantFromDigitizerJsonAndPly) {
  PlantGraph from_txt;
  ReadPlantSummary summary;
  Status s = ReadPlant(testing::DataPath("digitizer/young_apple.txt"),
                       ReadPlantOptions(), &from_txt, &summary);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(summary.format, "digitizer");
  ASSERT_EQ(from_txt.size(), 20);

  const std::string dir = testing::TempDir("read_plant");
  ASSERT_TRUE(WritePlantGraphJson(dir + "/p.JSON", from_txt).ok());
  ASSERT_TRUE(WritePlySkeleton(dir + "/p.ply", from_txt).ok());
  for (const std::string name : {"p.JSON", "p.ply"}) {
    PlantGraph g;
    s = ReadPlant(dir + "/" + name, ReadPlantOptions(), &g, &summary);
    ASSERT_TRUE(s.ok()) << s.ToString();
    ASSERT_EQ(g.size(), from_txt.size()) << name;
    for (int i = 0; i < g.size(); ++i) {
      EXPECT_EQ(g.node(i).parent, from_txt.node(i).parent);
      EXPECT_EQ(g.node(i).edge, from_txt.node(i).edge);
      EXPECT_EQ(g.node(i).branch_type, from_txt.node(i).branch_type);
      EXPECT_EQ(g.node(i).position, from_txt.node(i).position);
    }
  }
  EXPECT_EQ(summary.format, "ply_skeleton");
}

TEST(ReadPlant, MtgDispatch) {
  PlantGraph from_txt;
  ASSERT_TRUE(ReadPlant(testing::DataPath("digitizer/young_apple.txt"),
                        ReadPlantOptions(), &from_txt)
                  .ok());
  const std::string path = testing::TempDir("read_plant_mtg") + "/p.mtg";
  ASSERT_TRUE(WriteMtg(path, from_txt).ok());
  PlantGraph g;
  ReadPlantSummary summary;
  Status s = ReadPlant(path, ReadPlantOptions(), &g, &summary);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(summary.format, "mtg");
  EXPECT_EQ(summary.mtg.nodes, 20);
  EXPECT_EQ(g.size(), 20);
  EXPECT_EQ(g.Axes().size(), 5u);
  EXPECT_NEAR(g.TotalLength(), from_txt.TotalLength(), 1e-5);
}

TEST(ReadPlant, UnknownExtensionNamesTheFile) {
  PlantGraph g;
  Status s = ReadPlant("/data/tree.xyz", ReadPlantOptions(), &g);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_EQ(s.message(),
            "/data/tree.xyz: unknown plant file extension '.xyz' (expected "
            ".txt, .mtg, .json, .ply, .svg, .sketch.json, .csv (HydroShoot))");
  s = ReadPlant("/data/tree", ReadPlantOptions(), &g);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("'(none)'"), std::string::npos);
}

TEST(ReadPlant, BadOptionsNameTheField) {
  ReadPlantOptions options;
  options.regulation.insertion_tolerance = 0;
  PlantGraph g;
  Status s =
      ReadPlant(testing::DataPath("digitizer/young_apple.txt"), options, &g);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("regulation.insertion_tolerance"),
            std::string::npos);
}

TEST(ReadPlant, DigitizerErrorNamesFileAndLine) {
  const std::string path = testing::TempDir("read_plant_bad") + "/plant.txt";
  {
    std::ofstream out(path);
    out << "# units: cm\n0 0 0\n0 0 10\n0 0\n";
  }
  PlantGraph g;
  Status s = ReadPlant(path, ReadPlantOptions(), &g);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_EQ(s.message(), path + ":4: expected 3 or 6 numbers, got 2");
}

}  // namespace
}  // namespace plantkit
