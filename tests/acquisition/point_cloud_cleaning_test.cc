#include "plantkit/acquisition/point_cloud_cleaning.h"

#include <gtest/gtest.h>

#include <random>

#include "common/test_util.h"
#include "plantkit/data_formats/point_cloud_io.h"

namespace plantkit {
namespace {

TEST(PointCloudCleaningTest, RemovesFarOutliersKeepsAttributes) {
  PointCloud c;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j)
      c.positions.emplace_back(i * 0.01, j * 0.01, 0.0);
  const int n_grid = c.size();
  for (int k = 0; k < 5; ++k) c.positions.emplace_back(5.0 + k, -3.0, 2.0 * k);
  for (int i = 0; i < c.size(); ++i) c.scalars["id"].push_back(i);
  PointCloud out;
  CleaningSummary s;
  ASSERT_TRUE(
      RemoveStatisticalOutliers(c, OutlierRemovalOptions(), &out, &s).ok());
  EXPECT_EQ(s.input_points, n_grid + 5);
  ASSERT_EQ(out.size(), n_grid);
  for (int i = 0; i < out.size(); ++i) EXPECT_EQ(out.scalars.at("id")[i], i);
  OutlierRemovalOptions bad;
  bad.mean_k = 0;
  EXPECT_EQ(RemoveStatisticalOutliers(c, bad, &out, &s).code(),
            StatusCode::kInvalidInput);
}

TEST(PointCloudCleaningTest, VoxelCentroidsAtFarCoordinates) {
  // 8 clusters of points in 0.5 m voxels, far from the origin (georeferenced
  // coordinates lose precision in float without re-centring).
  PointCloud c;
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  const Eigen::Vector3d far(352000.0, 5600000.0, 250.0);
  for (int x = 0; x < 2; ++x)
    for (int y = 0; y < 2; ++y)
      for (int z = 0; z < 2; ++z)
        for (int k = 0; k < 50; ++k)
          c.positions.push_back(far + Eigen::Vector3d(0.25 + 0.5 * x + u(rng),
                                                      0.25 + 0.5 * y + u(rng),
                                                      0.25 + 0.5 * z + u(rng)));
  PointCloud out;
  CleaningSummary s;
  VoxelDownsampleOptions o;
  o.leaf_size_m = 0.5;
  ASSERT_TRUE(VoxelDownsample(c, o, &out, &s).ok());
  ASSERT_EQ(out.size(), 8);
  for (const auto& p : out.positions) {
    const Eigen::Vector3d local = p - far;
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(std::fmod(local[a], 0.5), 0.25, 0.02) << local.transpose();
    }
  }
}

TEST(PointCloudCleaningTest, AdTreeCleaning) {
  PointCloud c;
  ASSERT_TRUE(ReadPointCloud(testing::DataPath("clouds/adtree_tree1.xyz"),
                             PointCloudReadOptions(), &c)
                  .ok());
  PointCloud clean, down;
  CleaningSummary s1, s2;
  ASSERT_TRUE(
      RemoveStatisticalOutliers(c, OutlierRemovalOptions(), &clean, &s1).ok());
  EXPECT_LT(s1.output_points, s1.input_points);
  EXPECT_GT(s1.output_points, 0.9 * s1.input_points);
  VoxelDownsampleOptions o;
  o.leaf_size_m = 0.05;
  ASSERT_TRUE(VoxelDownsample(clean, o, &down, &s2).ok());
  EXPECT_LT(s2.output_points, s2.input_points);
  std::printf(
      "adtree_tree1: %d points, %d after outlier removal, %d after 5 cm "
      "voxels\n",
      s1.input_points, s1.output_points, s2.output_points);
  Eigen::Vector3d lo1, hi1, lo2, hi2;
  clean.Bounds(&lo1, &hi1);
  down.Bounds(&lo2, &hi2);
  EXPECT_LT((lo1 - lo2).norm(), 0.1);
  EXPECT_LT((hi1 - hi2).norm(), 0.1);
}

}  // namespace
}  // namespace plantkit
