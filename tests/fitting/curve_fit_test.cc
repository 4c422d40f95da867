#include "plantkit/fitting/curve_fit.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include "plantkit/fitting/model.h"

namespace plantkit {
namespace {

const double kQuad[] = {-0.06, 0.821, 3.707};  // seed internode law [cm]
const double kExp[] = {116.7, 1.525, -29.11};  // seed inclination law [deg]

FitData Synthetic(const Model& m,
                  const double* p,
                  int max_rank,
                  int repeats,
                  double sigma,
                  unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  FitData d;
  d.x_name = "rank";
  d.y_name = "y";
  for (int r = 0; r < repeats; ++r) {
    for (int x = 1; x <= max_rank; ++x) {
      const double v = x;
      d.x.push_back(v);
      d.y.push_back(m.Evaluate(&v, p, nullptr) + noise(rng));
    }
  }
  return d;
}

// Closed-form weighted least squares [x^2 x 1] c = y by Householder QR, the
// independent oracle for a law that is linear in its parameters.
Eigen::Vector3d QuadraticOracle(const FitData& d, Eigen::Matrix3d* cov) {
  const int n = static_cast<int>(d.y.size());
  Eigen::MatrixXd a(n, 3);
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) {
    const double w = d.weights.empty() ? 1.0 : std::sqrt(d.weights[i]);
    a.row(i) << w * d.x[i] * d.x[i], w * d.x[i], w;
    y[i] = w * d.y[i];
  }
  const Eigen::Vector3d c = a.householderQr().solve(y);
  const double s2 = (a * c - y).squaredNorm() / (n - 3);
  *cov = s2 * (a.transpose() * a).inverse();
  return c;
}

TEST(CurveFitTest, QuadraticMatchesClosedForm) {
  auto m = CreateModel("quadratic");
  const FitData d = Synthetic(*m, kQuad, 20, 3, 0.3, 42);
  FitSummary s;
  ASSERT_TRUE(FitCurve(*m, d, FitOptions(), &s).ok());
  ASSERT_TRUE(s.converged) << s.message;
  Eigen::Matrix3d cov;
  const Eigen::Vector3d c = QuadraticOracle(d, &cov);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(s.parameters[k], c[k], 1e-10 * std::abs(c[k]));
    EXPECT_NEAR(s.std_errors[k], std::sqrt(cov(k, k)),
                1e-8 * std::sqrt(cov(k, k)));
  }
  EXPECT_EQ(s.n, 60);
  EXPECT_EQ(s.dof, 57);
  // t(0.975, 57) = 2.002465459 (R: qt(0.975, 57)).
  EXPECT_NEAR(s.confidence_intervals[0].second - s.parameters[0],
              2.002465459 * s.std_errors[0], 1e-8 * s.std_errors[0]);
  EXPECT_NEAR(s.correlation(0, 0), 1.0, 1e-12);
  EXPECT_NEAR(s.correlation(0, 1), cov(0, 1) / std::sqrt(cov(0, 0) * cov(1, 1)),
              1e-8);
  // AIC/BIC per R's logLik.nls for unit weights.
  const double n = 60, rss = s.rss;
  const double ll =
      -0.5 * n * (std::log(2 * M_PI) + 1 - std::log(n) + std::log(rss));
  EXPECT_NEAR(s.aic, -2 * ll + 2 * 4, 1e-9);
  EXPECT_NEAR(s.bic, -2 * ll + std::log(n) * 4, 1e-9);
  double sst = 0, mean = 0;
  for (double v : d.y) mean += v / n;
  for (double v : d.y) sst += (v - mean) * (v - mean);
  EXPECT_NEAR(s.r2, 1 - rss / sst, 1e-12);
  EXPECT_NEAR(s.residual_std_error, std::sqrt(rss / 57), 1e-12);
}

