#include "plantkit/fitting/plant_law_fit.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>

#include "common/test_util.h"

namespace plantkit {
namespace {

// Three straight axes whose internodes follow the seed's apple law exactly:
// length(rank) = -0.06 r^2 + 0.821 r + 3.707 cm, rank 1 at the tip.
PlantGraph SeedLawTree() {
  auto law = [](int r) { return (-0.06 * r * r + 0.821 * r + 3.707) / 100.0; };
  PlantGraph g;
  const int root = g.AddRoot({0, 0, 0});
  int node = root;
  const int kTrunk = 12;
  double z = 0;
  std::vector<int> trunk;
  for (int r = kTrunk; r >= 1; --r) {
    z += law(r);
    node = g.AddNode(node, EdgeType::kSuccessor, {0, 0, z});
    trunk.push_back(node);
  }
  for (int b = 0; b < 2; ++b) {
    const int base = trunk[3 + 4 * b];
    Eigen::Vector3d p = g.node(base).position;
    int n = base;
    const int len = 8 + 4 * b;
    for (int r = len; r >= 1; --r) {
      p.x() += law(r);
      n = g.AddNode(n, r == len ? EdgeType::kBranch : EdgeType::kSuccessor, p,
                    0.0, BranchType::kShoot);
    }
  }
  return g;
}

TEST(PlantLawFitTest, RecoversTheLawTheTreeWasBuiltWith) {
  const std::string dir = testing::TempDir("plant_law_fit");
  PlantLawFitOptions o;
  o.report_path = dir + "/internodes.html";
  o.fit_json_path = dir + "/fit.json";
  PlantLawFitSummary s;
  ASSERT_TRUE(FitPlantLaw(SeedLawTree(), o, &s).ok());
  ASSERT_TRUE(s.fit.converged) << s.fit.message;
  EXPECT_EQ(s.fit.n, 12 + 8 + 12);
  EXPECT_NEAR(s.fit.parameters[0], -0.06, 1e-9);
  EXPECT_NEAR(s.fit.parameters[1], 0.821, 1e-8);
  EXPECT_NEAR(s.fit.parameters[2], 3.707, 1e-8);
  EXPECT_EQ(s.role, "internode_length");
  EXPECT_EQ(s.law.model, "quadratic");
  // The law is held in SI and declares the data's unit for the file.
  EXPECT_EQ(s.law.y_unit, "m");
  EXPECT_EQ(s.law.file_y_unit, "cm");
  EXPECT_DOUBLE_EQ(s.law.Get("p2"), s.fit.parameters[1] / 100.0);
  EXPECT_EQ(s.law.file_values, s.fit.parameters);
  struct stat st;
  EXPECT_EQ(::stat(o.report_path.c_str(), &st), 0);
  EXPECT_EQ(::stat(o.fit_json_path.c_str(), &st), 0);
  o.what = "leaf-inclination";
  EXPECT_FALSE(FitPlantLaw(SeedLawTree(), o, &s).ok());  // no leaves digitized
  o.what = "volume";
  EXPECT_FALSE(FitPlantLaw(SeedLawTree(), o, &s).ok());
}

}  // namespace
}  // namespace plantkit
