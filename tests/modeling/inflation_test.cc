#include "plantkit/modeling/flower/inflation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

namespace plantkit {
namespace flower {
namespace {

std::vector<Eigen::Vector2d> Ellipse(double a, double b, int n) {
  std::vector<Eigen::Vector2d> p;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n;
    p.emplace_back(a * std::cos(t), b * std::sin(t));
  }
  return p;
}

// Each undirected edge used by exactly two triangles, in opposite directions.
bool Watertight(const TriangleMesh& mesh) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (size_t t = 0; t < mesh.indices.size(); t += 3) {
    for (int k = 0; k < 3; ++k) {
      ++directed[{mesh.indices[t + k], mesh.indices[t + (k + 1) % 3]}];
    }
  }
  for (const auto& e : directed) {
    if (e.second != 1) return false;
    auto it = directed.find({e.first.second, e.first.first});
    if (it == directed.end() || it->second != 1) return false;
  }
  return true;
}

TEST(Inflation, WideRegionsFatNarrowRegionsThin) {
  // A blob joined to a thin neck: the blob inflates higher than the neck.
  std::vector<Eigen::Vector2d> clean;
  const double neck_half = 0.0005, radius = 0.003, center = 0.013;
  const double delta = std::asin(neck_half / radius);
  for (int i = 0; i < 20; ++i) clean.emplace_back(neck_half, 0.01 * i / 20);
  for (int i = 0; i <= 40; ++i) {
    const double t = -M_PI / 2 + delta + (2 * M_PI - 2 * delta) * i / 40;
    clean.emplace_back(radius * std::cos(t), center + radius * std::sin(t));
  }
  for (int i = 19; i >= 0; --i) clean.emplace_back(-neck_half, 0.01 * i / 20);
  TriangleMesh mesh;
  InflationSummary summary;
  InflationOptions options;
  options.subdivisions = 2;
  const Status s =
      InflateOutline(Ellipse(0.004, 0.002, 48), options, &mesh, &summary);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_TRUE(Watertight(mesh));
  EXPECT_GT(summary.sleeve + summary.junction, 0);
  EXPECT_EQ(summary.triangles_2d, 46);  // n - 2 triangles of a convex polygon
  double zmax = 0.0, zmin = 0.0;
  for (const Eigen::Vector3f& p : mesh.positions)
    zmax = std::max<double>(zmax, p.z()), zmin = std::min<double>(zmin, p.z());
  // About the half-width (the chordal axis height) and mirrored.
  EXPECT_GT(zmax, 0.0012);
  EXPECT_LT(zmax, 0.0025);
  EXPECT_NEAR(zmin, -zmax, 1e-9);
  // Blob and neck.
  const Status t = InflateOutline(clean, options, &mesh, &summary);
  ASSERT_TRUE(t.ok()) << t.message();
  EXPECT_TRUE(Watertight(mesh));
  double neck = 0.0, blob = 0.0;
  for (const Eigen::Vector3f& p : mesh.positions) {
    if (p.y() > 0.002 && p.y() < 0.008) neck = std::max<double>(neck, p.z());
    if (p.y() > 0.012) blob = std::max<double>(blob, p.z());
  }
  EXPECT_GT(blob, 3.0 * neck);
  EXPECT_LT(neck, 0.0008);
}

TEST(Inflation, BadOutlinesAreRefused) {
  TriangleMesh mesh;
  EXPECT_FALSE(
      InflateOutline({{0, 0}, {1, 0}}, InflationOptions(), &mesh).ok());
  EXPECT_FALSE(
      InflateOutline({{0, 0}, {1, 0}, {2, 0}}, InflationOptions(), &mesh).ok());
  // A bow tie crosses itself.
  const Status s = InflateOutline({{0, 0}, {2, 2}, {2, 0}, {0, 1}},
                                  InflationOptions(), &mesh);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("cross"), std::string::npos) << s.message();
  InflationOptions bad;
  bad.subdivisions = 9;
  EXPECT_FALSE(InflateOutline(Ellipse(1, 1, 8), bad, &mesh).ok());
  // Clockwise outlines inflate the same way.
  std::vector<Eigen::Vector2d> cw = Ellipse(1, 0.5, 16);
  std::reverse(cw.begin(), cw.end());
  EXPECT_TRUE(InflateOutline(cw, InflationOptions(), &mesh).ok());
  EXPECT_TRUE(Watertight(mesh));
}

}  // namespace
}  // namespace flower
}  // namespace plantkit
