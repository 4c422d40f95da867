#include "plantkit/fitting/cross_validation.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <set>

namespace plantkit {
namespace {

FitData LinearData(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.5);
  FitData d;
  for (int i = 0; i < n; ++i) {
    d.x.push_back(1 + i % 10 + 0.1 * i);
    d.y.push_back(2.0 - 0.3 * d.x.back() + noise(rng));
  }
  return d;
}

// With k = n, k-fold is leave-one-out, whose prediction errors for a linear
// model follow in closed form from the full fit (PRESS identity):
// y_i - yhat_(-i) = e_i / (1 - h_ii).
TEST(CrossValidationTest, LeaveOneOutMatchesPressIdentity) {
  const int n = 25;
  const FitData d = LinearData(n, 4);
  auto m = CreateModel("linear");
  CrossValidationOptions o;
  o.num_folds = n;
  CrossValidationSummary cv;
  ASSERT_TRUE(KFoldCrossValidation(*m, d, o, &cv).ok());
  Eigen::MatrixXd a(n, 2);
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) {
    a.row(i) << 1.0, d.x[i];
    y[i] = d.y[i];
  }
  const Eigen::Vector2d c = a.householderQr().solve(y);
  const Eigen::MatrixXd h = a * (a.transpose() * a).inverse() * a.transpose();
  for (int i = 0; i < n; ++i) {
    const double e = y[i] - a.row(i).dot(c);
    EXPECT_NEAR(d.y[i] - cv.predicted[i], e / (1 - h(i, i)), 1e-9) << i;
  }
  EXPECT_EQ(cv.statistics.n, n);
  EXPECT_EQ(cv.num_failed_folds, 0);
}

TEST(CrossValidationTest, KFoldIsDeterministicAndBalanced) {
  const FitData d = LinearData(53, 1);
  auto m = CreateModel("linear");
  CrossValidationOptions o;
  o.num_folds = 5;
  o.seed = 17;
  CrossValidationSummary a, b;
  ASSERT_TRUE(KFoldCrossValidation(*m, d, o, &a).ok());
  ASSERT_TRUE(KFoldCrossValidation(*m, d, o, &b).ok());
  EXPECT_EQ(a.fold_of_row, b.fold_of_row);
  EXPECT_EQ(a.predicted, b.predicted);
  std::vector<int> count(5, 0);
  for (int f : a.fold_of_row) ++count[f];
  for (int c : count) EXPECT_TRUE(c == 10 || c == 11) << c;
  EXPECT_EQ(a.scheme, "5-fold");
  // Out-of-sample error is larger than the in-sample residual variance.
  FitSummary full;
  ASSERT_TRUE(FitCurve(*m, d, FitOptions(), &full).ok());
  EXPECT_GT(a.statistics.msd, full.rss / d.y.size());
}

TEST(CrossValidationTest, LeaveOneGroupOut) {
  const FitData d = LinearData(30, 2);
  std::vector<std::string> groups;
  for (int i = 0; i < 30; ++i)
    groups.push_back("plant" + std::to_string(i % 3));
  auto m = CreateModel("linear");
  CrossValidationSummary cv;
  ASSERT_TRUE(
      LeaveOneGroupOutCrossValidation(*m, d, groups, FitOptions(), &cv).ok());
  EXPECT_EQ(cv.num_folds, 3);
  EXPECT_EQ(cv.fold_labels,
            (std::vector<std::string>{"plant0", "plant1", "plant2"}));
  // Rows of a group are predicted by the fit on the other two groups.
  std::vector<int> train;
  for (int i = 0; i < 30; ++i)
    if (groups[i] != "plant1") train.push_back(i);
  FitSummary f;
  ASSERT_TRUE(FitCurve(*m, SelectRows(d, 1, train), FitOptions(), &f).ok());
  EXPECT_NEAR(cv.predicted[1], f.Predict(*m, &d.x[1]), 1e-12);
  std::vector<std::string> one(30, "same");
  EXPECT_FALSE(
      LeaveOneGroupOutCrossValidation(*m, d, one, FitOptions(), &cv).ok());
}

TEST(CrossValidationTest, BadOptions) {
  const FitData d = LinearData(10, 2);
  auto m = CreateModel("linear");
  CrossValidationOptions o;
  o.num_folds = 1;
  CrossValidationSummary cv;
  EXPECT_FALSE(KFoldCrossValidation(*m, d, o, &cv).ok());
  o.num_folds = 11;
  EXPECT_FALSE(KFoldCrossValidation(*m, d, o, &cv).ok());
}

}  // namespace
}  // namespace plantkit
