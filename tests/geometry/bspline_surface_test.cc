#include "plantkit/geometry/bspline_surface.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "plantkit/geometry/bspline_curve.h"

namespace plantkit {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Control net on the plane z = 0.3 x - 0.2 y + 0.1, irregular in x and y.
std::vector<Eigen::Vector3d> PlanarNet(int nu, int nv) {
  std::vector<Eigen::Vector3d> net;
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      const double x = 0.1 * i + 0.02 * ((i * j) % 3);
      const double y = 0.15 * j + 0.01 * (i % 2);
      net.emplace_back(x, y, 0.3 * x - 0.2 * y + 0.1);
    }
  }
  return net;
}

TEST(BSplineSurfaceTest, BilinearPatchIsBilinearInterpolation) {
  const std::vector<Eigen::Vector3d> net = {
      {0, 0, 0}, {0, 1, 0.2}, {1, 0, 0.1}, {1, 1, 1}};
  const BSplineSurface s = BSplineSurface::Uniform(1, 1, 2, 2, net);
  for (double u : {0.0, 0.25, 0.6, 1.0}) {
    for (double v : {0.0, 0.3, 0.9, 1.0}) {
      const Eigen::Vector3d expected = (1 - u) * (1 - v) * net[0] +
                                       (1 - u) * v * net[1] +
                                       u * (1 - v) * net[2] + u * v * net[3];
      EXPECT_LT((s.Evaluate(u, v) - expected).norm(), 1e-15);
    }
  }
}

TEST(BSplineSurfaceTest, PlanarNetGivesThePlaneAndItsNormal) {
  // Bases sum to one, so an affine relation of the net holds on the surface.
  const BSplineSurface s = BSplineSurface::Uniform(3, 2, 6, 5, PlanarNet(6, 5));
  const Eigen::Vector3d plane = Eigen::Vector3d(-0.3, 0.2, 1).normalized();
  for (double u = 0.0; u <= 1.0; u += 0.1) {
    for (double v = 0.0; v <= 1.0; v += 0.1) {
      const Eigen::Vector3d p = s.Evaluate(u, v);
      EXPECT_NEAR(p.z(), 0.3 * p.x() - 0.2 * p.y() + 0.1, 1e-14);
      EXPECT_NEAR(std::abs(s.Normal(u, v).dot(plane)), 1.0, 1e-12);
    }
  }
}

TEST(BSplineSurfaceTest, DerivativesMatchFiniteDifferences) {
  std::vector<Eigen::Vector3d> net;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 6; ++j)
      net.emplace_back(0.1 * i, 0.1 * j, 0.05 * std::sin(i + 2.0 * j));
  const BSplineSurface s = BSplineSurface::Uniform(3, 3, 5, 6, net);
  const double h = 1e-6;
  for (double u : {0.1, 0.37, 0.5, 0.81}) {
    for (double v : {0.05, 0.42, 0.66, 0.93}) {
      Eigen::Vector3d du, dv;
      s.Evaluate(u, v, nullptr, &du, &dv);
      const Eigen::Vector3d fu =
          (s.Evaluate(u + h, v) - s.Evaluate(u - h, v)) / (2 * h);
      const Eigen::Vector3d fv =
          (s.Evaluate(u, v + h) - s.Evaluate(u, v - h)) / (2 * h);
      EXPECT_LT((du - fu).norm(), 1e-6);
      EXPECT_LT((dv - fv).norm(), 1e-6);
    }
  }
}

TEST(BSplineSurfaceTest, InterpolationPassesThroughTheGridOfACylinder) {
  // Half a cylinder of radius 0.2, 9 x 7 points with uneven rows.
  const int nu = 9, nv = 7;
  std::vector<Eigen::Vector3d> grid;
  for (int i = 0; i < nu; ++i) {
    const double z = 0.05 * i + 0.01 * (i % 3);
    for (int j = 0; j < nv; ++j) {
      const double a = kPi * j / (nv - 1);
      grid.emplace_back(0.2 * std::cos(a), 0.2 * std::sin(a), z);
    }
  }
  const BSplineSurface s = BSplineSurface::Interpolate(grid, nu, nv);
  ASSERT_EQ(s.parameters_u().size(), static_cast<size_t>(nu));
  ASSERT_EQ(s.parameters_v().size(), static_cast<size_t>(nv));
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      const Eigen::Vector3d p =
          s.Evaluate(s.parameters_u()[i], s.parameters_v()[j]);
      EXPECT_LT((p - grid[i * nv + j]).norm(), 1e-12) << i << " " << j;
    }
  }
  // Every row has the same chord parameters, so along v the surface is the
  // curve interpolation of the row, and between rows (straight lines along
  // z) it stays on that curve's cylinder.
  std::vector<Eigen::Vector3d> arc(grid.begin(), grid.begin() + nv);
  const BSplineCurve row = BSplineCurve::Through(arc);
  for (double u = 0.0; u <= 1.0; u += 0.05) {
    for (double v = 0.0; v <= 1.0; v += 0.05) {
      const Eigen::Vector3d p = s.Evaluate(u, v);
      EXPECT_LT((p.head<2>() - row.Evaluate(v).head<2>()).norm(), 1e-12);
      EXPECT_NEAR(p.head<2>().norm(), 0.2, 0.0005);  // 30-degree steps
    }
  }
  // The normal of the swept arc is radial.
  const Eigen::Vector3d p = s.Evaluate(0.5, 0.5);
  const Eigen::Vector3d radial(p.x(), p.y(), 0.0);
  EXPECT_NEAR(std::abs(s.Normal(0.5, 0.5).dot(radial.normalized())), 1.0, 1e-4);
}

