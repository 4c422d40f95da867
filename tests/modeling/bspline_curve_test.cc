#include "plantkit/modeling/bspline_curve.h"

#include <gtest/gtest.h>

#include <cmath>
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