TEST(CurveFitTest, WeightedQuadraticMatchesClosedForm) {
  auto m = CreateModel("quadratic");
  FitData d = Synthetic(*m, kQuad, 15, 2, 0.2, 3);
  for (size_t i = 0; i < d.y.size(); ++i) d.weights.push_back(1.0 + (i % 4));
  FitSummary s;
  ASSERT_TRUE(FitCurve(*m, d, FitOptions(), &s).ok());
  ASSERT_TRUE(s.converged);
  Eigen::Matrix3d cov;
  const Eigen::Vector3d c = QuadraticOracle(d, &cov);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(s.parameters[k], c[k], 1e-10 * std::abs(c[k]));
    EXPECT_NEAR(s.std_errors[k], std::sqrt(cov(k, k)),
                1e-8 * std::sqrt(cov(k, k)));
  }
}

TEST(CurveFitTest, StudentTQuantileKnownValues) {
  // Reference values: R qt(0.975, df) and qt(0.995, df).
  EXPECT_NEAR(StudentTQuantile(0.95, 1), 12.70620474, 1e-7);
  EXPECT_NEAR(StudentTQuantile(0.95, 10), 2.228138852, 1e-8);
  EXPECT_NEAR(StudentTQuantile(0.99, 5), 4.032142984, 1e-8);
  EXPECT_NEAR(StudentTQuantile(0.95, 1000), 1.962339081, 1e-8);
}

// The fit recovers the seed's laws within the 95 % intervals at the stated
// coverage: over 400 noise seeds each parameter's interval must cover the
// truth in 95 % +- 3.3 % (3 binomial standard deviations) of the fits.
void CheckCoverage(const std::string& name,
                   const double* truth,
                   int max_rank,
                   int repeats,
                   double sigma) {
  auto m = CreateModel(name);
  const int kSeeds = 400;
  std::vector<int> covered(3, 0);
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const FitData d =
        Synthetic(*m, truth, max_rank, repeats, sigma, 1000 + seed);
    FitSummary s;
    ASSERT_TRUE(FitCurve(*m, d, FitOptions(), &s).ok());
    ASSERT_TRUE(s.converged) << name << " seed " << seed << ": " << s.message;
    for (int k = 0; k < 3; ++k) {
      covered[k] += s.confidence_intervals[k].first <= truth[k] &&
                    truth[k] <= s.confidence_intervals[k].second;
    }
  }
  const double sd = std::sqrt(0.95 * 0.05 / kSeeds);
  for (int k = 0; k < 3; ++k) {
    const double coverage = covered[k] / double(kSeeds);
    std::cout << name << " parameter " << k << " coverage " << coverage << "\n";
    EXPECT_NEAR(coverage, 0.95, 3 * sd) << name << " parameter " << k;
  }
}

TEST(CurveFitTest, QuadraticCoverageOverSeeds) {
  CheckCoverage("quadratic", kQuad, 20, 3, 0.3);
}

TEST(CurveFitTest, ExpDecayCoverageOverSeeds) {
  CheckCoverage("exp-decay", kExp, 12, 5, 2.0);
}

TEST(CurveFitTest, RobustLossResistsOutliers) {
  auto m = CreateModel("exp-decay");
  const FitData clean = Synthetic(*m, kExp, 12, 4, 1.0, 9);
  FitData d = clean;
  // Five digitizing blunders of +60 degrees on low ranks.
  for (int i : {2, 3, 14, 26, 40}) d.y[i] += 60.0;
  FitSummary reference, plain, huber, cauchy, soft;
  ASSERT_TRUE(FitCurve(*m, clean, FitOptions(), &reference).ok());
  ASSERT_TRUE(FitCurve(*m, d, FitOptions(), &plain).ok());
  FitOptions o;
  o.loss = LossType::kHuber;
  ASSERT_TRUE(FitCurve(*m, d, o, &huber).ok());
  o.loss = LossType::kCauchy;
  ASSERT_TRUE(FitCurve(*m, d, o, &cauchy).ok());
  o.loss = LossType::kSoftL1;
  ASSERT_TRUE(FitCurve(*m, d, o, &soft).ok());
  for (const FitSummary* s : {&reference, &plain, &huber, &cauchy, &soft})
    ASSERT_TRUE(s->converged) << s->message;
  // Largest distance to the outlier-free fit, in its standard errors.
  auto dist = [&](const FitSummary& s) {
    double worst = 0.0;
    for (int k = 0; k < 3; ++k)
      worst =
          std::max(worst, std::abs(s.parameters[k] - reference.parameters[k]) /
                              reference.std_errors[k]);
    return worst;
  };
  EXPECT_GT(dist(plain), 2.0);  // the blunders really pull the plain fit
  EXPECT_LT(dist(huber), 0.5 * dist(plain));
  EXPECT_LT(dist(cauchy), 0.5 * dist(plain));
  EXPECT_LT(dist(soft), 0.5 * dist(plain));
  EXPECT_LT(dist(cauchy), 1.0);
  EXPECT_GT(huber.loss_scale, 0.0);
  EXPECT_EQ(huber.loss, LossType::kHuber);
  EXPECT_NE(huber.covariance_message.find("approximate"), std::string::npos);
}

