// The direct least-squares path of laws linear in their parameters gives
// the same summary as the Levenberg-Marquardt (Ceres) path.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>

#include "plantkit/fitting/curve_fit.h"
#include "plantkit/fitting/model.h"

namespace plantkit {
namespace {

// |a - b| <= 1e-10 max(|a|, |b|), or both NaN.
constexpr double g_tolerance = 1e-10;

void ExpectClose(double a, double b, const std::string& what) {
  if (std::isnan(a) && std::isnan(b)) return;
  EXPECT_LE(std::abs(a - b), g_tolerance * std::max(std::abs(a), std::abs(b)))
      << what << ": " << a << " vs " << b;
}

// Levenberg-Marquardt stops when a step no longer lowers the cost in double
// precision. Started off the solution (a weighted fit starts from the
// unweighted guess), that can leave the parameters up to ~sqrt(eps) off
// along the flattest direction: 2.4e-9 relative at n = 12, and the same
// with all three tolerances 0 (the last steps change the cost by exactly 0).
// Such a difference must be invisible in the cost: its cost excess
// 0.5 |sqrt(W) J (p_ceres - p_direct)|^2 is within a few ulps of the cost.
void ExpectWithinCostResolution(const Model& m,
                                const FitData& d,
                                const FitSummary& direct,
                                const FitSummary& ceres) {
  const int p = m.NumParameters();
  std::vector<double> delta(p), zero(p, 0.0), grad(p);
  for (int k = 0; k < p; ++k)
    delta[k] = ceres.parameters[k] - direct.parameters[k];
  double excess = 0.0;
  for (size_t i = 0; i < d.y.size(); ++i) {
    m.Evaluate(&d.x[i], zero.data(), grad.data());  // the design row
    double jd = 0.0;
    for (int k = 0; k < p; ++k) jd += grad[k] * delta[k];
    excess += 0.5 * (d.weights.empty() ? 1.0 : d.weights[i]) * jd * jd;
  }
  const double eps = std::numeric_limits<double>::epsilon();
  EXPECT_LE(excess, 4.0 * eps * direct.final_cost)
      << "the iterative path's parameters differ by more than the cost "
         "resolves";
}

// Every summary number to 1e-10; with `exact_parameters` false the
// parameters (and so the interval bounds) only to the cost's resolution,
// checked by ExpectWithinCostResolution, and the intervals' half-widths to
// 1e-10.
void ExpectSameSummary(const FitSummary& direct,
                       const FitSummary& ceres,
                       bool exact_parameters = true) {
  ASSERT_TRUE(direct.converged) << direct.message;
  ASSERT_TRUE(ceres.converged) << ceres.message;
  EXPECT_EQ(direct.iterations, 0);
  EXPECT_NE(direct.message.find("directly"), std::string::npos);
  ASSERT_EQ(direct.parameters.size(), ceres.parameters.size());
  const size_t p = direct.parameters.size();
  for (size_t k = 0; k < p; ++k) {
    const std::string name = direct.parameter_names[k];
    ExpectClose(direct.std_errors[k], ceres.std_errors[k], "se " + name);
    const auto& a = direct.confidence_intervals[k];
    const auto& b = ceres.confidence_intervals[k];
    ExpectClose(a.second - a.first, b.second - b.first, "ci width " + name);
    if (exact_parameters) {
      ExpectClose(direct.parameters[k], ceres.parameters[k], name);
      ExpectClose(a.first, b.first, "ci lo " + name);
      ExpectClose(a.second, b.second, "ci hi " + name);
    }
    for (size_t j = 0; j < p; ++j) {
      ExpectClose(direct.covariance(k, j), ceres.covariance(k, j), "cov");
      ExpectClose(direct.correlation(k, j), ceres.correlation(k, j), "corr");
    }
  }
  ExpectClose(direct.rss, ceres.rss, "rss");
  ExpectClose(direct.residual_std_error, ceres.residual_std_error, "rse");
  ExpectClose(direct.log_likelihood, ceres.log_likelihood, "log-likelihood");
  ExpectClose(direct.aic, ceres.aic, "aic");
  ExpectClose(direct.bic, ceres.bic, "bic");
  ExpectClose(direct.r2, ceres.r2, "r2");
  ExpectClose(direct.final_cost, ceres.final_cost, "final cost");
  EXPECT_EQ(direct.dof, ceres.dof);
  EXPECT_EQ(direct.covariance_ok, ceres.covariance_ok);
  EXPECT_EQ(direct.initial_parameters, ceres.initial_parameters);
}

// The weighted least-squares solution in long double (Householder QR of the
// design matrix), as an independent reference.
std::vector<double> ExactSolution(const Model& m, const FitData& d) {
  using Mat = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  using Vec = Eigen::Matrix<long double, Eigen::Dynamic, 1>;
  const int n = static_cast<int>(d.y.size()), p = m.NumParameters();
  Mat a(n, p);
  Vec b(n);
  std::vector<double> params(p, 0.0), grad(p);
  for (int i = 0; i < n; ++i) {
    m.Evaluate(&d.x[i], params.data(), grad.data());
    const long double w =
        d.weights.empty() ? 1.0L : std::sqrt((long double)d.weights[i]);
    for (int k = 0; k < p; ++k) a(i, k) = w * grad[k];
    b(i) = w * d.y[i];
  }
  const Vec x = a.colPivHouseholderQr().solve(b);
  std::vector<double> out(p);
  for (int k = 0; k < p; ++k) out[k] = static_cast<double>(x(k));
  return out;
}

FitData Noisy(const std::string& model, int n, bool ranks, bool weighted) {
  const double p[] = {-0.06, 0.821, 3.707};
  auto m = CreateModel(model);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.3);
  std::uniform_real_distribution<double> uniform(0.5, 20.0);
  FitData d;
  for (int i = 0; i < n; ++i) {
    const double x = ranks ? 1 + i % 20 : uniform(rng);
    d.x.push_back(x);
    d.y.push_back(m->Evaluate(&x, model == "linear" ? p + 1 : p, nullptr) +
                  noise(rng));
    if (weighted) d.weights.push_back(0.5 + (i % 7) * 0.25);
  }
  return d;
}

TEST(LinearFit, DirectPathEqualsCeresPath) {
  for (const std::string model : {"quadratic", "linear"}) {
    for (bool ranks : {true, false}) {
      for (bool weighted : {false, true}) {
        for (int n : {12, 1000, 100000}) {
          SCOPED_TRACE(model + (ranks ? " ranks" : " distinct x") +
                       (weighted ? " weighted" : "") +
                       " n=" + std::to_string(n));
          const FitData d = Noisy(model, n, ranks, weighted);
          auto m = CreateModel(model);
          ASSERT_TRUE(m->IsLinearInParameters());
          FitOptions direct_options, ceres_options;
          ceres_options.direct_linear_solve = false;
          FitSummary direct, ceres;
          ASSERT_TRUE(FitCurve(*m, d, direct_options, &direct).ok());
          ASSERT_TRUE(FitCurve(*m, d, ceres_options, &ceres).ok());
          // Unweighted, the iterative path starts from the model's (unweighted)
          // least-squares guess and both agree to 1e-10 in everything.
          // Weighted, it starts off the solution and stops at the cost's
          // resolution (see ExpectWithinCostResolution); the direct path
          // meets the long-double solution below to 1e-12 in either case.
          ExpectSameSummary(direct, ceres, !weighted);
          if (weighted) ExpectWithinCostResolution(*m, d, direct, ceres);
          const std::vector<double> exact = ExactSolution(*m, d);
          for (size_t k = 0; k < exact.size(); ++k) {
            EXPECT_NEAR(direct.parameters[k], exact[k],
                        1e-12 * std::abs(exact[k]))
                << "direct " << k;
          }
        }
      }
    }
  }
}

TEST(LinearFit, DirectPathFromAGivenStartAndWithoutCovarianceScaling) {
  const FitData d = Noisy("quadratic", 500, false, true);
  auto m = CreateModel("quadratic");
  FitOptions a, b;
  a.initial_parameters = b.initial_parameters = {1.0, -2.0, 30.0};
  a.scale_covariance = b.scale_covariance = false;
  a.confidence_level = b.confidence_level = 0.9;
  b.direct_linear_solve = false;
  FitSummary direct, ceres;
  ASSERT_TRUE(FitCurve(*m, d, a, &direct).ok());
  ASSERT_TRUE(FitCurve(*m, d, b, &ceres).ok());
  ExpectSameSummary(direct, ceres, false);  // weighted: see above
  ExpectWithinCostResolution(*m, d, direct, ceres);
  ExpectClose(direct.initial_cost, ceres.initial_cost, "initial cost");
}

TEST(LinearFit, RobustLossBoundsAndNonlinearLawsStayIterative) {
  const FitData d = Noisy("quadratic", 300, true, false);
  auto m = CreateModel("quadratic");
  FitOptions robust;
  robust.loss = LossType::kHuber;
  FitSummary s;
  ASSERT_TRUE(FitCurve(*m, d, robust, &s).ok());
  EXPECT_EQ(s.message.find("directly"), std::string::npos);
  FitOptions bounded;
  bounded.lower_bounds = {-1.0, 0.9, -10.0};  // p2 = 0.821 is outside
  ASSERT_TRUE(FitCurve(*m, d, bounded, &s).ok());
  EXPECT_EQ(s.message.find("directly"), std::string::npos);
  EXPECT_DOUBLE_EQ(s.parameters[1], 0.9);
  // Infinite bounds are no bounds: still direct.
  FitOptions open;
  open.lower_bounds = {-INFINITY, -INFINITY, -INFINITY};
  ASSERT_TRUE(FitCurve(*m, d, open, &s).ok());
  EXPECT_NE(s.message.find("directly"), std::string::npos);
}

TEST(LinearFit, RankDeficientDesignIsNotAResult) {
  // Two distinct x values cannot determine a quadratic.
  FitData d;
  for (int i = 0; i < 10; ++i) {
    d.x.push_back(i % 2 ? 1.0 : 2.0);
    d.y.push_back(i % 2 ? 3.0 : 5.0 + 0.01 * i);
  }
  auto m = CreateModel("quadratic");
  FitSummary s;
  FitOptions o;
  o.initial_parameters = {0.0, 0.0, 1.0};  // the guess needs 3 distinct x
  ASSERT_TRUE(FitCurve(*m, d, o, &s).ok());
  EXPECT_FALSE(s.converged);
  EXPECT_EQ(s.termination, "RANK_DEFICIENT");
  EXPECT_FALSE(s.covariance_ok);
}

}  // namespace
}  // namespace plantkit
