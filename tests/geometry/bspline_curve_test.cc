#include "plantkit/geometry/bspline_curve.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace plantkit {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A skeleton-like point sequence with uneven spacing, bending in 3D.
std::vector<Eigen::Vector3d> WigglyPoints(int n) {
  std::vector<Eigen::Vector3d> p;
  double z = 0.0;
  for (int k = 0; k < n; ++k) {
    z += 0.1 + 0.07 * ((k * 37) % 5);
    p.emplace_back(0.2 * std::sin(0.9 * k), 0.15 * std::cos(1.3 * k), z);
  }
  return p;
}

TEST(BSplineCurveTest, PassesThroughEveryPoint) {
  for (int degree : {1, 2, 3}) {
    for (int n : {2, 3, 4, 5, 9, 40}) {
      const std::vector<Eigen::Vector3d> p = WigglyPoints(n);
      const BSplineCurve c = BSplineCurve::Through(p, degree);
      EXPECT_EQ(c.degree(), std::min(degree, n - 1));
      ASSERT_EQ(c.num_points(), n);
      EXPECT_EQ(c.parameter(0), 0.0);
      EXPECT_EQ(c.parameter(n - 1), 1.0);
      for (int k = 0; k < n; ++k) {
        EXPECT_LT((c.Evaluate(c.parameter(k)) - p[k]).norm(), 1e-12)
            << "degree " << degree << " n " << n << " k " << k;
      }
    }
  }
}

TEST(BSplineCurveTest, ChordLengthParameters) {
  const std::vector<Eigen::Vector3d> p = WigglyPoints(6);
  const BSplineCurve c = BSplineCurve::Through(p);
  double total = 0.0;
  std::vector<double> cum = {0.0};
  for (int k = 1; k < 6; ++k) {
    total += (p[k] - p[k - 1]).norm();
    cum.push_back(total);
  }
  EXPECT_NEAR(c.chord_length(), total, 1e-12);
  for (int k = 0; k < 6; ++k)
    EXPECT_NEAR(c.parameter(k), cum[k] / total, 1e-12);
  // Clamped knot vector: 4 zeros and 4 ones, interior knots averaged.
  ASSERT_EQ(c.knots().size(), 6u + 4u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(c.knots()[i], 0.0);
    EXPECT_EQ(c.knots()[6 + i], 1.0);
  }
  EXPECT_NEAR(c.knots()[4],
              (c.parameter(1) + c.parameter(2) + c.parameter(3)) / 3, 1e-15);
}

TEST(BSplineCurveTest, StraightPostureIsThePolyline) {
  const std::vector<Eigen::Vector3d> p = WigglyPoints(7);
  const BSplineCurve c = BSplineCurve::Through(p, 1);
  for (int k = 0; k + 1 < 7; ++k) {
    for (double s : {0.1, 0.5, 0.77}) {
      const double u =
          c.parameter(k) + s * (c.parameter(k + 1) - c.parameter(k));
      const Eigen::Vector3d expected = p[k] + s * (p[k + 1] - p[k]);
      EXPECT_LT((c.Evaluate(u) - expected).norm(), 1e-12);
      EXPECT_LT((c.Tangent(u) - (p[k + 1] - p[k]).normalized()).norm(), 1e-12);
    }
  }
}

TEST(BSplineCurveTest, CollinearPointsGiveTheLine) {
  // Linear functions of the chord parameter are reproduced exactly.
  std::vector<Eigen::Vector3d> p;
  const Eigen::Vector3d dir = Eigen::Vector3d(1, 2, 3).normalized();
  for (double t : {0.0, 0.1, 0.45, 0.5, 1.2, 1.3}) p.push_back(t * dir);
  const BSplineCurve c = BSplineCurve::Through(p);
  for (int i = 0; i <= 50; ++i) {
    const double u = i / 50.0;
    EXPECT_LT((c.Evaluate(u) - u * 1.3 * dir).norm(), 1e-12);
    EXPECT_LT((c.Tangent(u) - dir).norm(), 1e-9);
  }
}