TEST(CurveFitTest, BoundsAreRespected) {
  auto m = CreateModel("quadratic");
  const FitData d = Synthetic(*m, kQuad, 20, 3, 0.3, 5);
  FitOptions o;
  const double inf = std::numeric_limits<double>::infinity();
  o.lower_bounds = {-inf, -inf, 4.0};  // truth 3.707 is outside
  FitSummary s;
  ASSERT_TRUE(FitCurve(*m, d, o, &s).ok());
  ASSERT_TRUE(s.converged) << s.message;
  EXPECT_GE(s.parameters[2], 4.0);
  EXPECT_NEAR(s.parameters[2], 4.0, 1e-9);
  EXPECT_NE(s.covariance_message.find("bound"), std::string::npos);
}

TEST(CurveFitTest, NonConvergenceIsReported) {
  auto m = CreateModel("exp-decay");
  const FitData d = Synthetic(*m, kExp, 12, 3, 2.0, 5);
  FitOptions o;
  o.initial_parameters = {1.0, 50.0, 0.0};
  o.max_num_iterations = 1;
  FitSummary s;
  ASSERT_TRUE(FitCurve(*m, d, o, &s).ok());
  EXPECT_FALSE(s.converged);
  EXPECT_EQ(s.termination, "NO_CONVERGENCE");
  EXPECT_NE(s.message.find("did not converge"), std::string::npos);
  EXPECT_NE(s.BriefReport().find("NOT CONVERGED"), std::string::npos);
  EXPECT_NE(s.FullReport().find("did NOT converge"), std::string::npos);
}

TEST(CurveFitTest, BadInput) {
  auto m = CreateModel("quadratic");
  FitSummary s;
  FitData one;
  one.x = {1};
  one.y = {2};
  Status st = FitCurve(*m, one, FitOptions(), &s);
  EXPECT_EQ(st.code(), StatusCode::kInvalidInput);
  EXPECT_NE(st.message().find("at least 4"), std::string::npos) << st.message();
  FitData constant;
  constant.x = {2, 2, 2, 2, 2};
  constant.y = {1, 2, 3, 4, 5};
  st = FitCurve(*m, constant, FitOptions(), &s);
  EXPECT_EQ(st.code(), StatusCode::kInvalidInput);
  EXPECT_NE(st.message().find("distinct"), std::string::npos) << st.message();
  FitData nan;
  nan.x = {1, 2, 3, 4, 5};
  nan.y = {1, 2, NAN, 4, 5};
  st = FitCurve(*m, nan, FitOptions(), &s);
  EXPECT_EQ(st.code(), StatusCode::kInvalidInput);
  EXPECT_NE(st.message().find("observation 3"), std::string::npos)
      << st.message();
  FitOptions bad;
  bad.confidence_level = 1.5;
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("confidence_level"), std::string::npos);
  EXPECT_FALSE(FitCurve(*m, constant, bad, &s).ok());
}

