#include "plantkit/geometry/ray_query.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <optional>
#include <random>
#include <stdexcept>

namespace plantkit {
namespace {

// Independent reference: Moller-Trumbore in double on every triangle. Returns
// the hit parameter t in [0, t_max] along `d` from `o`, or nothing; `margin`
// reports how close the answer was to flipping (barycentric or t near an
// edge), so the test skips cases a float engine may legitimately decide
// either way.
std::optional<double> BruteHit(const Eigen::Vector3d& o,
                               const Eigen::Vector3d& d,
                               const Eigen::Vector3d& a,
                               const Eigen::Vector3d& b,
                               const Eigen::Vector3d& c,
                               double t_max,
                               double* margin) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  const Eigen::Vector3d p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-14) return std::nullopt;
  const Eigen::Vector3d s = o - a;
  const double u = s.dot(p) / det;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = d.dot(q) / det;
  const double t = e2.dot(q) / det;
  const double scale = d.norm();
  *margin = std::min({*margin, std::abs(u), std::abs(v), std::abs(1 - u - v),
                      std::abs(t) * scale, std::abs(t_max - t) * scale});
  if (u < 0 || v < 0 || u + v > 1 || t < 0 || t > t_max) return std::nullopt;
  return t;
}

struct Soup {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<std::uint32_t> indices;
  std::vector<int> groups;
  Eigen::Vector3d V(int t, int k) const {
    return vertices[indices[3 * t + k]].cast<double>();
  }
};

// Small random triangles ("leaves") in a 1 m box, 4 triangles per group.
Soup RandomSoup(int n, unsigned seed) {
  Soup soup;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> box(-0.5f, 0.5f), small(-0.08f, 0.08f);
  for (int t = 0; t < n; ++t) {
    const Eigen::Vector3f centre(box(rng), box(rng), box(rng));
    for (int k = 0; k < 3; ++k) {
      soup.indices.push_back(static_cast<std::uint32_t>(soup.vertices.size()));
      soup.vertices.push_back(
          centre + Eigen::Vector3f(small(rng), small(rng), small(rng)));
    }
    soup.groups.push_back(t / 4);
  }
  return soup;
}

class RayQueryEngines : public ::testing::TestWithParam<RayEngine> {};

TEST_P(RayQueryEngines, SegmentsAgreeWithBruteForce) {
  const Soup soup = RandomSoup(400, 3);
  RayQuery::Options options;
  options.engine = GetParam();
  const RayQuery query(soup.vertices, soup.indices, soup.groups, options);
  ASSERT_EQ(query.num_triangles(), 400);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.7, 0.7);
  int compared = 0, occluded = 0;
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector3d from(u(rng), u(rng), u(rng));
    const Eigen::Vector3d to(u(rng), u(rng), u(rng));
    const int ignore = i % 3 == 0 ? -1 : static_cast<int>(i % 100);
    double margin = 1.0;
    bool expected = false;
    for (int t = 0; t < query.num_triangles(); ++t) {
      if (soup.groups[t] == ignore) continue;
      expected |= BruteHit(from, to - from, soup.V(t, 0), soup.V(t, 1),
                           soup.V(t, 2), 1.0, &margin)
                      .has_value();
    }
    if (margin < 1e-4) continue;  // a float engine may decide either way
    ++compared;
    occluded += expected;
    EXPECT_EQ(query.SegmentOccluded(from, to, ignore), expected) << i;
  }
  EXPECT_GT(compared, 2500);
  EXPECT_GT(occluded, 300);  // the test exercises both answers
  EXPECT_LT(occluded, compared - 300);
}

TEST_P(RayQueryEngines, FirstHitIsTheNearestTriangle) {
  const Soup soup = RandomSoup(300, 5);
  RayQuery::Options options;
  options.engine = GetParam();
  const RayQuery query(soup.vertices, soup.indices, soup.groups, options);
  std::mt19937 rng(17);
  std::normal_distribution<double> n(0.0, 1.0);
  int hits = 0;
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d origin(0.3 * n(rng), 0.3 * n(rng), -1.0);
    const Eigen::Vector3d dir =
        Eigen::Vector3d(0.2 * n(rng), 0.2 * n(rng), 1.0) * 3.0;  // not unit
    const int ignore = i % 2 ? 7 : -1;
    double margin = 1.0;
    double best = std::numeric_limits<double>::infinity();
    int best_t = -1;
    for (int t = 0; t < query.num_triangles(); ++t) {
      if (soup.groups[t] == ignore) continue;
      const auto hit = BruteHit(origin, dir.normalized(), soup.V(t, 0),
                                soup.V(t, 1), soup.V(t, 2), 2.5, &margin);
      if (hit && *hit < best) {
        best = *hit;
        best_t = t;
      }
    }
    if (margin < 1e-4) continue;
    RayHit hit;
    const bool found = query.FirstHit(origin, dir, 2.5, &hit, ignore);
    ASSERT_EQ(found, best_t >= 0) << i;
    if (!found) continue;
    ++hits;
    EXPECT_NEAR(hit.distance, best, 1e-5) << i;
    EXPECT_EQ(hit.group, soup.groups[hit.triangle]);
    EXPECT_NE(hit.group, ignore);
  }
  EXPECT_GT(hits, 100);
}

