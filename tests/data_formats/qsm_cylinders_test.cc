#include "plantkit/data_formats/qsm_cylinders.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/test_util.h"

namespace plantkit {
namespace {

// A Y: a 2 m stem in two cylinders and one branch at its middle.
PlantGraph SmallTree() {
  PlantGraph g;
  g.AddRoot(Eigen::Vector3d(0, 0, 0), 0.10);
  const int a = g.AddNode(0, EdgeType::kSuccessor, {0, 0, 1}, 0.08);
  g.AddNode(a, EdgeType::kSuccessor, {0, 0, 2}, 0.05);
  g.AddNode(a, EdgeType::kBranch, {1, 0, 2}, 0.02, BranchType::kMainBranch);
  return g;
}

TEST(QsmCylindersTest, TreeQsmTextRoundTripKeepsTopologyAndVolume) {
  const PlantGraph g = SmallTree();
  const std::vector<QsmCylinder> c =
      CylindersFromPlantGraph(g, Eigen::Vector3d(100, 200, 0));
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].parent, -1);
  EXPECT_EQ(c[0].extension, 1);
  EXPECT_EQ(c[1].parent, 0);
  EXPECT_EQ(c[2].parent, 0);
  EXPECT_EQ(c[2].order, 1);
  EXPECT_EQ(c[2].position_in_branch, 0);
  EXPECT_EQ(c[0].start, Eigen::Vector3d(100, 200, 0));
  // Volume-preserving radius: pi r^2 l equals the frustum's volume.
  EXPECT_NEAR(M_PI * c[0].radius * c[0].radius,
              M_PI / 3 * (0.01 + 0.008 + 0.0064), 1e-12);
  const std::string path = testing::TempDir("qsm") + "/cylinder_y.txt";
  ASSERT_TRUE(WriteTreeQsmCylinders(path, c).ok());
  std::vector<QsmCylinder> back;
  Status s = ReadQsmCylinders(path, &back);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[1].parent, 0);
  EXPECT_EQ(back[0].extension, 1);
  EXPECT_EQ(back[2].branch, c[2].branch);
  PlantGraph g2;
  ASSERT_TRUE(PlantGraphFromCylinders(back, &g2).ok());
  ASSERT_EQ(g2.size(), 4);
  EXPECT_NEAR((g2.node(3).position - Eigen::Vector3d(101, 200, 2)).norm(), 0,
              1e-6);
  EXPECT_EQ(g2.Axes().size(), 2u);
  const QsmFigures f = ComputeQsmFigures(back);
  EXPECT_NEAR(f.length, 2 + std::sqrt(2.0), 1e-5);
  ASSERT_TRUE(f.has_dbh);
  EXPECT_NEAR(f.dbh, 2 * back[1].radius, 1e-12);  // stem cylinder at 1.3 m
}

TEST(QsmCylindersTest, SimpleForestCsvFixture) {
  std::vector<QsmCylinder> c;
  Status s = ReadQsmCylinders(
      testing::DataPath("clouds/rtwig_gymnocladus_SimpleForest_QSM.csv"), &c);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(c.size(), 1149u);
  const QsmFigures f = ComputeQsmFigures(c);
  EXPECT_NEAR(f.volume, 0.0300, 0.0005);  // the fixture README's figures
  EXPECT_NEAR(f.length, 31.4, 0.05);
  EXPECT_NEAR(f.dbh, 0.0786, 0.0005);
  PlantGraph g;
  ASSERT_TRUE(PlantGraphFromCylinders(c, &g).ok());
  EXPECT_EQ(g.size(), 1150);
}