TEST(BSplineCurveTest, DerivativeMatchesFiniteDifferences) {
  const BSplineCurve c = BSplineCurve::Through(WigglyPoints(8));
  for (double u : {0.01, 0.2, 0.33, 0.5, 0.61, 0.9, 0.99}) {
    Eigen::Vector3d point, d;
    c.Evaluate(u, &point, &d);
    const double h = 1e-6;
    const Eigen::Vector3d fd =
        (c.Evaluate(u + h) - c.Evaluate(u - h)) / (2 * h);
    EXPECT_LT((d - fd).norm(), 1e-5 * d.norm()) << u;
    EXPECT_LT((c.Tangent(u) - d.normalized()).norm(), 1e-12);
    EXPECT_LT((point - c.Evaluate(u)).norm(), 1e-15);
  }
}

TEST(BSplineCurveTest, CubicFollowsACircleClosely) {
  // 17 points on a quarter... on a half circle of radius 1: the interpolant
  // stays within 1e-4 of the circle between the points.
  std::vector<Eigen::Vector3d> p;
  for (int k = 0; k <= 16; ++k) {
    const double a = kPi * k / 16;
    p.emplace_back(std::cos(a), std::sin(a), 0.0);
  }
  const BSplineCurve c = BSplineCurve::Through(p);
  for (int i = 0; i <= 1000; ++i) {
    const Eigen::Vector3d q = c.Evaluate(i / 1000.0);
    EXPECT_NEAR(q.norm(), 1.0, 1e-4) << i;
    EXPECT_NEAR(q.z(), 0.0, 1e-15);
  }
}

TEST(BSplineCurveTest, RefitReusesTheObject) {
  BSplineCurve c;
  EXPECT_TRUE(c.empty());
  c.Interpolate(WigglyPoints(30));
  const std::vector<Eigen::Vector3d> p = WigglyPoints(4);
  c.Interpolate(p);
  EXPECT_EQ(c.num_points(), 4);
  EXPECT_EQ(c.control_points().size(), 4u);
  for (int k = 0; k < 4; ++k)
    EXPECT_LT((c.Evaluate(c.parameter(k)) - p[k]).norm(), 1e-12);
}

TEST(BSplineCurveTest, RejectsBadInput) {
  BSplineCurve c;
  EXPECT_THROW(c.Interpolate({Eigen::Vector3d::Zero()}), std::invalid_argument);
  EXPECT_THROW(
      c.Interpolate({Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}),
      std::invalid_argument);
  EXPECT_THROW(c.Interpolate(WigglyPoints(5), 4), std::invalid_argument);
  EXPECT_THROW(c.Evaluate(0.5), std::invalid_argument);
}

}  // namespace
}  // namespace plantkit

