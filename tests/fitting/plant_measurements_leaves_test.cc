// Leaves measured from organ records (MeasureLeaves): ranks from the shoot
// top, values as recorded; the apple leaf-inclination law fitted back from
// leaves generated from it with noise lies within its confidence intervals.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "plantkit/fitting/curve_fit.h"
#include "plantkit/fitting/model.h"
#include "plantkit/fitting/plant_measurements.h"

namespace plantkit {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The seed's apple law: LI = 116.7 exp(-LP / 1.525) - 29.11 [deg].
double AppleLaw(double rank) { return 116.7 * std::exp(-rank / 1.525) - 29.11; }

// `shoots` shoots of `leaves` nodes, one leaf per node, inclination from the
// apple law by rank from the top (+ noise), length 5 + rank mm.
PlantGraph LeafyPlant(int shoots, int leaves, double noise_deg, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_deg);
  PlantGraph g;
  g.AddRoot({0, 0, 0});
  int trunk_top = g.AddNode(0, EdgeType::kSuccessor, {0, 0, 0.5});
  for (int s = 0; s < shoots; ++s) {
    int parent = trunk_top;
    for (int k = 0; k < leaves; ++k) {
      const int node = g.AddNode(
          parent, k == 0 ? EdgeType::kBranch : EdgeType::kSuccessor,
          {0.05 * (k + 1), 0.1 * s, 0.5 + 0.01 * k}, 0.0, BranchType::kShoot);
      const int rank = leaves - k;  // from the top
      Organ leaf;
      leaf.node = g.id_of(node);
      leaf.position = g.node(node).position;
      leaf.inclination = (AppleLaw(rank) + noise(rng)) * kPi / 180.0;
      leaf.length = 0.005 + 0.001 * rank;
      leaf.width = 0.5 * leaf.length;
      leaf.label = "L" + std::to_string(rank);
      g.AddOrgan(leaf);
      parent = node;
    }
  }
  return g;
}

TEST(MeasureLeaves, RanksFromTheShootTopAndRecordedValues) {
  const PlantGraph g = LeafyPlant(2, 6, 0.0, 1);
  PlantMeasurementOptions options;
  options.length_unit = 0.001;
  options.length_unit_name = "mm";
  MeasurementTable t;
  ASSERT_TRUE(MeasureLeaves(g, options, LeafQuantity::kLength, &t).ok());
  ASSERT_EQ(t.columns.back(), "leaf_length_mm");
  ASSERT_EQ(t.rows.size(), 12u);
  for (const auto& row : t.rows) {
    const int rank = std::stoi(row[6]);
    EXPECT_EQ(row[5], "L" + row[6]);
    EXPECT_NEAR(std::stod(row[7]), 5.0 + rank, 1e-9);
  }
  ASSERT_TRUE(MeasureLeaves(g, options, LeafQuantity::kInclination, &t).ok());
  for (const auto& row : t.rows) {
    EXPECT_NEAR(std::stod(row[7]), AppleLaw(std::stoi(row[6])), 1e-6);
  }
  // Shoots are told apart for grouped fits.
  EXPECT_NE(t.rows.front()[0], t.rows.back()[0]);
}

TEST(MeasureLeaves, InclinationFromTheTipWhenNotRecorded) {
  PlantGraph g;
  g.AddRoot({0, 0, 0});
  g.AddNode(0, EdgeType::kSuccessor, {0, 0, 1});
  Organ leaf;
  leaf.node = g.id_of(1);
  leaf.position = {0, 0, 1};
  leaf.tip = Eigen::Vector3d(1, 0, 1 + std::sqrt(3.0));  // 60 degrees up
  g.AddOrgan(leaf);
  MeasurementTable t;
  ASSERT_TRUE(MeasureLeaves(g, {}, LeafQuantity::kInclination, &t).ok());
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_NEAR(std::stod(t.rows[0][7]), 60.0, 1e-9);
  const Status s = MeasureLeaves(g, {}, LeafQuantity::kWidth, &t);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_EQ(s.message(),
            "plant: no leaf with a leaf_width_cm (were the leaves digitized?)");
}

TEST(MeasureLeaves, ExpDecayFitRecoversTheAppleLawWithinItsIntervals) {
  const PlantGraph g = LeafyPlant(30, 8, 2.0, 20261);
  MeasurementTable t;
  ASSERT_TRUE(MeasureLeaves(g, {}, LeafQuantity::kInclination, &t).ok());
  FitData data;
  ASSERT_TRUE(
      FitDataFromTable(t, "rank", "leaf_inclination_deg", "", &data).ok());
  const auto model = CreateModel("exp-decay");
  FitSummary fit;
  const Status s = FitCurve(*model, data, FitOptions(), &fit);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_TRUE(fit.converged);
  const double truth[] = {116.7, 1.525, -29.11};
  for (int k = 0; k < 3; ++k) {
    EXPECT_LE(fit.confidence_intervals[k].first, truth[k]) << k;
    EXPECT_GE(fit.confidence_intervals[k].second, truth[k]) << k;
  }
}

}  // namespace
}  // namespace plantkit
