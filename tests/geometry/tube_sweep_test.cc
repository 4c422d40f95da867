#include "plantkit/geometry/tube_sweep.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace plantkit {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Straight sections along +Z from z = 0 to `length`, radius r (the last one
// `tip_radius`).
std::vector<TubeSection> Straight(int n, double length, double r) {
  std::vector<TubeSection> s(n);
  for (int i = 0; i < n; ++i) {
    s[i].center = Eigen::Vector3d(0.1, -0.2, length * i / (n - 1));
    s[i].radius = r;
    s[i].v = s[i].center.z();
  }
  return s;
}

// Signed volume enclosed by the triangles (divergence theorem); for a closed,
// outward-oriented surface it is the volume.
double SignedVolume(const TriangleMesh& m) {
  double v = 0.0;
  for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const Eigen::Vector3d a = m.positions[m.indices[t]].cast<double>();
    const Eigen::Vector3d b = m.positions[m.indices[t + 1]].cast<double>();
    const Eigen::Vector3d c = m.positions[m.indices[t + 2]].cast<double>();
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

TEST(TubeSweep, ClosedCylinderHasThePrismVolumeAndRadialNormals) {
  TubeSweepOptions o;
  o.horizon_division = 16;
  o.base_cap = true;
  const std::vector<TubeSection> s = Straight(5, 0.8, 0.05);
  TriangleMesh m;
  TubeSweeper(16).Append(s, o, &m);
  ASSERT_EQ(m.num_vertices(), TubeVertexCount(o, 5));
  ASSERT_EQ(m.num_triangles(), TubeTriangleCount(o, 5));
  EXPECT_EQ(m.num_vertices(), 5 * 17 + 17 + 17);
  EXPECT_EQ(m.num_triangles(), 2 * 16 * 4 + 16 + 16);
  ASSERT_EQ(m.uvs.size(), m.positions.size());
  // A 16-gon prism: area (h / 2) r^2 sin(2 pi / h).
  const double area = 8.0 * 0.05 * 0.05 * std::sin(2.0 * kPi / 16.0);
  EXPECT_NEAR(SignedVolume(m), area * 0.8, 1e-7);
  // Ring vertices (after the base cap) sit on the circle, normals radial.
  for (int k = 17; k < 17 + 5 * 17; ++k) {
    const Eigen::Vector3f p = m.positions[k];
    const Eigen::Vector2f radial(p.x() - 0.1f, p.y() + 0.2f);
    EXPECT_NEAR(radial.norm(), 0.05, 1e-6);
    EXPECT_NEAR(m.normals[k].z(), 0.0, 1e-6);
    EXPECT_NEAR(m.normals[k].head<2>().dot(radial.normalized()), 1.0, 1e-6);
  }
}

TEST(TubeSweep, ObliqueCutKeepsTheVolumeAndTiltsTheCap) {
  // Cutting the top by a plane through the tip centre removes as much as it
  // adds: same volume as the square cut.
  TubeSweepOptions o;
  o.horizon_division = 24;
  o.base_cap = true;
  o.tip_cut_tan = std::tan(30.0 * kPi / 180.0);
  TriangleMesh m;
  TubeSweeper(24).Append(Straight(3, 0.5, 0.04), o, &m);
  const double area = 12.0 * 0.04 * 0.04 * std::sin(2.0 * kPi / 24.0);
  EXPECT_NEAR(SignedVolume(m), area * 0.5, 1e-7);
  // The cap normal (last h + 1 vertices) is T - tan N normalized.
  const Eigen::Vector3f n = m.normals.back();
  const Eigen::Vector3d expected =
      (Eigen::Vector3d::UnitZ() - o.tip_cut_tan * Eigen::Vector3d::UnitX())
          .normalized();
  EXPECT_LT((n.cast<double>() - expected).norm(), 1e-6);
}

TEST(TubeSweep, ApexMakesAConeWithTheConeVolume) {
  TubeSweepOptions o;
  o.horizon_division = 32;
  o.base_cap = true;
  o.tip = TubeTip::kApex;
  std::vector<TubeSection> s = Straight(2, 0.3, 0.06);
  s[0].radius_slope = -0.06 / 0.3;
  TriangleMesh m;
  TubeSweeper(32).Append(s, o, &m);
  EXPECT_EQ(m.num_triangles(), 32 + 32);  // base cap + fan
  EXPECT_EQ(m.num_vertices(), TubeVertexCount(o, 2));
  const double area = 16.0 * 0.06 * 0.06 * std::sin(2.0 * kPi / 32.0);
  EXPECT_NEAR(SignedVolume(m), area * 0.3 / 3.0, 1e-7);
  // Apex normals lean up by the cone's half-angle.
  const double up = std::sin(std::atan(0.06 / 0.3));
  EXPECT_NEAR(m.normals.back().z(), up, 1e-6);
}

TEST(TubeSweep, WriteAtOffsetsEqualsAppend) {
  TubeSweepOptions o;
  o.horizon_division = 6;
  o.texture_coordinates = false;
  const TubeSweeper sweeper(6);
  const std::vector<TubeSection> a = Straight(3, 0.2, 0.01);
  std::vector<TubeSection> b = Straight(4, 0.3, 0.02);
  for (TubeSection& g : b) g.center.x() += 1.0;
  TriangleMesh appended;
  sweeper.Append(a, o, &appended);
  sweeper.Append(b, o, &appended);
  TriangleMesh written;
  const long long na = TubeVertexCount(o, 3), nb = TubeVertexCount(o, 4);
  written.positions.resize(na + nb);
  written.normals.resize(na + nb);
  written.indices.resize(3 *
                         (TubeTriangleCount(o, 3) + TubeTriangleCount(o, 4)));
  sweeper.Write(b, o, &written, na, 3 * TubeTriangleCount(o, 3));
  sweeper.Write(a, o, &written, 0, 0);
  EXPECT_TRUE(written.uvs.empty());
  EXPECT_EQ(written.positions, appended.positions);
  EXPECT_EQ(written.normals, appended.normals);
  EXPECT_EQ(written.indices, appended.indices);
}

TEST(TubeSweep, BrokenPreconditionsThrow) {
  EXPECT_THROW(TubeSweeper(2), std::invalid_argument);
  TubeSweepOptions o;
  o.horizon_division = 8;
  TriangleMesh m;
  EXPECT_THROW(TubeSweeper(8).Append(std::vector<TubeSection>(1), o, &m),
               std::invalid_argument);
  EXPECT_THROW(TubeSweeper(12).Append(Straight(3, 1, 1), o, &m),
               std::invalid_argument);
  TriangleMesh small;
  small.positions.resize(3);
  small.normals.resize(3);
  small.uvs.resize(3);
  EXPECT_THROW(TubeSweeper(8).Write(Straight(3, 1, 1), o, &small, 0, 0),
               std::invalid_argument);
}

}  // namespace
}  // namespace plantkit