TEST(BSplineSurfaceTest, CollapsedTipStillHasAUnitNormal) {
  // A leaf blade whose last row collapses to the tip point.
  std::vector<Eigen::Vector3d> net;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      const double w = i == 3 ? 0.0 : 0.05 * (1.0 - i / 3.0);
      net.emplace_back(0.1 * i, w * (j - 1.5), 0.01 * i * i);
    }
  }
  const BSplineSurface s = BSplineSurface::Uniform(3, 3, 4, 4, net);
  const Eigen::Vector3d tip = s.Normal(1.0, 0.5);
  const Eigen::Vector3d near = s.Normal(0.98, 0.5);
  EXPECT_NEAR(tip.norm(), 1.0, 1e-12);
  EXPECT_GT(tip.dot(near), 0.99);
}

TEST(BSplineSurfaceTest, TessellationIsConsistentlyOrientedWithUvs) {
  const BSplineSurface s = BSplineSurface::Uniform(2, 3, 4, 5, PlanarNet(4, 5));
  TriangleMesh m;
  s.Tessellate(8, 6, &m);
  ASSERT_EQ(m.num_vertices(), 9 * 7);
  ASSERT_EQ(m.num_triangles(), 2 * 8 * 6);
  ASSERT_EQ(m.uvs.size(), m.positions.size());
  EXPECT_EQ(m.uvs[0], Eigen::Vector2f(0, 0));
  EXPECT_EQ(m.uvs.back(), Eigen::Vector2f(1, 1));
  EXPECT_FLOAT_EQ(m.uvs[1 * 7 + 3].x(), 1.0f / 8);
  EXPECT_FLOAT_EQ(m.uvs[1 * 7 + 3].y(), 0.5f);
  double area = 0.0;
  for (int t = 0; t < m.num_triangles(); ++t) {
    const Eigen::Vector3f a = m.positions[m.indices[3 * t]];
    const Eigen::Vector3f b = m.positions[m.indices[3 * t + 1]];
    const Eigen::Vector3f c = m.positions[m.indices[3 * t + 2]];
    const Eigen::Vector3f face = (b - a).cross(c - a);
    area += 0.5 * face.norm();
    // Counter-clockwise about the vertex normals.
    EXPECT_GT(face.dot(m.normals[m.indices[3 * t]]), 0.0f) << t;
  }
  // The planar patch's area, by a finer tessellation.
  TriangleMesh fine;
  s.Tessellate(64, 64, &fine);
  double fine_area = 0.0;
  for (int t = 0; t < fine.num_triangles(); ++t) {
    const Eigen::Vector3f a = fine.positions[fine.indices[3 * t]];
    fine_area += 0.5 * (fine.positions[fine.indices[3 * t + 1]] - a)
                           .cross(fine.positions[fine.indices[3 * t + 2]] - a)
                           .norm();
  }
  EXPECT_NEAR(area, fine_area, 0.02 * fine_area);
}

TEST(BSplineSurfaceTest, RejectsBadInput) {
  EXPECT_THROW(BSplineSurface::Uniform(3, 3, 3, 4, PlanarNet(3, 4)),
               std::invalid_argument);
  EXPECT_THROW(BSplineSurface::Uniform(1, 1, 2, 2, PlanarNet(2, 3)),
               std::invalid_argument);
  EXPECT_THROW(
      BSplineSurface(1, 1, {0, 0, 1, 1}, {0, 0.5, 1, 1}, 2, 2, PlanarNet(2, 2)),
      std::invalid_argument);
  std::vector<Eigen::Vector3d> grid = PlanarNet(3, 3);
  grid[3] = grid[0];
  grid[4] = grid[1];
  grid[5] = grid[2];  // rows 0 and 1 coincide
  EXPECT_THROW(BSplineSurface::Interpolate(grid, 3, 3), std::invalid_argument);
  const BSplineSurface s = BSplineSurface::Uniform(1, 1, 2, 2, PlanarNet(2, 2));
  TriangleMesh m;
  EXPECT_THROW(s.Tessellate(0, 4, &m), std::invalid_argument);
}

}  // namespace
}  // namespace plantkit
