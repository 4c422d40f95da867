#include "plantkit/fitting/fit_quality.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace plantkit {
namespace {

TEST(FitQualityTest, GoodFitCarriesNoWarning) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.2);
  std::vector<double> x, y, p;
  for (int i = 1; i <= 60; ++i) {
    const double truth = -0.05 * i * i + 3.0 * i + 2.0;
    x.push_back(i);
    p.push_back(truth);
    y.push_back(truth + noise(rng));
  }
  FitPooling pooling;
  pooling.axes = 12;
  pooling.orders = {0, 1};
  const FitQuality q = AssessFitQuality(x, y, p, 0.99, &pooling);
  EXPECT_FALSE(q.poor);
  EXPECT_TRUE(q.warnings.empty());
  EXPECT_GT(q.ef, 0.99);
  EXPECT_GT(q.runs_z, -2.0);
}

TEST(FitQualityTest, PoorPooledFitWarnsAndSuggestsGroup) {
  // A bell-shaped profile fitted by a constant: low EF, long runs.
  std::vector<double> x, y, p;
  for (int i = 1; i <= 40; ++i) {
    x.push_back(i);
    y.push_back(10.0 * std::exp(-0.5 * std::pow((i - 20) / 6.0, 2)));
  }
  double mean = 0;
  for (double v : y) mean += v / y.size();
  p.assign(y.size(), mean);
  FitPooling pooling;
  pooling.axes = 312;
  pooling.orders = {0, 1, 2, 3};
  const FitQuality q = AssessFitQuality(x, y, p, 0.0, &pooling);
  EXPECT_TRUE(q.poor);
  ASSERT_EQ(q.warnings.size(), 3u);
  EXPECT_NE(q.warnings[0].find("Poor fit"), std::string::npos);
  EXPECT_NE(q.warnings[1].find("Patterned residuals"), std::string::npos);
  EXPECT_LT(q.runs_z, -2.0);
  EXPECT_NE(q.warnings[2].find("312 axes of branch orders 0, 1, 2, 3"),
            std::string::npos)
      << q.warnings[2];
  EXPECT_NE(q.warnings[2].find("--group order"), std::string::npos);
}

TEST(FitQualityTest, PoolingOfTableCountsAxesAndOrders) {
  MeasurementTable t;
  t.columns = {"axis", "order", "rank", "len"};
  t.rows = {{"0", "0", "1", "2"},
            {"0", "0", "2", "2"},
            {"3", "2", "1", "1"},
            {"5", "1", "1", "1"}};
  const FitPooling p = PoolingOfTable(t, "");
  EXPECT_EQ(p.axes, 3);
  EXPECT_EQ(p.orders, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(p.Description(),
            "3 axes of branch orders 0, 1, 2 pooled into one law");
  MeasurementTable plain;
  plain.columns = {"rank", "len"};
  EXPECT_EQ(PoolingOfTable(plain, "").Description(), "");
}

}  // namespace
}  // namespace plantkit
