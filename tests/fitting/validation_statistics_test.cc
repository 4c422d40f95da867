#include "plantkit/fitting/validation_statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

namespace plantkit {
namespace {

// Test vector of shared reference notes (fitting.md 1.3), computed there
// independently in Python: P = apple internode law at x = 1..10, O invented.
const std::vector<double> kPredicted = {4.468, 5.109, 5.630, 6.031, 6.312,
                                        6.473, 6.514, 6.435, 6.236, 5.917};
const std::vector<double> kObserved = {4.3, 5.1, 5.6, 6.4, 6.5,
                                       6.9, 6.6, 6.8, 6.1, 5.8};

TEST(ValidationStatisticsTest, HandComputedVector) {
  // The predictions are the law itself, not typed numbers.
  for (int x = 1; x <= 10; ++x)
    ASSERT_NEAR(-0.06 * x * x + 0.821 * x + 3.707, kPredicted[x - 1], 1e-12);
  ValidationStatistics s;
  ASSERT_TRUE(ComputeValidationStatistics(kObserved, kPredicted, &s).ok());
  const double kTol = 1e-10;  // the reference values carry 10 decimals
  EXPECT_EQ(s.n, 10);
  EXPECT_NEAR(s.mean_observed, 6.0100000000, kTol);
  EXPECT_NEAR(s.mean_predicted, 5.9125000000, kTol);
  EXPECT_NEAR(s.bias, -0.0975000000, kTol);
  EXPECT_NEAR(s.msd, 0.0555845000, kTol);
  EXPECT_NEAR(s.rmsd, 0.2357636528, kTol);
  EXPECT_NEAR(s.rrmse, 3.9228561204, kTol);
  EXPECT_NEAR(s.mae, 0.1895000000, kTol);
  EXPECT_NEAR(s.spe, 0.5558450000, kTol);
  EXPECT_NEAR(s.r, 0.9755071993, kTol);
  EXPECT_NEAR(s.r2, 0.9516142960, kTol);
  EXPECT_NEAR(s.sb, 0.0095062500, kTol);
  EXPECT_NEAR(s.sdsd, 0.0217048920, kTol);
  EXPECT_NEAR(s.lcs, 0.0243733580, kTol);
  EXPECT_NEAR(s.slope, 1.2016366768, kTol);
  EXPECT_NEAR(s.nu, 0.0164226520, kTol);
  EXPECT_NEAR(s.lc, 0.0296555980, kTol);
  EXPECT_NEAR(s.ef, 0.9093090227, kTol);
  EXPECT_NEAR(s.d, 0.9721671767, kTol);
  // Exact sums computed by hand from the differences e = P - O:
  // sum e = -0.975, sum e^2 = 0.555845, sum |e| = 1.895.
  EXPECT_NEAR(s.bias, -0.975 / 10, 1e-15);
  EXPECT_NEAR(s.msd, 0.555845 / 10, 1e-15);
  EXPECT_NEAR(s.mae, 1.895 / 10, 1e-15);
  // Both decompositions add up to MSD.
  EXPECT_NEAR(s.sb + s.sdsd + s.lcs, s.msd, 1e-15);
  EXPECT_NEAR(s.sb + s.nu + s.lc, s.msd, 1e-15);
  ASSERT_EQ(s.squared_errors.size(), 10u);
  EXPECT_NEAR(s.squared_errors[0], 0.168 * 0.168, 1e-15);
}

TEST(ValidationStatisticsTest, DecompositionsAddUpOnRandomData) {
  std::vector<double> o, p;
  unsigned state = 7;
  auto next = [&] {
    state = state * 1103515245u + 12345u;
    return (state >> 8) / double(1 << 24);
  };
  for (int i = 0; i < 200; ++i) {
    o.push_back(10 * next());
    p.push_back(0.7 * o.back() + 2.0 + next());
  }
  ValidationStatistics s;
  ASSERT_TRUE(ComputeValidationStatistics(o, p, &s).ok());
  EXPECT_NEAR(s.sb + s.sdsd + s.lcs, s.msd, 1e-12 * s.msd);
  EXPECT_NEAR(s.sb + s.nu + s.lc, s.msd, 1e-12 * s.msd);
  EXPECT_GT(s.nu, 0.0);
}

TEST(ValidationStatisticsTest, PerfectAgreement) {
  ValidationStatistics s;
  ASSERT_TRUE(ComputeValidationStatistics({1, 2, 3}, {1, 2, 3}, &s).ok());
  EXPECT_EQ(s.msd, 0.0);
  EXPECT_EQ(s.ef, 1.0);
  EXPECT_EQ(s.d, 1.0);
  EXPECT_DOUBLE_EQ(s.r, 1.0);
  EXPECT_DOUBLE_EQ(s.slope, 1.0);
}

TEST(ValidationStatisticsTest, ConstantObservationsGiveNanWithReason) {
  ValidationStatistics s;
  ASSERT_TRUE(ComputeValidationStatistics({2, 2, 2}, {1, 2, 3}, &s).ok());
  EXPECT_TRUE(std::isnan(s.ef));
  EXPECT_TRUE(std::isnan(s.r));
  EXPECT_NE(s.notes.find("constant"), std::string::npos);
  EXPECT_NEAR(s.sb + s.sdsd + s.lcs, s.msd, 1e-15);
  EXPECT_NEAR(s.sb + s.nu + s.lc, s.msd, 1e-15);
  const auto j = nlohmann::json::parse(s.ToJson());
  EXPECT_TRUE(j["ef"].is_null());
}

TEST(ValidationStatisticsTest, BadInput) {
  ValidationStatistics s;
  EXPECT_FALSE(ComputeValidationStatistics({1, 2}, {1}, &s).ok());
  EXPECT_FALSE(ComputeValidationStatistics({1}, {1}, &s).ok());
  EXPECT_FALSE(ComputeValidationStatistics({1, NAN}, {1, 2}, &s).ok());
}

TEST(ValidationStatisticsTest, JsonHasTheDocumentedKeys) {
  ValidationStatistics s;
  ASSERT_TRUE(ComputeValidationStatistics(kObserved, kPredicted, &s).ok());
  const auto j = nlohmann::json::parse(s.ToJson());
  for (const char* k : {"n", "bias", "msd", "rmsd", "rrmse", "spe", "mae", "ef",
                        "d", "r", "r2", "sb", "sdsd", "lcs", "nu", "lc"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_DOUBLE_EQ(j["bias"].get<double>(), s.bias);
  EXPECT_NE(s.Report().find("over-predicts"), std::string::npos);
}

}  // namespace
}  // namespace plantkit
