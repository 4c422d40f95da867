#include "plantkit/geometry/kd_tree.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

namespace plantkit {
namespace {

std::vector<Eigen::Vector3d> RandomCloud(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> box(-1.0, 1.0);
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < n; ++i) p.emplace_back(box(rng), box(rng), box(rng));
  // Exact duplicates and points on a lattice make ties.
  for (int i = 0; i < n / 10; ++i) p.push_back(p[i]);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) p.emplace_back(0.1 * i, 0.1 * j, 0.0);
  return p;
}

// Brute force: (squared distance, index), sorted.
std::vector<std::pair<double, int>> Brute(const std::vector<Eigen::Vector3d>& p,
                                          const Eigen::Vector3d& q) {
  std::vector<std::pair<double, int>> r;
  for (int i = 0; i < static_cast<int>(p.size()); ++i)
    r.emplace_back((p[i] - q).squaredNorm(), i);
  std::sort(r.begin(), r.end());
  return r;
}

TEST(KdTreeTest, NearestMatchesBruteForce) {
  const std::vector<Eigen::Vector3d> p = RandomCloud(2000, 1);
  const KdTree tree(p);
  ASSERT_EQ(tree.size(), static_cast<int>(p.size()));
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> box(-1.2, 1.2);
  for (int t = 0; t < 200; ++t) {
    const Eigen::Vector3d q(box(rng), box(rng), box(rng));
    const auto brute = Brute(p, q);
    for (int k : {1, 7, 30}) {
      std::vector<int> idx;
      std::vector<double> d2;
      tree.Nearest(q, k, &idx, &d2);
      ASSERT_EQ(idx.size(), static_cast<size_t>(k));
      for (int i = 0; i < k; ++i) {
        // Same distances as brute force (the set may differ only among
        // points tied at the k-th distance).
        EXPECT_EQ(d2[i], brute[i].first) << t << " " << k << " " << i;
        EXPECT_EQ(d2[i], (p[idx[i]] - q).squaredNorm());
        if (i > 0) {
          EXPECT_TRUE(d2[i - 1] < d2[i] ||
                      (d2[i - 1] == d2[i] && idx[i - 1] < idx[i]));
        }
      }
    }
  }
}

TEST(KdTreeTest, DuplicatesComeOutInIndexOrder) {
  const std::vector<Eigen::Vector3d> p = RandomCloud(100, 3);
  const KdTree tree(p);
  std::vector<int> idx;
  std::vector<double> d2;
  tree.Nearest(p[4], 2, &idx, &d2);  // p[104] duplicates p[4]
  ASSERT_EQ(idx, (std::vector<int>{4, 104}));
  EXPECT_EQ(d2[0], 0.0);
  EXPECT_EQ(d2[1], 0.0);
  double d = -1;
  EXPECT_EQ(tree.NearestOne(p[104], &d), 4);
  EXPECT_EQ(d, 0.0);
}

TEST(KdTreeTest, WithinRadiusMatchesBruteForceIncludingTheBoundary) {
  const std::vector<Eigen::Vector3d> p = RandomCloud(3000, 4);
  const KdTree tree(p);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> box(-1.0, 1.0);
  for (int t = 0; t < 100; ++t) {
    const Eigen::Vector3d q(box(rng), box(rng), box(rng));
    for (double radius : {0.0, 0.05, 0.2, 0.5}) {
      std::vector<int> idx;
      std::vector<double> d2;
      tree.WithinRadius(q, radius, &idx, &d2);
      std::vector<std::pair<double, int>> expected;
      for (const auto& e : Brute(p, q))
        if (e.first <= radius * radius) expected.push_back(e);
      ASSERT_EQ(idx.size(), expected.size()) << t << " " << radius;
      for (size_t i = 0; i < idx.size(); ++i) {
        EXPECT_EQ(idx[i], expected[i].second);
        EXPECT_EQ(d2[i], expected[i].first);
      }
    }
  }
  // Lattice points exactly 0.1 apart: the radius is inclusive.
  std::vector<int> idx;
  tree.WithinRadius(Eigen::Vector3d(0.1, 0.1, 0.0), 0.1, &idx, nullptr);
  int lattice = 0;
  for (int i : idx) lattice += p[i].z() == 0.0;
  EXPECT_GE(lattice, 1);
  for (int i : idx)
    EXPECT_LE((p[i] - Eigen::Vector3d(0.1, 0.1, 0.0)).norm(), 0.1);
}

TEST(KdTreeTest, EmptyAndSmallTrees) {
  const KdTree empty;
  EXPECT_TRUE(empty.empty());
  std::vector<int> idx = {1, 2};
  empty.Nearest(Eigen::Vector3d::Zero(), 3, &idx, nullptr);
  EXPECT_TRUE(idx.empty());
  EXPECT_EQ(empty.NearestOne(Eigen::Vector3d::Zero()), -1);
  KdTree two({{0, 0, 0}, {1, 0, 0}});
  two.Nearest(Eigen::Vector3d(0.9, 0, 0), 5, &idx, nullptr);
  EXPECT_EQ(idx, (std::vector<int>{1, 0}));
  KdTree moved = std::move(two);
  EXPECT_EQ(moved.NearestOne(Eigen::Vector3d(0.2, 0, 0)), 0);
}

TEST(KdTreeTest, RejectsBadInput) {
  EXPECT_THROW(KdTree({{0, 0, std::nan("")}}), std::invalid_argument);
  const KdTree tree({{0, 0, 0}});
  std::vector<int> idx;
  EXPECT_THROW(tree.Nearest(Eigen::Vector3d::Zero(), -1, &idx, nullptr),
               std::invalid_argument);
  EXPECT_THROW(tree.WithinRadius(Eigen::Vector3d::Zero(), -0.1, &idx, nullptr),
               std::invalid_argument);
}

}  // namespace
}  // namespace plantkit