// A unit square at z = 1 over the origin: the group of a leaf does not
// occlude its own segments, the square blocks a vertical segment through it
// and not one that stops short or passes beside it.
TEST_P(RayQueryEngines, SquareLeafAndOwnGroup) {
  const std::vector<Eigen::Vector3f> v = {
      {-0.5f, -0.5f, 1}, {0.5f, -0.5f, 1}, {0.5f, 0.5f, 1}, {-0.5f, 0.5f, 1}};
  const std::vector<std::uint32_t> idx = {0, 1, 2, 0, 2, 3};
  RayQuery::Options options;
  options.engine = GetParam();
  const RayQuery q(v, idx, {4, 4}, options);
  EXPECT_TRUE(q.SegmentOccluded({0.1, 0.2, 0}, {0.1, 0.2, 2}));
  EXPECT_FALSE(q.SegmentOccluded({0.1, 0.2, 0}, {0.1, 0.2, 2}, 4));
  EXPECT_TRUE(q.SegmentOccluded({0.1, 0.2, 0}, {0.1, 0.2, 2}, 3));
  EXPECT_FALSE(q.SegmentOccluded({0.1, 0.2, 0}, {0.1, 0.2, 0.9}));
  EXPECT_FALSE(q.SegmentOccluded({0.7, 0.2, 0}, {0.7, 0.2, 2}));
  std::vector<std::uint8_t> occluded;
  q.SegmentsOccluded({{0, 0, 0}, {2, 0, 0}}, {{0, 0, 3}, {2, 0, 3}}, {},
                     &occluded);
  EXPECT_EQ(occluded, (std::vector<std::uint8_t>{1, 0}));
  RayHit hit;
  ASSERT_TRUE(q.FirstHit({0.2, 0.2, 0}, {0, 0, 5}, 10.0, &hit));
  EXPECT_NEAR(hit.distance, 1.0, 1e-6);
  EXPECT_EQ(hit.group, 4);
  EXPECT_FALSE(q.FirstHit({0.2, 0.2, 0}, {0, 0, 1}, 0.5, &hit));
}

INSTANTIATE_TEST_SUITE_P(BothEngines,
                         RayQueryEngines,
                         ::testing::Values(RayEngine::kEmbree,
                                           RayEngine::kCgalAabb),
                         [](const auto& info) {
                           return std::string(ToString(info.param));
                         });

TEST(RayQuery, EmptyAndBadInput) {
  const RayQuery empty;
  EXPECT_FALSE(empty.SegmentOccluded({0, 0, 0}, {1, 1, 1}));
  EXPECT_EQ(empty.num_triangles(), 0);
  const std::vector<Eigen::Vector3f> v = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_THROW(RayQuery(v, {0, 1, 3}, {}, RayQuery::Options()),
               std::invalid_argument);
  EXPECT_THROW(RayQuery(v, {0, 1}, {}, RayQuery::Options()),
               std::invalid_argument);
  EXPECT_THROW(RayQuery(v, {0, 1, 2}, {1, 2}, RayQuery::Options()),
               std::invalid_argument);
  const std::vector<Eigen::Vector3f> bad = {
      {0, 0, 0}, {1, 0, 0}, {0, std::nanf(""), 0}};
  EXPECT_THROW(RayQuery(bad, {0, 1, 2}, {}, RayQuery::Options()),
               std::invalid_argument);
  RayEngine e;
  EXPECT_TRUE(FromString("cgal_aabb", &e));
  EXPECT_EQ(e, RayEngine::kCgalAabb);
  EXPECT_FALSE(FromString("optix", &e));
}

}  // namespace
}  // namespace plantkit