TEST(CurveFitTest, GroupedFitsOnePerGroupPlusPooled) {
  auto m = CreateModel("quadratic");
  const double other[] = {-0.04, 0.5, 5.0};
  FitData a = Synthetic(*m, kQuad, 15, 2, 0.1, 1);
  const FitData b = Synthetic(*m, other, 15, 2, 0.1, 2);
  std::vector<std::string> groups(a.y.size(), "Fuji");
  a.x.insert(a.x.end(), b.x.begin(), b.x.end());
  a.y.insert(a.y.end(), b.y.begin(), b.y.end());
  groups.resize(a.y.size(), "Gala");
  a.x.push_back(1);  // a group too small to fit
  a.y.push_back(4);
  groups.push_back("Braeburn");
  GroupedFit g;
  ASSERT_TRUE(FitGroups(*m, a, groups, FitOptions(), &g).ok());
  ASSERT_EQ(g.groups.size(), 3u);
  EXPECT_EQ(g.groups[0].group, "Fuji");
  EXPECT_EQ(g.groups[1].group, "Gala");
  EXPECT_EQ(g.pooled.n, 61);
  ASSERT_TRUE(g.groups[0].converged && g.groups[1].converged);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(g.groups[0].parameters[k], kQuad[k],
                4 * g.groups[0].std_errors[k]);
    EXPECT_NEAR(g.groups[1].parameters[k], other[k],
                4 * g.groups[1].std_errors[k]);
  }
  EXPECT_FALSE(g.groups[2].converged);
  EXPECT_NE(g.groups[2].message.find("at least 4"), std::string::npos);
  const auto j = nlohmann::json::parse(GroupedFitToJson(g));
  EXPECT_EQ(j["groups"]["Gala"]["n"], 30);
  EXPECT_FALSE(j["groups"]["Braeburn"]["converged"].get<bool>());
}

TEST(CurveFitTest, JsonRoundTripAndKeys) {
  auto m = CreateModel("exp-decay");
  const FitData d = Synthetic(*m, kExp, 12, 3, 2.0, 11);
  FitSummary s;
  ASSERT_TRUE(FitCurve(*m, d, FitOptions(), &s).ok());
  const std::string text = s.ToJson();
  const auto j = nlohmann::json::parse(text);
  for (const char* k : {"model", "params", "std_errors", "ci95", "n", "rss",
                        "aic", "bic", "r2", "converged"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["model"], "exp-decay");
  EXPECT_DOUBLE_EQ(j["params"]["a1"].get<double>(), s.parameters[1]);
  EXPECT_DOUBLE_EQ(j["ci95"]["a0"][0].get<double>(),
                   s.confidence_intervals[0].first);
  FitSummary back;
  ASSERT_TRUE(FitSummaryFromJson(text, "fit.json", &back).ok());
  EXPECT_EQ(back.model, "exp-decay");
  EXPECT_EQ(back.parameter_names, s.parameter_names);
  EXPECT_EQ(back.parameters, s.parameters);  // 17 digits round-trip exactly
  EXPECT_TRUE(back.converged);
  EXPECT_FALSE(FitSummaryFromJson("{\"params\":{}}", "f.json", &back).ok());
  EXPECT_FALSE(FitSummaryFromJson("not json", "f.json", &back).ok());
}

TEST(CurveFitTest, OtherLawsFit) {
  struct Case {
    std::string name;
    std::vector<double> p;
  };
  for (const Case& c : std::vector<Case>{{"linear", {2.0, -0.3}},
                                         {"power", {3.0, 0.7}},
                                         {"logistic", {10.0, 0.8, 6.0}}}) {
    auto m = CreateModel(c.name);
    FitData d = Synthetic(*m, c.p.data(), 12, 4, 0.05, 21);
    FitSummary s;
    ASSERT_TRUE(FitCurve(*m, d, FitOptions(), &s).ok()) << c.name;
    ASSERT_TRUE(s.converged) << c.name << ": " << s.message;
    for (size_t k = 0; k < c.p.size(); ++k)
      EXPECT_NEAR(s.parameters[k], c.p[k], 5 * s.std_errors[k])
          << c.name << " " << k;
  }
}

}  // namespace
}  // namespace plantkit
