#include "plantkit/modeling/flower/stroke_lift.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace plantkit {
namespace flower {
namespace {

TEST(StrokeLift, SineStrokeBecomesAHelixOfConstantRadius) {
  // x = r sin(w y) over two full turns: a helix of radius r about the y axis.
  const double r = 1.0, w = 2.0;
  std::vector<Eigen::Vector2d> stroke;
  for (int i = 0; i <= 400; ++i) {
    const double y = 2.0 * M_PI * i / 400;
    stroke.emplace_back(r * std::sin(w * y), y);
  }
  StrokeLiftOptions options;
  options.samples = 2001;
  const LiftedStroke lifted = LiftStroke(stroke, options);
  EXPECT_TRUE(lifted.parameterized_by_height);
  EXPECT_NEAR(lifted.curvature, r * w * w, 0.01 * r * w * w);
  // Axis: the mean depth (X = stroke x, Y = depth, Z = stroke y).
  double mean = 0.0;
  for (const Eigen::Vector3d& p : lifted.points) mean += p.y();
  mean /= lifted.points.size();
  double lo = 1e9, hi = 0.0;
  for (const Eigen::Vector3d& p : lifted.points) {
    const double radius = std::hypot(p.x(), p.y() - mean);
    lo = std::min(lo, radius);
    hi = std::max(hi, radius);
  }
  EXPECT_NEAR(lo, r, 0.02 * r);
  EXPECT_NEAR(hi, r, 0.02 * r);
  EXPECT_NEAR(lifted.points.front().y(), 0.0, 1e-12);
  EXPECT_NEAR(lifted.points.back().y(), 0.0, 1e-9);
}

TEST(StrokeLift, FlippingWhereXppChangesSignWouldBreakTheHelix) {
  // The peaks of |x''| are where z'' must vanish: depth is largest where the
  // stroke crosses its axis (x = 0) and zero at the stroke's extremes.
  std::vector<Eigen::Vector2d> stroke;
  for (int i = 0; i <= 200; ++i) {
    const double y = 2.0 * M_PI * i / 200;
    stroke.emplace_back(0.5 * std::sin(y), y);
  }
  const LiftedStroke lifted = LiftStroke(stroke);
  double mean = 0.0;
  for (const Eigen::Vector3d& p : lifted.points) mean += p.y();
  mean /= lifted.points.size();
  for (const Eigen::Vector3d& p : lifted.points) {
    EXPECT_NEAR(std::hypot(p.x(), p.y() - mean), 0.5, 0.02 * 0.5);
  }
}

TEST(StrokeLift, StraightStrokesStayStraightAndFlat) {
  for (const std::vector<Eigen::Vector2d>& stroke :
       {std::vector<Eigen::Vector2d>{{0.0, 0.0}, {0.0, 1.0}},
        std::vector<Eigen::Vector2d>{{0.0, 0.0}, {0.3, 0.5}, {0.6, 1.0}}}) {
    const LiftedStroke lifted = LiftStroke(stroke);
    EXPECT_NEAR(lifted.curvature, 0.0, 1e-9);
    const Eigen::Vector3d a = lifted.points.front(), b = lifted.points.back();
    for (const Eigen::Vector3d& p : lifted.points) {
      EXPECT_NEAR(p.y(), 0.0, 1e-12);
      EXPECT_NEAR((p - a).cross(b - a).norm(), 0.0, 1e-9);
    }
  }
}

TEST(StrokeLift, OverhangingStrokesUseArcLengthAndBadInputThrows) {
  const LiftedStroke lifted = LiftStroke({{0, 0}, {1, 1}, {2, 0.5}, {3, 2}});
  EXPECT_FALSE(lifted.parameterized_by_height);
  for (const Eigen::Vector3d& p : lifted.points) EXPECT_TRUE(p.allFinite());
  EXPECT_THROW(LiftStroke({{0, 0}}), std::invalid_argument);
  EXPECT_THROW(LiftStroke({{0, 0}, {0, 0}}), std::invalid_argument);
  EXPECT_THROW(LiftStroke({{0, 0}, {NAN, 1}}), std::invalid_argument);
  StrokeLiftOptions bad;
  bad.samples = 3;
  EXPECT_THROW(LiftStroke({{0, 0}, {0, 1}}, bad), std::invalid_argument);
}

}  // namespace
}  // namespace flower
}  // namespace plantkit