// TreeQSM 2.3 text, as aRchi ships it (Tree_1_TreeQSM.txt, no header):
// radius, length, start, axis, parent, extension, added, UnmodRadius, branch,
// BranchOrder, PositionInBranch. Read with the 2.4 column order its
// UnmodRadius was taken for a branch order and the table refused.
TEST(QsmCylindersTest, TreeQsm23ColumnOrderIsRead) {
  const std::string text =
      "0.2469613\t1.0\t0\t0\t0\t0\t0\t1\t0\t2\t0\t0.2469613\t1\t0\t1\n"
      "0.2\t1.0\t0\t0\t1\t0\t0\t1\t1\t0\t0\t0.2\t1\t0\t2\n"
      "0.05\t1.0\t0\t0\t1\t1\t0\t0\t1\t0\t1\t0.0512\t2\t1\t1\n";
  std::vector<QsmCylinder> c;
  Status s = ParseQsmCylinders(text, "Tree_1_TreeQSM.txt", &c);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].parent, -1);
  EXPECT_EQ(c[0].extension, 1);
  EXPECT_EQ(c[1].parent, 0);
  EXPECT_EQ(c[2].parent, 0);
  EXPECT_EQ(c[0].branch, 0);
  EXPECT_EQ(c[2].branch, 1);
  EXPECT_EQ(c[1].order, 0);
  EXPECT_EQ(c[2].order, 1);
  EXPECT_EQ(c[1].position_in_branch, 1);
  EXPECT_DOUBLE_EQ(c[2].radius, 0.05);  // the radius, not UnmodRadius
  const QsmFigures f = ComputeQsmFigures(c);
  ASSERT_TRUE(f.has_dbh);
  EXPECT_DOUBLE_EQ(f.dbh, 0.4);  // the second stem cylinder spans 1.3 m
  PlantGraph g;
  ASSERT_TRUE(PlantGraphFromCylinders(c, &g).ok());
  EXPECT_EQ(g.size(), 4);
  // A later row in another layout names its line.
  s = ParseQsmCylinders(text + "0.1 1 0 0 0 0 0 1 1 0 1 0 1 0\n",
                        "Tree_1_TreeQSM.txt", &c);
  EXPECT_NE(s.message().find("Tree_1_TreeQSM.txt:4: expected 15 numbers"),
            std::string::npos)
      << s.message();
}

TEST(QsmCylindersTest, BadTablesNameFileAndLine) {
  std::vector<QsmCylinder> c;
  Status s =
      ParseQsmCylinders("radius (m)\tlength (m)\n0.1 1 0 0 0\n", "q.txt", &c);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("q.txt:2: expected 14 to 17 numbers"),
            std::string::npos)
      << s.message();
  s = ParseQsmCylinders("0.1 1 0 0 0 0 0 1 5 0 1 0 1 0\n", "q.txt", &c);
  EXPECT_NE(s.message().find("out of range"), std::string::npos) << s.message();
  s = ParseQsmCylinders("0.1 1 0 0 0 0 0 1 0 0 1 0 1.5 0\n", "q.txt", &c);
  EXPECT_NE(s.message().find("q.txt:1:"), std::string::npos) << s.message();
  s = ParseQsmCylinders("ID,parentID,startX,startY,startZ,endX,endY,endZ\n",
                        "q.csv", &c);
  EXPECT_NE(s.message().find("missing column 'radius'"), std::string::npos)
      << s.message();
  s = ParseQsmCylinders(
      "ID,parentID,startX,startY,startZ,endX,endY,endZ,radius\n0,7,0,0,0,0,0,1,"
      "0.1\n",
      "q.csv", &c);
  EXPECT_NE(s.message().find("parentID 7 not found"), std::string::npos)
      << s.message();
  // Two parentless cylinders: the second is not part of the tree.
  ASSERT_TRUE(ParseQsmCylinders("0.1 1 0 0 0 0 0 1 0 0 1 0 1 0\n"
                                "0.1 1 5 0 0 0 0 1 0 0 2 0 1 0\n",
                                "q.txt", &c)
                  .ok());
  PlantGraph g;
  s = PlantGraphFromCylinders(c, &g);
  EXPECT_NE(s.message().find("not connected"), std::string::npos)
      << s.message();
}

}  // namespace
}  // namespace plantkit
