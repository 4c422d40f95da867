// Repeated integer x (ranks) are collapsed into weighted means in the same
// pass that checks the input: the fit equals the least-squares solution of
// the full data whatever the order and sign of the ranks, and a value that
// is not finite is still reported with its observation number.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>

#include "plantkit/fitting/curve_fit.h"
#include "plantkit/fitting/model.h"

namespace plantkit {
namespace {

// Weighted least squares of the full data in long double (Householder QR),
// with its residual sum of squares.
std::vector<double> ExactSolution(const Model& m,
                                  const FitData& d,
                                  double* rss) {
  using Mat = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  using Vec = Eigen::Matrix<long double, Eigen::Dynamic, 1>;
  const int n = static_cast<int>(d.y.size()), p = m.NumParameters();
  Mat a(n, p);
  Vec b(n);
  std::vector<double> zero(p, 0.0), grad(p);
  for (int i = 0; i < n; ++i) {
    m.Evaluate(&d.x[i], zero.data(), grad.data());
    const long double w =
        d.weights.empty() ? 1.0L : std::sqrt((long double)d.weights[i]);
    for (int k = 0; k < p; ++k) a(i, k) = w * grad[k];
    b(i) = w * d.y[i];
  }
  const Vec x = a.colPivHouseholderQr().solve(b);
  *rss = static_cast<double>((a * x - b).squaredNorm());
  std::vector<double> out(p);
  for (int k = 0; k < p; ++k) out[k] = static_cast<double>(x(k));
  return out;
}

enum class Order { kAscending, kDescending, kShuffled, kNegative, kGaps };

// n observations of a quadratic on 15 ranks in the given order.
FitData Ranks(Order order, int n, bool weighted, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.3);
  FitData d;
  for (int i = 0; i < n; ++i) {
    const int k = i % 15;
    double x = 0.0;
    switch (order) {
      case Order::kAscending:
        x = 1 + k;
        break;
      case Order::kDescending:  // the table grows downwards
        x = 15 - k;
        break;
      case Order::kShuffled:
        x = 1 + static_cast<int>(rng() % 15);
        break;
      case Order::kNegative:
        x = -7 + static_cast<int>(rng() % 15);
        break;
      case Order::kGaps:  // 15 ranks spread over 141 values
        x = -70 + 10 * static_cast<int>(rng() % 15);
        break;
    }
    d.x.push_back(x);
    d.y.push_back(-0.06 * x * x + 0.821 * x + 3.707 + noise(rng));
    if (weighted) d.weights.push_back(0.5 + (i % 7) * 0.25);
  }
  return d;
}

TEST(CurveFitRanks, CollapsedFitEqualsFullLeastSquares) {
  auto m = CreateModel("quadratic");
  for (Order order : {Order::kAscending, Order::kDescending, Order::kShuffled,
                      Order::kNegative, Order::kGaps}) {
    for (bool weighted : {false, true}) {
      for (int n : {8, 31, 300, 5000}) {
        SCOPED_TRACE("order " + std::to_string(static_cast<int>(order)) +
                     (weighted ? " weighted" : "") + " n=" + std::to_string(n));
        const FitData d = Ranks(order, n, weighted, 11 + n);
        FitSummary s;
        ASSERT_TRUE(FitCurve(*m, d, FitOptions(), &s).ok());
        double rss = 0.0;
        const std::vector<double> exact = ExactSolution(*m, d, &rss);
        // Fewer than 8 points or too few repeats are fitted point by point;
        // the solution is the same either way.
        for (size_t k = 0; k < exact.size(); ++k)
          EXPECT_NEAR(s.parameters[k], exact[k], 1e-10 * std::abs(exact[k]));
        EXPECT_NEAR(s.rss, rss, 1e-9 * rss);
        EXPECT_EQ(s.n, n);
        EXPECT_EQ(s.dof, n - 3);
      }
    }
  }
}

TEST(CurveFitRanks, RanksThatCannotCollapseFitPointByPoint) {
  auto m = CreateModel("quadratic");
  std::vector<FitData> cases;
  // A fraction in the last observation (after many blocks of ranks).
  cases.push_back(Ranks(Order::kAscending, 3000, false, 1));
  cases.back().x.back() += 0.5;
  // Ranks spanning more than half the number of observations.
  cases.push_back(Ranks(Order::kAscending, 3000, true, 2));
  cases.back().x[1700] = 4000;
  // A fraction in the first observation.
  cases.push_back(Ranks(Order::kShuffled, 3000, false, 3));
  cases.back().x[0] += 0.25;
  for (size_t c = 0; c < cases.size(); ++c) {
    SCOPED_TRACE("case " + std::to_string(c));
    FitSummary s;
    ASSERT_TRUE(FitCurve(*m, cases[c], FitOptions(), &s).ok());
    double rss = 0.0;
    const std::vector<double> exact = ExactSolution(*m, cases[c], &rss);
    for (size_t k = 0; k < exact.size(); ++k)
      EXPECT_NEAR(s.parameters[k], exact[k], 1e-10 * std::abs(exact[k]));
  }
}

TEST(CurveFitRanks, ValuesThatAreNotFiniteAreNamedByObservation) {
  auto m = CreateModel("quadratic");
  // First observation of a rank, one in the middle of a block, the last.
  for (int at : {2, 1500, 2999}) {
    for (double bad : {NAN, INFINITY, -INFINITY}) {
      const std::string obs = "observation " + std::to_string(at + 1) + ": ";
      FitSummary s;
      FitData d = Ranks(Order::kShuffled, 3000, false, 5);
      d.y[at] = bad;
      Status st = FitCurve(*m, d, FitOptions(), &s);
      EXPECT_FALSE(st.ok());
      EXPECT_EQ(st.message(), obs + "y is not finite");
      d = Ranks(Order::kShuffled, 3000, true, 5);
      d.x[at] = bad;
      st = FitCurve(*m, d, FitOptions(), &s);
      EXPECT_FALSE(st.ok());
      EXPECT_EQ(st.message(), obs + "x is not finite");
      d = Ranks(Order::kShuffled, 3000, true, 5);
      d.weights[at] = bad;
      st = FitCurve(*m, d, FitOptions(), &s);
      EXPECT_FALSE(st.ok());
      EXPECT_EQ(st.message(), obs + "weight must be positive and finite");
    }
    for (double bad : {0.0, -1.0}) {
      FitData d = Ranks(Order::kDescending, 3000, true, 6);
      d.weights[at] = bad;
      FitSummary s;
      const Status st = FitCurve(*m, d, FitOptions(), &s);
      EXPECT_FALSE(st.ok());
      EXPECT_EQ(st.message(), "observation " + std::to_string(at + 1) +
                                  ": weight must be positive and finite");
    }
  }
}

TEST(CurveFitRanks, HugeFiniteValuesAreNotAnError) {
  // Sums of squares overflow inside a rank: the collapse gives way, the
  // input is still valid.
  FitData d = Ranks(Order::kAscending, 300, false, 7);
  d.y[10] = 1e300;
  d.y[25] = -1e300;
  auto m = CreateModel("quadratic");
  FitSummary s;
  EXPECT_TRUE(FitCurve(*m, d, FitOptions(), &s).ok());
}

}  // namespace
}  // namespace plantkit
