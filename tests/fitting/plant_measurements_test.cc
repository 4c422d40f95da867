#include "plantkit/fitting/plant_measurements.h"

#include <gtest/gtest.h>

namespace plantkit {
namespace {

// Trunk of 4 internodes straight up (lengths 0.10, 0.20, 0.30, 0.40 m) and a
// branch of 2 internodes (0.05, 0.03 m along x) borne by the second node.
PlantGraph SmallTree() {
  PlantGraph g;
  int n = g.AddRoot({0, 0, 0});
  double z = 0;
  int second = -1;
  for (double len : {0.10, 0.20, 0.30, 0.40}) {
    z += len;
    n = g.AddNode(n, EdgeType::kSuccessor, {0, 0, z});
    if (second < 0) second = n;
  }
  int b = g.AddNode(second, EdgeType::kBranch, {0.05, 0, 0.10}, 0.0,
                    BranchType::kShoot);
  b = g.AddNode(b, EdgeType::kSuccessor, {0.08, 0, 0.10}, 0.0,
                BranchType::kShoot);
  g.mutable_node(b).features["leaf_inclination_deg"] = "35.5";
  g.mutable_node(b).label = "E2";
  return g;
}

TEST(PlantMeasurementsTest, InternodeLengthsByRankFromTop) {
  const PlantGraph g = SmallTree();
  MeasurementTable t;
  ASSERT_TRUE(MeasureInternodeLengths(g, PlantMeasurementOptions(), &t).ok());
  ASSERT_EQ(t.columns.back(), "internode_length_cm");
  ASSERT_EQ(t.num_rows(), 6);
  std::vector<double> rank, len;
  ASSERT_TRUE(t.NumericColumn("rank", &rank).ok());
  ASSERT_TRUE(t.NumericColumn("internode_length_cm", &len).ok());
  // Trunk rows first (base to tip): the top internode (0.40 m) has rank 1.
  EXPECT_EQ(rank[3], 1);
  EXPECT_NEAR(len[3], 40.0, 1e-9);
  EXPECT_EQ(rank[0], 4);
  EXPECT_NEAR(len[0], 10.0, 1e-9);
  // Branch: 5 cm to the bearing node, then 3 cm; tip rank 1.
  EXPECT_NEAR(len[4], 5.0, 1e-9);
  EXPECT_EQ(rank[4], 2);
  EXPECT_NEAR(len[5], 3.0, 1e-9);
  EXPECT_EQ(rank[5], 1);
  EXPECT_EQ(t.rows[5][4], "E2");
}

TEST(PlantMeasurementsTest, SelectionByOrderAndType) {
  const PlantGraph g = SmallTree();
  PlantMeasurementOptions o;
  o.branch_order = 1;
  MeasurementTable t;
  ASSERT_TRUE(MeasureInternodeLengths(g, o, &t).ok());
  EXPECT_EQ(t.num_rows(), 2);
  EXPECT_EQ(t.rows[0][2], "shoot");
  o.branch_order = -1;
  o.branch_type = "trunk";
  ASSERT_TRUE(MeasureInternodeLengths(g, o, &t).ok());
  EXPECT_EQ(t.num_rows(), 4);
  o.branch_type = "no_such_type";
  EXPECT_FALSE(MeasureInternodeLengths(g, o, &t).ok());
  o.branch_type.clear();
  o.branch_order = 5;
  const Status st = MeasureInternodeLengths(g, o, &t);
  EXPECT_EQ(st.code(), StatusCode::kInvalidInput);
  EXPECT_NE(st.message().find("order 5"), std::string::npos);
}

TEST(PlantMeasurementsTest, LeafInclinations) {
  PlantGraph g = SmallTree();
  MeasurementTable t;
  ASSERT_TRUE(MeasureLeafInclinations(g, PlantMeasurementOptions(), &t).ok());
  ASSERT_EQ(t.num_rows(), 1);
  EXPECT_EQ(t.rows[0][5], "1");
  EXPECT_EQ(t.rows[0][6], "35.5");
  PlantMeasurementOptions o;
  o.leaf_inclination_feature = "Inc";
  const Status st = MeasureLeafInclinations(g, o, &t);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("Inc"), std::string::npos);
  g.mutable_node(6).features["leaf_inclination_deg"] = "steep";
  EXPECT_FALSE(MeasureLeafInclinations(g, PlantMeasurementOptions(), &t).ok());
  EXPECT_FALSE(
      MeasureInternodeLengths(PlantGraph(), PlantMeasurementOptions(), &t)
          .ok());
}

}  // namespace
}  // namespace plantkit
