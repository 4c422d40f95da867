// CompareLeaves: a modelled plant against the digitized one, leaf by leaf
// (matched by axis and rank from the axis top), with statistics computed
// here by hand for a known offset.
#include "plantkit/fitting/leaf_comparison.h"

#include <gtest/gtest.h>

#include <cmath>

namespace plantkit {
namespace {

constexpr double kPi = 3.14159265358979323846;

// `shoots` shoots of `leaves` leaves; inclination 10 + 5 rank + shift [deg],
// length (20 + rank) mm * scale. `skip_bottom` leaves out the lowest leaf of
// shoot 0 (ranks count from the top, so the others keep theirs).
PlantGraph Plant(int shoots,
                 int leaves,
                 double shift_deg,
                 double scale,
                 bool skip_bottom = false) {
  PlantGraph g;
  g.AddRoot({0, 0, 0});
  const int trunk = g.AddNode(0, EdgeType::kSuccessor, {0, 0, 0.5});
  for (int s = 0; s < shoots; ++s) {
    int parent = trunk;
    for (int k = 0; k < leaves; ++k) {
      const int node =
          g.AddNode(parent, k == 0 ? EdgeType::kBranch : EdgeType::kSuccessor,
                    {0.05 * (k + 1), 0.1 * s, 0.5}, 0.0, BranchType::kShoot);
      parent = node;
      const int rank = leaves - k;
      if (skip_bottom && s == 0 && rank == leaves) continue;
      Organ leaf;
      leaf.node = g.id_of(node);
      leaf.position = g.node(node).position;
      leaf.inclination = (10.0 + 5.0 * rank + shift_deg) * kPi / 180.0;
      leaf.length = (0.020 + 0.001 * rank) * scale;
      g.AddOrgan(leaf);
    }
  }
  return g;
}

TEST(CompareLeaves, KnownOffsetGivesItsBiasAndRmsd) {
  const PlantGraph digitized = Plant(3, 6, 0.0, 1.0);
  const PlantGraph modelled = Plant(3, 6, 4.0, 1.1);
  LeafComparison c;
  ASSERT_TRUE(CompareLeaves(modelled, digitized, &c).ok());
  EXPECT_EQ(c.inclination.pairs.size(), 18u);
  EXPECT_EQ(c.inclination.digitized_leaves, 18);
  // Every modelled inclination is 4 deg higher: Bias 4, RMSD 4, all of MSD
  // in the squared bias.
  EXPECT_NEAR(c.inclination.statistics.bias, 4.0, 1e-9);
  EXPECT_NEAR(c.inclination.statistics.rmsd, 4.0, 1e-9);
  EXPECT_NEAR(c.inclination.statistics.sb, 16.0, 1e-9);
  EXPECT_NEAR(c.inclination.statistics.sdsd, 0.0, 1e-9);
  // Lengths 10 % longer: bias = 0.1 * mean length, by hand.
  double mean = 0.0;
  for (int rank = 1; rank <= 6; ++rank) mean += 0.020 + 0.001 * rank;
  mean /= 6.0;
  EXPECT_NEAR(c.length.statistics.bias, 0.1 * mean, 1e-12);
  EXPECT_EQ(c.length.name, "leaf_length_m");
  EXPECT_NE(c.Report().find("18 leaves matched by axis and rank"),
            std::string::npos);
}

TEST(CompareLeaves, MatchesByAxisAndRankOnly) {
  const PlantGraph digitized = Plant(2, 5, 0.0, 1.0);
  // The model lacks the lowest leaf of shoot 0 and has one shoot more.
  const PlantGraph modelled = Plant(3, 5, 0.0, 1.0, /*skip_bottom=*/true);
  LeafComparison c;
  ASSERT_TRUE(CompareLeaves(modelled, digitized, &c).ok());
  EXPECT_EQ(c.inclination.digitized_leaves, 10);
  EXPECT_EQ(c.inclination.modelled_leaves, 14);
  EXPECT_EQ(c.inclination.pairs.size(), 9u);
  for (const LeafPair& p : c.inclination.pairs) {
    EXPECT_NE(p.axis, 3) << "axis 3 (the third shoot) is only in the model";
    EXPECT_DOUBLE_EQ(p.digitized, p.modelled);
  }
  EXPECT_NEAR(c.inclination.statistics.rmsd, 0.0, 1e-12);
}

TEST(CompareLeaves, PlantsWithoutLeavesAreBadInput) {
  PlantGraph bare;
  bare.AddRoot({0, 0, 0});
  bare.AddNode(0, EdgeType::kSuccessor, {0, 0, 1});
  LeafComparison c;
  Status s = CompareLeaves(bare, Plant(1, 3, 0, 1), &c);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_EQ(s.message(),
            "the modelled plant has no leaf with a leaf_inclination_deg");
  s = CompareLeaves(bare, bare, &c);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_EQ(s.message(),
            "neither plant has leaves (were they digitized / modelled?)");
}

}  // namespace
}  // namespace plantkit
