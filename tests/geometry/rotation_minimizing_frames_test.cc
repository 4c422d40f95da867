#include "plantkit/geometry/rotation_minimizing_frames.h"

#include <gtest/gtest.h>

#include <cmath>

namespace plantkit {
namespace {

constexpr double kPi = 3.14159265358979323846;

void ExpectOrthonormal(const CurveFrame& f, double tol) {
  EXPECT_NEAR(f.tangent.norm(), 1.0, tol);
  EXPECT_NEAR(f.normal.norm(), 1.0, tol);
  EXPECT_NEAR(f.binormal.norm(), 1.0, tol);
  EXPECT_NEAR(f.tangent.dot(f.normal), 0.0, tol);
  EXPECT_NEAR(f.tangent.dot(f.binormal), 0.0, tol);
  EXPECT_NEAR(f.normal.dot(f.binormal), 0.0, tol);
  EXPECT_NEAR(f.tangent.cross(f.normal).dot(f.binormal), 1.0, tol);
}

// Helix (a cos t, a sin t, b t): curvature a / c^2, torsion b / c^2, speed c,
// c = sqrt(a^2 + b^2).
struct Helix {
  double a = 0.3, b = 0.1;
  double c() const { return std::sqrt(a * a + b * b); }
  Eigen::Vector3d Point(double t) const {
    return {a * std::cos(t), a * std::sin(t), b * t};
  }
  Eigen::Vector3d Tangent(double t) const {
    return Eigen::Vector3d(-a * std::sin(t), a * std::cos(t), b) / c();
  }
  Eigen::Vector3d FrenetNormal(double t) const {
    return {-std::cos(t), -std::sin(t), 0.0};
  }
};

TEST(RotationMinimizingFramesTest, OrthonormalAlongAHelix) {
  const Helix h;
  std::vector<Eigen::Vector3d> p, t;
  for (int i = 0; i <= 500; ++i) {
    const double s = 4 * kPi * i / 500;
    p.push_back(h.Point(s));
    t.push_back(h.Tangent(s));
  }
  const std::vector<CurveFrame> frames = ComputeRotationMinimizingFrames(p, t);
  ASSERT_EQ(frames.size(), p.size());
  for (const CurveFrame& f : frames) ExpectOrthonormal(f, 1e-12);
}

TEST(RotationMinimizingFramesTest,
     HelixTwistAgainstFrenetIsTheTorsionIntegral) {
  // The Frenet frame turns about the tangent at rate torsion * ds relative to
  // the rotation minimizing frame, so the angle between their normals after
  // parameter t is tau * c * t = b t / c.
  const Helix h;
  const int n = 4000;
  const double t_end = 2 * kPi;
  std::vector<Eigen::Vector3d> p, t;
  for (int i = 0; i <= n; ++i) {
    const double s = t_end * i / n;
    p.push_back(h.Point(s));
    t.push_back(h.Tangent(s));
  }
  const std::vector<CurveFrame> frames =
      ComputeRotationMinimizingFrames(p, t, h.FrenetNormal(0));
  for (int i = 0; i <= n; i += 400) {
    const double s = t_end * i / n;
    const Eigen::Vector3d fn = h.FrenetNormal(s);
    const Eigen::Vector3d fb = h.Tangent(s).cross(fn);
    const double angle =
        std::atan2(frames[i].normal.dot(fb), frames[i].normal.dot(fn));
    EXPECT_NEAR(-angle, h.b * s / h.c(), 1e-5) << "t = " << s;
  }
}

TEST(RotationMinimizingFramesTest, PlanarCurveMatchesFrenetWithoutTwist) {
  // A planar arc: the RMF started on the Frenet normal stays on it, and the
  // binormal stays the plane normal (no twist).
  std::vector<Eigen::Vector3d> p, t;
  for (int i = 0; i <= 200; ++i) {
    const double a = 1.5 * kPi * i / 200;
    p.emplace_back(2 * std::cos(a), 2 * std::sin(a), 0.0);
    t.emplace_back(-std::sin(a), std::cos(a), 0.0);
  }
  const std::vector<CurveFrame> frames =
      ComputeRotationMinimizingFrames(p, t, Eigen::Vector3d(-1, 0, 0));
  for (int i = 0; i <= 200; ++i) {
    const Eigen::Vector3d frenet = -p[i] / 2.0;
    EXPECT_LT((frames[i].normal - frenet).norm(), 1e-12) << i;
    EXPECT_LT((frames[i].binormal - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  }
}

TEST(RotationMinimizingFramesTest, PlanarCurveWithInflectionHasNoTwist) {
  // An S curve in the XZ plane: Frenet flips its normal at the inflection;
  // the RMF keeps a normal out of the plane fixed.
  std::vector<Eigen::Vector3d> p, t;
  for (int i = 0; i <= 300; ++i) {
    const double z = 3.0 * i / 300;
    p.emplace_back(0.3 * std::sin(2 * z), 0.0, z);
    t.push_back(Eigen::Vector3d(0.6 * std::cos(2 * z), 0.0, 1.0).normalized());
  }
  const std::vector<CurveFrame> frames =
      ComputeRotationMinimizingFrames(p, t, Eigen::Vector3d::UnitY());
  for (const CurveFrame& f : frames) {
    EXPECT_LT((f.normal - Eigen::Vector3d::UnitY()).norm(), 1e-12);
    ExpectOrthonormal(f, 1e-12);
  }
}

TEST(RotationMinimizingFramesTest, StraightLineKeepsItsFrame) {
  std::vector<Eigen::Vector3d> p, t;
  const Eigen::Vector3d dir = Eigen::Vector3d(1, -1, 2).normalized();
  for (int i = 0; i < 10; ++i) {
    p.push_back(0.3 * i * dir);
    t.push_back(dir);
  }
  const std::vector<CurveFrame> frames = ComputeRotationMinimizingFrames(p, t);
  for (const CurveFrame& f : frames) {
    EXPECT_LT((f.normal - frames[0].normal).norm(), 1e-15);
    EXPECT_NEAR(f.normal.dot(dir), 0.0, 1e-15);
  }
}

TEST(RotationMinimizingFramesTest, AnyPerpendicularIsUnitAndOrthogonal) {
  const std::vector<Eigen::Vector3d> tangents = {
      Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
      Eigen::Vector3d::UnitZ(), Eigen::Vector3d(1, 1, 1).normalized(),
      Eigen::Vector3d(-0.2, 0.1, -0.97).normalized()};
  for (const Eigen::Vector3d& t : tangents) {
    const Eigen::Vector3d n = AnyPerpendicular(t);
    EXPECT_NEAR(n.norm(), 1.0, 1e-15);
    EXPECT_NEAR(n.dot(t), 0.0, 1e-15);
  }
  EXPECT_EQ(AnyPerpendicular(Eigen::Vector3d::UnitZ()),
            Eigen::Vector3d::UnitX());
}

TEST(RotationMinimizingFramesTest, RejectsMismatchedInput) {
  EXPECT_THROW(ComputeRotationMinimizingFrames({Eigen::Vector3d::Zero()}, {}),
               std::invalid_argument);
  EXPECT_THROW(ComputeRotationMinimizingFrames({Eigen::Vector3d::Zero()},
                                               {Eigen::Vector3d(0, 0, 2)}),
               std::invalid_argument);
}

}  // namespace
}  // namespace plantkit
