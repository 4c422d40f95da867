// The MTG writer's column layout stays linear in the plant whatever the branch
// order (it used to pad every line to the deepest order: 461 kB -> 400 MB),
// and what it writes reads back as the same plant.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "plantkit/data_formats/mtg.h"
#include "plantkit/reconstruct/plant_from_mtg.h"

namespace plantkit {
namespace {

// Each node a branch of the previous one: branch order n - 1.
PlantGraph BranchChain(int n) {
  PlantGraph g;
  int last = g.AddRoot({0, 0, 0}, 0.01);
  for (int i = 1; i < n; ++i) {
    last = g.AddNode(last, i == 1 ? EdgeType::kSuccessor : EdgeType::kBranch,
                     {0.001 * i, 0.0005 * (i % 7), 0.002 * i}, 0.0);
  }
  return g;
}

// A random tree: every new node is a successor (if free) or a branch of a
// random earlier node.
PlantGraph RandomPlant(int n, unsigned seed) {
  std::mt19937 rng(seed);
  PlantGraph g;
  g.AddRoot({0, 0, 0}, 0.02);
  std::vector<bool> has_successor(1, false);
  for (int i = 1; i < n; ++i) {
    // The root bears only the trunk.
    const int parent =
        i == 1 ? 0 : std::uniform_int_distribution<int>(1, i - 1)(rng);
    const Eigen::Vector3d p =
        g.node(parent).position + Eigen::Vector3d(0.01 * (rng() % 5),
                                                  0.01 * (rng() % 3),
                                                  0.02 + 0.001 * (rng() % 9));
    if (!has_successor[parent] && (parent == 0 || rng() % 3 != 0)) {
      g.AddNode(parent, EdgeType::kSuccessor, p, 0.0);
      has_successor[parent] = true;
    } else {
      g.AddNode(parent, EdgeType::kBranch, p, 0.0);
    }
    has_successor.push_back(false);
  }
  return g;
}

PlantGraph ReadBack(const std::string& text) {
  MtgDocument doc;
  Status s = ParseMtg(text, "written.mtg", &doc);
  EXPECT_TRUE(s.ok()) << s.ToString();
  PlantGraph g;
  PlantFromMtgOptions options;
  s = PlantGraphFromMtg(doc, options, &g, nullptr);
  EXPECT_TRUE(s.ok()) << s.ToString();
  return g;
}

std::vector<std::array<double, 3>> SortedPositions(const PlantGraph& g) {
  std::vector<std::array<double, 3>> out;
  for (int i = 0; i < g.size(); ++i) {
    const Eigen::Vector3d& p = g.node(i).position;
    out.push_back({std::round(p.x() * 1e4), std::round(p.y() * 1e4),
                   std::round(p.z() * 1e4)});
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(MtgWriterLayoutTest, DeepBranchOrderDoesNotPadEveryLine) {
  const int n = 3000;
  const PlantGraph g = BranchChain(n);
  ASSERT_EQ(g.MaxBranchOrder(), n - 2);
  const std::string text = MtgToString(g);
  // Was n x order TABs (about 9 MB here); a line is now a few dozen bytes.
  EXPECT_LT(text.size(), 120u * n) << text.size();
  const PlantGraph back = ReadBack(text);
  ASSERT_EQ(back.size(), g.size());
  EXPECT_EQ(back.MaxBranchOrder(), g.MaxBranchOrder());
  EXPECT_NEAR(back.TotalLength(), g.TotalLength(), 1e-6 * g.TotalLength());
}

TEST(MtgWriterLayoutTest, DeepOrderOfAxesGoingOnAfterBranchesStaysLinear) {
  // Each axis bears the next one and goes on after it: OpenAlea's layout
  // (successor last in the column) would need one column per order, so the
  // writer takes the compact one.
  const int n = 3000;
  PlantGraph g;
  int last = g.AddRoot({0, 0, 0}, 0.01);
  last = g.AddNode(last, EdgeType::kSuccessor, {0, 0, 0.01}, 0.0);
  for (int i = 2; i < n; i += 2) {
    g.AddNode(last, EdgeType::kSuccessor, {0.001 * i, 0.0, 0.002 * i}, 0.0);
    last =
        g.AddNode(last, EdgeType::kBranch, {0.001 * i, 0.001, 0.002 * i}, 0.0);
  }
  ASSERT_GT(g.MaxBranchOrder(), 1000);
  const std::string text = MtgToString(g);
  EXPECT_LT(text.size(), 120u * n) << text.size();
  const PlantGraph back = ReadBack(text);
  ASSERT_EQ(back.size(), g.size());
  EXPECT_EQ(back.MaxBranchOrder(), g.MaxBranchOrder());
  EXPECT_EQ(SortedPositions(back), SortedPositions(g));
}

TEST(MtgWriterLayoutTest, RandomPlantsReadBackWithTheSameTopology) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const PlantGraph g = RandomPlant(2000, seed);
    const std::string text = MtgToString(g);
    EXPECT_LT(text.size(), 150u * g.size());
    const PlantGraph back = ReadBack(text);
    ASSERT_EQ(back.size(), g.size()) << "seed " << seed;
    EXPECT_EQ(back.MaxBranchOrder(), g.MaxBranchOrder()) << "seed " << seed;
    EXPECT_EQ(back.Axes().size(), g.Axes().size()) << "seed " << seed;
    EXPECT_NEAR(back.TotalLength(), g.TotalLength(), 1e-6 * g.TotalLength());
    EXPECT_EQ(SortedPositions(back), SortedPositions(g)) << "seed " << seed;
  }
}

}  // namespace
}  // namespace plantkit
