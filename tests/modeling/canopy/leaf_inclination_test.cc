#include "plantkit/modeling/canopy/leaf_inclination.h"

#include <gtest/gtest.h>

#include <cmath>

namespace plantkit {
namespace canopy {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

TEST(LeafInclination, SeedAppleLawValues) {
  // Seed section 6.1: a0 = 116.7, a1 = 1.525, a2 = -29.11 (degrees); the
  // values are computed here by hand from the formula, in degrees.
  const double a0 = 116.7 * kDeg, a1 = 1.525, a2 = -29.11 * kDeg;
  EXPECT_NEAR(ExpDecayInclination(a0, a1, a2, 1) / kDeg,
              116.7 * 0.519059 - 29.11, 0.001);  // exp(-1/1.525) = 0.519059
  EXPECT_NEAR(ExpDecayInclination(a0, a1, a2, 3) / kDeg,
              116.7 * 0.139846 - 29.11, 0.001);  // exp(-3/1.525) = 0.139846
  // Below the seventh internode it sits near the asymptote a2.
  EXPECT_NEAR(ExpDecayInclination(a0, a1, a2, 12) / kDeg, -29.11, 0.05);
  // Clamped to the range of an angle to the ground.
  EXPECT_NEAR(ExpDecayInclination(200 * kDeg, 1.0, 0.0, 0) / kDeg, 90.0, 1e-12);
}

TEST(LeafInclination, InclinationToGround) {
  EXPECT_NEAR(InclinationToGround({1, 0, 1}) / kDeg, 45.0, 1e-12);
  EXPECT_NEAR(InclinationToGround({0, 2, -2}) / kDeg, -45.0, 1e-12);
  EXPECT_NEAR(InclinationToGround({0, 0, 3}) / kDeg, 90.0, 1e-12);
  EXPECT_EQ(InclinationToGround({0, 0, 0}), 0.0);
}

TEST(LeafInclination, OrganFrameIsOrthonormalWithHorizontalY) {
  for (double incl : {-80.0, -29.11, 0.0, 31.5, 89.0}) {
    for (double az : {0.0, 40.0, 200.0}) {
      const Eigen::Vector3d h(std::cos(az * kDeg), std::sin(az * kDeg), 0.0);
      const Eigen::Matrix3d m = OrganFrame(h, incl * kDeg).toRotationMatrix();
      EXPECT_NEAR(std::asin(m.col(0).z()) / kDeg, incl, 1e-9);
      EXPECT_NEAR(m.col(1).z(), 0.0, 1e-12);
      EXPECT_GT(m.col(2).z(), 0.0);
      EXPECT_NEAR(m.determinant(), 1.0, 1e-12);
      // +X leans toward the heading.
      EXPECT_GT(m.col(0).dot(h), 0.0);
    }
  }
}

}  // namespace
}  // namespace canopy
}  // namespace plantkit
