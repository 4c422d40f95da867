#include "plantkit/modeling/flower/organ_filling.h"

#include <gtest/gtest.h>

#include <cmath>

namespace plantkit {
namespace flower {
namespace {

TEST(OrganFilling, FlatDiskReproducesVogel) {
  // x(s) = s: organ k at r = rho sqrt(k + 1), azimuth k x 137.5077 deg.
  const std::vector<Eigen::Vector2d> disk = {{0.0, 0.0}, {1.0, 0.0}};
  const double rho = 0.02;
  const std::vector<FilledOrgan> organs =
      FillSurfaceOfRevolution(disk, 0.0, 1.0, [rho](double) { return rho; });
  // pi 1^2 / (pi rho^2) organs fit the unit disk.
  EXPECT_EQ(static_cast<int>(organs.size()), 2500);
  for (size_t k = 0; k < organs.size(); ++k) {
    const double n = static_cast<double>(k + 1);
    ASSERT_NEAR(organs[k].radius / (rho * std::sqrt(n)), 1.0, 1e-9) << k;
    ASSERT_NEAR(
        std::remainder(organs[k].angle - k * kGoldenAngleDeg * M_PI / 180.0,
                       2 * M_PI),
        0.0, 1e-9);
  }
  // r / sqrt(n) is the constant c of Vogel's r = c sqrt(n).
  EXPECT_NEAR(organs[99].radius / std::sqrt(100.0), rho, 1e-12);
}

TEST(OrganFilling, DomeGetsEqualAreasPerOrgan) {
  // A hemisphere of radius R as a fine polyline from the apex.
  const double R = 0.01;
  std::vector<Eigen::Vector2d> dome;
  const int segments = 2000;
  for (int i = 0; i <= segments; ++i) {
    const double a = 0.5 * M_PI * i / segments;
    dome.emplace_back(R * std::sin(a), R * std::cos(a));
  }
  const double length = 0.5 * M_PI * R;
  const double rho = 0.0006;
  const std::vector<FilledOrgan> organs =
      FillSurfaceOfRevolution(dome, 0.0, length, [rho](double) { return rho; });
  const double cap = M_PI * rho * rho;
  // Hemisphere area 2 pi R^2 over pi rho^2 per organ.
  EXPECT_NEAR(static_cast<double>(organs.size()), 2 * M_PI * R * R / cap, 1.0);
  double previous = 0.0;
  for (size_t k = 0; k < organs.size(); ++k) {
    const double band =
        SurfaceOfRevolutionArea(dome, previous, organs[k].arc_length);
    ASSERT_NEAR(band / cap, 1.0, 0.01) << k;
    // Against the exact sphere: cap area 2 pi R^2 (1 - cos(s / R)) = (k + 1) pi
    // rho^2.
    const double exact =
        R * std::acos(1.0 - (k + 1) * cap / (2 * M_PI * R * R));
    ASSERT_NEAR(organs[k].arc_length / exact, 1.0, 0.01) << k;
    previous = organs[k].arc_length;
  }
}

TEST(OrganFilling, BandAndBoundsAndPositionalRadius) {
  const std::vector<Eigen::Vector2d> disk = {{0.0, 0.0}, {1.0, 0.0}};
  OrganFillingOptions options;
  options.max_organs = 10;
  std::vector<FilledOrgan> organs = FillSurfaceOfRevolution(
      disk, 0.5, 1.0, [](double) { return 0.05; }, options);
  EXPECT_EQ(organs.size(), 10u);
  for (const FilledOrgan& o : organs) EXPECT_GE(o.radius, 0.5);
  // In an annulus [a, 1]: pi (r_k^2 - a^2) = (k + 1) pi rho^2.
  EXPECT_NEAR(organs[3].radius, std::sqrt(0.25 + 4 * 0.0025), 1e-12);
  // Organs growing with the distance from the apex (a positional function).
  organs = FillSurfaceOfRevolution(disk, 0.0, 1.0,
                                   [](double s) { return 0.01 + 0.05 * s; });
  ASSERT_GT(organs.size(), 10u);
  EXPECT_GT(organs.back().organ_radius, organs.front().organ_radius);
  EXPECT_THROW(
      FillSurfaceOfRevolution(disk, 0.5, 0.2, [](double) { return 0.1; }),
      std::invalid_argument);
  EXPECT_THROW(
      FillSurfaceOfRevolution(disk, 0.0, 1.0, [](double) { return 0.0; }),
      std::invalid_argument);
  EXPECT_THROW(
      FillSurfaceOfRevolution({{0, 0}}, 0.0, 1.0, [](double) { return 0.1; }),
      std::invalid_argument);
  // The work is bounded whatever the radius.
  organs = FillSurfaceOfRevolution(disk, 0.0, 1.0, [](double) { return 1e-9; });
  EXPECT_EQ(static_cast<int>(organs.size()), OrganFillingOptions().limit);
}

}  // namespace
}  // namespace flower
}  // namespace plantkit
