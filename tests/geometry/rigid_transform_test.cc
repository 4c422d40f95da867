#include "plantkit/geometry/rigid_transform.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace plantkit {
namespace {

TEST(RigidTransformTest, RecoversAKnownMoveFromMarks) {
  const Eigen::Isometry3d truth =
      Eigen::Translation3d(0.8, -0.3, 0.1) *
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, 0.3, 1).normalized());
  const std::vector<Eigen::Vector3d> after = {
      {0, 0, 0}, {0.5, 0, 0}, {0, 0.4, 0.1}, {0.2, 0.2, 0.6}};
  std::vector<Eigen::Vector3d> before;
  for (const auto& p : after) before.push_back(truth * p);
  Eigen::Isometry3d t;
  RigidFitSummary s;
  ASSERT_TRUE(FitRigidTransform(after, before, &t, &s).ok());
  EXPECT_LT((t.matrix() - truth.matrix()).norm(), 1e-9);
  EXPECT_LT(s.rms_m, 1e-9);
  const std::vector<Eigen::Vector3d> line = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  EXPECT_EQ(FitRigidTransform(line, line, &t, &s).code(),
            StatusCode::kInvalidInput);
  EXPECT_EQ(FitRigidTransform({{0, 0, 0}}, {{0, 0, 0}}, &t, &s).code(),
            StatusCode::kInvalidInput);
}

TEST(RigidTransformTest, NoisyMarksGiveTheTruthWithinTheNoise) {
  const Eigen::Isometry3d truth =
      Eigen::Translation3d(-1.2, 0.4, 0.05) *
      Eigen::AngleAxisd(-2.1, Eigen::Vector3d(1, -0.5, 0.3).normalized());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> box(-0.5, 0.5);
  std::normal_distribution<double> noise(0.0, 0.001);  // 1 mm per axis
  std::vector<Eigen::Vector3d> from, to;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d p(box(rng), box(rng), box(rng));
    from.push_back(p);
    to.push_back(truth * p +
                 Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  }
  Eigen::Isometry3d t;
  RigidFitSummary s;
  ASSERT_TRUE(FitRigidTransform(from, to, &t, &s).ok());
  EXPECT_EQ(s.num_points, 200);
  // Residual norm of 3D Gaussian noise: RMS sqrt(3) mm (minus 6 dof).
  EXPECT_NEAR(s.rms_m, std::sqrt(3.0) * 0.001, 0.0003);
  EXPECT_GE(s.max_m, s.rms_m);
  EXPECT_LT((t.translation() - truth.translation()).norm(), 0.0005);
  EXPECT_LT(Eigen::AngleAxisd(t.linear().transpose() * truth.linear()).angle(),
            0.002);
}

TEST(RigidTransformTest, MirroredPointsGiveARotationNotAReflection) {
  // The best orthogonal map is a reflection; a rigid fit must stay proper.
  const std::vector<Eigen::Vector3d> from = {
      {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  std::vector<Eigen::Vector3d> to;
  for (const auto& p : from) to.emplace_back(p.x(), p.y(), -p.z());
  Eigen::Isometry3d t;
  ASSERT_TRUE(FitRigidTransform(from, to, &t, nullptr).ok());
  EXPECT_NEAR(t.linear().determinant(), 1.0, 1e-12);
  EXPECT_LT((t.linear() * t.linear().transpose() - Eigen::Matrix3d::Identity())
                .norm(),
            1e-12);
}

TEST(RigidTransformTest, MismatchedCountsNameBothSizes) {
  Eigen::Isometry3d t;
  const Status s = FitRigidTransform({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}},
                                     {{0, 0, 0}, {1, 0, 0}}, &t, nullptr);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("3 points to move but 2 targets"),
            std::string::npos)
      << s.message();
}

}  // namespace
}  // namespace plantkit