namespace plantkit {
namespace {

// Sum of squared distances of the data points to the curve at their
// parameters: the objective Approximate minimizes.
double SquaredError(const BSplineCurve2d& c,
                    const std::vector<double>& u,
                    const std::vector<Eigen::Vector2d>& p) {
  double e = 0.0;
  for (size_t k = 0; k < p.size(); ++k)
    e += (c.Evaluate(u[k]) - p[k]).squaredNorm();
  return e;
}

std::vector<Eigen::Vector2d> NoisyStroke(int n, double noise, unsigned seed) {
  // A pen stroke: half a sine wave, sampled unevenly, with hand jitter.
  std::mt19937 rng(seed);
  std::normal_distribution<double> jitter(0.0, noise);
  std::vector<Eigen::Vector2d> p;
  double x = 0.0;
  for (int k = 0; k < n; ++k) {
    x += 0.01 + 0.005 * ((k * 7) % 3);
    p.emplace_back(x + jitter(rng), 0.3 * std::sin(3.0 * x) + jitter(rng));
  }
  return p;
}

TEST(BSplineApproximationTest, AsManyControlPointsAsPointsInterpolates) {
  const std::vector<Eigen::Vector3d> p = WigglyPoints(12);
  const BSplineCurve a = BSplineCurve::Fit(p, 12);
  const BSplineCurve b = BSplineCurve::Through(p);
  ASSERT_EQ(a.control_points().size(), b.control_points().size());
  for (size_t i = 0; i < a.control_points().size(); ++i)
    EXPECT_EQ(a.control_points()[i], b.control_points()[i]);
}

TEST(BSplineApproximationTest, KeepsTheEndsAndIsTheLeastSquaresOptimum) {
  const std::vector<Eigen::Vector2d> p = NoisyStroke(200, 0.002, 3);
  for (int degree : {1, 2, 3}) {
    BSplineCurve2d c;
    c.Approximate(p, 10, degree);
    ASSERT_EQ(c.control_points().size(), 10u);
    EXPECT_EQ(c.degree(), degree);
    EXPECT_EQ(c.knots().size(), 10u + degree + 1);
    EXPECT_LT((c.Evaluate(0.0) - p.front()).norm(), 1e-12);
    EXPECT_LT((c.Evaluate(1.0) - p.back()).norm(), 1e-12);
    // Moving any interior control point in any direction (the ends are
    // fixed) increases the squared error: the normal equations were solved.
    const double best = SquaredError(c, c.parameters(), p);
    for (size_t i = 1; i + 1 < c.control_points().size(); ++i) {
      for (int axis = 0; axis < 2; ++axis) {
        for (double step : {-1e-4, 1e-4}) {
          std::vector<Eigen::Vector2d> cp = c.control_points();
          cp[i][axis] += step;
          const BSplineCurve2d moved(c.degree(), c.knots(), cp);
          EXPECT_GT(SquaredError(moved, c.parameters(), p), best)
              << degree << " " << i;
        }
      }
    }
  }
}

TEST(BSplineApproximationTest, SmoothsJitterTowardTheTrueStroke) {
  const std::vector<Eigen::Vector2d> noisy = NoisyStroke(300, 0.003, 11);
  const std::vector<Eigen::Vector2d> clean = NoisyStroke(300, 0.0, 11);
  const BSplineCurve2d c = BSplineCurve2d::Fit(noisy, 20);
  std::vector<Eigen::Vector2d> samples;
  for (int i = 0; i <= 20000; ++i) samples.push_back(c.Evaluate(i / 20000.0));
  // Distance of each clean point to the fitted curve, against the jitter
  // (3 mm per axis: 4.2 mm RMS off the stroke).
  double sum = 0.0, noise = 0.0;
  for (int k = 0; k < 300; ++k) {
    double best = 1e300;
    for (const Eigen::Vector2d& q : samples)
      best = std::min(best, (q - clean[k]).squaredNorm());
    sum += best;
    noise += (noisy[k] - clean[k]).squaredNorm();
  }
  const double rms = std::sqrt(sum / 300);
  EXPECT_LT(rms, 0.4 * std::sqrt(noise / 300)) << rms;
}

TEST(BSplineApproximationTest, CollinearPointsGiveTheLine) {
  std::vector<Eigen::Vector3d> p;
  for (int k = 0; k < 50; ++k) {
    const double t = 0.02 * k + 0.001 * (k % 4);
    p.emplace_back(1.0 + t, 2.0 - 2.0 * t, 0.5 * t);
  }
  const BSplineCurve c = BSplineCurve::Fit(p, 6);
  const Eigen::Vector3d dir = (p.back() - p.front()).normalized();
  for (double u = 0.0; u <= 1.0; u += 0.01) {
    const Eigen::Vector3d q = c.Evaluate(u) - p.front();
    EXPECT_LT((q - q.dot(dir) * dir).norm(), 1e-12);
  }
}

TEST(BSplineApproximationTest, TwoControlPointsAreTheChord) {
  const std::vector<Eigen::Vector2d> p = NoisyStroke(20, 0.01, 5);
  const BSplineCurve2d c = BSplineCurve2d::Fit(p, 2);
  EXPECT_EQ(c.degree(), 1);
  EXPECT_LT((c.Evaluate(0.5) - 0.5 * (p.front() + p.back())).norm(), 1e-12);
}

TEST(BSplineCurveTest, FromKnotsAndControlPoints) {
  const BSplineCurve fitted = BSplineCurve::Through(WigglyPoints(7));
  const BSplineCurve given(3, fitted.knots(), fitted.control_points());
  for (double u = 0.0; u <= 1.0; u += 0.05)
    EXPECT_EQ(given.Evaluate(u), fitted.Evaluate(u));
  EXPECT_THROW(BSplineCurve(3, {0, 0, 0, 0, 1, 1, 1}, fitted.control_points()),
               std::invalid_argument);
  std::vector<double> bad = fitted.knots();
  std::swap(bad[4], bad[5]);
  EXPECT_THROW(BSplineCurve(3, bad, fitted.control_points()),
               std::invalid_argument);
}

TEST(BSplineApproximationTest, RejectsBadInput) {
  const std::vector<Eigen::Vector2d> p = NoisyStroke(10, 0.0, 1);
  BSplineCurve2d c;
  EXPECT_THROW(c.Approximate(p, 1), std::invalid_argument);
  EXPECT_THROW(c.Approximate(p, 11), std::invalid_argument);
  EXPECT_THROW(c.Approximate(p, 5, 4), std::invalid_argument);
  std::vector<Eigen::Vector2d> dup = p;
  dup[4] = dup[3];
  EXPECT_THROW(c.Approximate(dup, 5), std::invalid_argument);
}

}  // namespace
}  // namespace plantkit

namespace plantkit {
namespace {

// The batch evaluation walks spans forward; it must give exactly what
// Evaluate gives at each parameter: knots themselves, repeated parameters,
// both ends and parameters outside [0, 1] (clamped), and a curve with a
// double interior knot.
TEST(BSplineCurveTest, EvaluateSortedEqualsEvaluate) {
  std::vector<BSplineCurve> curves;
  for (int degree : {1, 2, 3}) {
    curves.push_back(BSplineCurve::Through(WigglyPoints(9), degree));
  }
  curves.emplace_back(
      3, std::vector<double>{0, 0, 0, 0, 0.4, 0.4, 1, 1, 1, 1},
      std::vector<Eigen::Vector3d>{
          {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 1}, {0, 2, 1}, {2, 2, 2}});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const BSplineCurve& c : curves) {
    std::vector<double> u = {-0.5, 0.0, 0.0};
    for (double k : c.knots()) u.push_back(k);
    for (int i = 0; i < 200; ++i) u.push_back(unit(rng));
    u.push_back(1.0);
    u.push_back(1.5);
    std::sort(u.begin(), u.end());
    std::vector<Eigen::Vector3d> points(u.size()), derivatives(u.size());
    c.EvaluateSorted(u.data(), static_cast<int>(u.size()), points.data(),
                     derivatives.data());
    std::vector<Eigen::Vector3d> only_points(u.size());
    c.EvaluateSorted(u.data(), static_cast<int>(u.size()), only_points.data(),
                     nullptr);
    for (size_t i = 0; i < u.size(); ++i) {
      Eigen::Vector3d p, d;
      c.Evaluate(u[i], &p, &d);
      EXPECT_EQ(points[i], p) << "u = " << u[i];
      EXPECT_EQ(derivatives[i], d) << "u = " << u[i];
      EXPECT_EQ(only_points[i], p) << "u = " << u[i];
    }
  }
}

TEST(BSplineCurveTest, EvaluateSortedRefusesDecreasingParameters) {
  const BSplineCurve c = BSplineCurve::Through(WigglyPoints(5), 3);
  const double u[] = {0.2, 0.6, 0.5};
  Eigen::Vector3d points[3];
  EXPECT_THROW(c.EvaluateSorted(u, 3, points, nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace plantkit
