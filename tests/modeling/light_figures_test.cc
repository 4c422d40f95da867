#include "plantkit/modeling/canopy/light_figures.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

namespace plantkit {
namespace {

constexpr double kPi = 3.14159265358979323846;

TriangleMesh Square(const Eigen::Vector3d& centre,
                    const Eigen::Matrix3d& frame,
                    double side) {
  TriangleMesh m;
  const double h = side / 2;
  for (const Eigen::Vector2d& c :
       {Eigen::Vector2d(-h, -h), Eigen::Vector2d(h, -h), Eigen::Vector2d(h, h),
        Eigen::Vector2d(-h, h)}) {
    m.positions.push_back(
        (centre + frame.col(0) * c.x() + frame.col(1) * c.y()).cast<float>());
  }
  m.indices = {0, 1, 2, 0, 2, 3};
  return m;
}

TEST(TurtleSky, FortySixDirectionsWeightsSumToOne) {
  for (SkyWeighting w :
       {SkyWeighting::kSolidAngle, SkyWeighting::kUniformOvercast,
        SkyWeighting::kStandardOvercast}) {
    const std::vector<SkyDirection> sky = TurtleSky46(w);
    ASSERT_EQ(sky.size(), 46u);
    double sum = 0.0;
    for (const SkyDirection& s : sky) {
      sum += s.weight;
      EXPECT_NEAR(s.direction.norm(), 1.0, 1e-12);
      EXPECT_NEAR(std::asin(s.direction.z()) * 180 / kPi, s.elevation_deg,
                  1e-9);
      EXPECT_GT(s.direction.z(), 0.15);
    }
    EXPECT_NEAR(sum, 1.0, 1e-12);
  }
  // The directions cover the sky about evenly: their mean points up, with a
  // mean elevation sine near that of a uniform hemisphere (1/2).
  const std::vector<SkyDirection> sky = TurtleSky46(SkyWeighting::kSolidAngle);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const SkyDirection& s : sky) mean += s.direction / 46.0;
  EXPECT_NEAR(mean.x(), 0.0, 0.01);
  EXPECT_NEAR(mean.y(), 0.0, 0.01);
  EXPECT_NEAR(mean.z(), 0.5, 0.03);
  // The standard overcast sky is brighter at the zenith than the uniform one.
  EXPECT_GT(TurtleSky46(SkyWeighting::kStandardOvercast).back().weight,
            TurtleSky46(SkyWeighting::kUniformOvercast).back().weight);
  SkyWeighting parsed;
  EXPECT_TRUE(FromString("soc", &parsed));
  EXPECT_EQ(parsed, SkyWeighting::kStandardOvercast);
  EXPECT_FALSE(FromString("sunny", &parsed));
}

class LightFiguresEngine : public ::testing::TestWithParam<RayEngine> {};

TEST_P(LightFiguresEngine, SingleHorizontalSquareLeafIsTheSineOfElevation) {
  const std::vector<TriangleMesh> leaves = {
      Square({0.3, -0.2, 1.0}, Eigen::Matrix3d::Identity(), 0.1)};
  LightFiguresOptions options;
  options.engine = GetParam();
  options.cells_across_smallest_leaf = 200;
  LightFigures f;
  const Status status = ComputeLightFigures(leaves, options, &f);
  ASSERT_TRUE(status.ok()) << status.message();
  SCOPED_TRACE(f.BriefReport());
  EXPECT_NEAR(f.total_leaf_area, 0.01, 1e-8);  // float vertices
  ASSERT_EQ(f.directions.size(), 46u);
  double analytic_mean = 0.0;
  for (const DirectionLightFigures& d : f.directions) {
    const double sine = std::sin(d.sky.elevation_deg * kPi / 180);
    analytic_mean += d.sky.weight * sine;
    EXPECT_NEAR(d.star, sine, 0.005) << "elevation " << d.sky.elevation_deg
                                     << " azimuth " << d.sky.azimuth_deg;
    EXPECT_NEAR(d.projected_area, 0.01 * sine, 1e-7);
  }
  EXPECT_NEAR(f.mean_star, analytic_mean, 0.002);
  EXPECT_NEAR(f.mean_projected_ratio, analytic_mean, 1e-6);
  ASSERT_EQ(f.leaf_star.size(), 1u);
  EXPECT_NEAR(f.leaf_star[0], f.mean_star, 1e-9);
}

// Independent Monte Carlo: points drawn uniformly on every leaf; a point is
// displayed toward the sky direction when the ray from it meets no other leaf
// (brute force over every triangle). SA = sum over leaves of area * |cos| *
// displayed fraction.
double MonteCarloStar(const std::vector<TriangleMesh>& leaves,
                      const Eigen::Vector3d& dir,
                      int samples_per_leaf,
                      std::mt19937* rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double sa = 0.0, tla = 0.0;
  for (size_t i = 0; i < leaves.size(); ++i) {
    const Eigen::Vector3d a = leaves[i].positions[0].cast<double>();
    const Eigen::Vector3d b = leaves[i].positions[1].cast<double>();
    const Eigen::Vector3d d = leaves[i].positions[3].cast<double>();
    const Eigen::Vector3d n = (b - a).cross(d - a);
    const double area = n.norm();
    tla += area;
    int shown = 0;
    for (int k = 0; k < samples_per_leaf; ++k) {
      const Eigen::Vector3d p = a + u(*rng) * (b - a) + u(*rng) * (d - a);
      bool hidden = false;
      for (size_t j = 0; j < leaves.size() && !hidden; ++j) {
        if (j == i) continue;
        const TriangleMesh& m = leaves[j];
        for (size_t t = 0; t + 2 < m.indices.size() && !hidden; t += 3) {
          const Eigen::Vector3d v0 = m.positions[m.indices[t]].cast<double>();
          const Eigen::Vector3d e1 =
              m.positions[m.indices[t + 1]].cast<double>() - v0;
          const Eigen::Vector3d e2 =
              m.positions[m.indices[t + 2]].cast<double>() - v0;
          const Eigen::Vector3d h = dir.cross(e2);
          const double det = e1.dot(h);
          if (std::abs(det) < 1e-14) continue;
          const Eigen::Vector3d s = p - v0;
          const double uu = s.dot(h) / det;
          const Eigen::Vector3d q = s.cross(e1);
          const double vv = dir.dot(q) / det;
          const double tt = e2.dot(q) / det;
          hidden = uu >= 0 && vv >= 0 && uu + vv <= 1 && tt > 0;
        }
      }
      if (!hidden) ++shown;
    }
    sa += area * std::abs(n.normalized().dot(dir)) * shown / samples_per_leaf;
  }
  return sa / tla;
}

TEST_P(LightFiguresEngine, RandomLeafCloudMatchesMonteCarlo) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<TriangleMesh> leaves;
  for (int k = 0; k < 120; ++k) {
    const Eigen::Matrix3d frame =
        Eigen::AngleAxisd(kPi * u(rng),
                          Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized())
            .toRotationMatrix();
    leaves.push_back(Square(
        Eigen::Vector3d(0.15 * u(rng), 0.15 * u(rng), 1.0 + 0.15 * u(rng)),
        frame, 0.05));
  }
  LightFiguresOptions options;
  options.engine = GetParam();
  options.cells_across_smallest_leaf = 40;
  // Eight turtle directions spread over the bands (the brute force is slow).
  const std::vector<SkyDirection> turtle =
      TurtleSky46(SkyWeighting::kSolidAngle);
  for (int k : {0, 7, 12, 18, 25, 33, 41, 45}) options.sky.push_back(turtle[k]);
  LightFigures f;
  const Status status = ComputeLightFigures(leaves, options, &f);
  ASSERT_TRUE(status.ok()) << status.message();
  SCOPED_TRACE(f.BriefReport());
  std::mt19937 mc_rng(9);
  for (size_t k = 0; k < f.directions.size(); ++k) {
    const DirectionLightFigures& d = f.directions[k];
    const double mc = MonteCarloStar(leaves, d.sky.direction, 250, &mc_rng);
    // 30,000 samples: standard error about 0.003; grid error about 0.005.
    EXPECT_NEAR(d.star, mc, 0.02) << "direction " << k;
    // Shading only lowers the figure.
    EXPECT_LE(d.star, d.projected_area / f.total_leaf_area + 0.01);
    EXPECT_LT(d.star, d.projected_area / f.total_leaf_area - 0.02)
        << "the cloud is dense enough to shade itself";
  }
  // Randomly oriented leaves: projected / total about 0.5 in every direction.
  EXPECT_NEAR(f.mean_projected_ratio, 0.5, 0.05);
}

INSTANTIATE_TEST_SUITE_P(BothEngines,
                         LightFiguresEngine,
                         ::testing::Values(RayEngine::kEmbree,
                                           RayEngine::kCgalAabb),
                         [](const ::testing::TestParamInfo<RayEngine>& info) {
                           return std::string(ToString(info.param));
                         });

TEST(LightFigures, VisibilityLeavesAtTheirPoses) {
  TriangleMesh blade;
  blade.positions = {
      {0, -0.02f, 0}, {0.08f, -0.02f, 0}, {0.08f, 0.02f, 0}, {0, 0.02f, 0}};
  blade.indices = {0, 1, 2, 0, 2, 3};
  VisibilityLeaf leaf;
  leaf.shape = &blade;
  leaf.insertion = {0, 0, 1};
  // Turned upright (normal along X): the zenith sees it edge on.
  leaf.orientation =
      Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()));
  LightFiguresOptions options;
  SkyDirection zenith;
  SkyDirection side;
  side.direction = Eigen::Vector3d::UnitX();
  options.sky = {zenith, side};
  options.cells_across_smallest_leaf = 100;
  LightFigures f;
  const Status status = ComputeLightFigures({leaf}, options, &f);
  ASSERT_TRUE(status.ok()) << status.message();
  ASSERT_EQ(f.directions.size(), 2u);
  EXPECT_NEAR(f.directions[0].star, 0.0, 1e-9);
  EXPECT_NEAR(f.directions[1].star, 1.0, 0.01);
  EXPECT_NEAR(f.mean_star, 0.5, 0.005);
}

TEST(LightFigures, BadInputNamesTheField) {
  LightFiguresOptions options;
  options.cells_across_smallest_leaf = 0;
  LightFigures f;
  f.total_leaf_area = 42.0;  // a refusal leaves the output as it was
  Status status = ComputeLightFigures(std::vector<TriangleMesh>{}, options, &f);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_NE(status.message().find("ERROR (ComputeLightFigures): "),
            std::string::npos)
      << status.message();
  EXPECT_NE(status.message().find("cells_across_smallest_leaf"),
            std::string::npos)
      << status.message();
  EXPECT_EQ(f.total_leaf_area, 42.0);
  TriangleMesh broken;
  broken.positions = {{0, 0, 0}};
  broken.indices = {0, 1, 2};
  status =
      ComputeLightFigures(std::vector<TriangleMesh>{TriangleMesh(), broken},
                          LightFiguresOptions(), &f);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_NE(status.message().find("leaf 1"), std::string::npos)
      << status.message();
  EXPECT_EQ(f.total_leaf_area, 42.0);
  VisibilityLeaf no_shape;
  status = ComputeLightFigures(std::vector<VisibilityLeaf>{no_shape},
                               LightFiguresOptions(), &f);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_NE(status.message().find("leaf 0: shape is null"), std::string::npos)
      << status.message();
  status = ComputeLightFigures(std::vector<TriangleMesh>{},
                               LightFiguresOptions(), nullptr);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_NE(status.message().find("figures is null"), std::string::npos)
      << status.message();
}

// One stage, two inputs: visibility leaves give the figures of the same
// leaves as world-space meshes, and the output replaces what *figures held.
TEST(LightFigures, BothInputsGiveTheSameFigures) {
  TriangleMesh blade;
  blade.positions = {
      {0, -0.02f, 0}, {0.08f, -0.02f, 0}, {0.08f, 0.02f, 0}, {0, 0.02f, 0}};
  blade.indices = {0, 1, 2, 0, 2, 3};
  std::vector<VisibilityLeaf> leaves(2);
  std::vector<TriangleMesh> meshes(2);
  for (int i = 0; i < 2; ++i) {
    leaves[i].shape = &blade;
    leaves[i].insertion = {0.03 * i, 0.0, 1.0 + 0.05 * i};
    leaves[i].orientation = Eigen::Quaterniond(
        Eigen::AngleAxisd(0.4 * (i + 1), Eigen::Vector3d::UnitY()));
    const Eigen::Matrix3d r =
        leaves[i].orientation.normalized().toRotationMatrix();
    meshes[i].indices = blade.indices;
    for (const Eigen::Vector3f& p : blade.positions) {
      meshes[i].positions.push_back(
          (leaves[i].insertion + r * p.cast<double>()).cast<float>());
    }
  }
  LightFiguresOptions options;
  options.cells_across_smallest_leaf = 20;
  LightFigures from_leaves, from_meshes;
  from_meshes.directions.resize(99);  // stale content is replaced
  ASSERT_TRUE(ComputeLightFigures(leaves, options, &from_leaves).ok());
  ASSERT_TRUE(ComputeLightFigures(meshes, options, &from_meshes).ok());
  ASSERT_EQ(from_leaves.directions.size(), 46u);
  ASSERT_EQ(from_meshes.directions.size(), 46u);
  EXPECT_EQ(from_leaves.total_leaf_area, from_meshes.total_leaf_area);
  EXPECT_EQ(from_leaves.mean_star, from_meshes.mean_star);
  EXPECT_EQ(from_leaves.leaf_star, from_meshes.leaf_star);
  EXPECT_EQ(from_leaves.rays_cast, from_meshes.rays_cast);
  EXPECT_GT(from_leaves.mean_star, 0.0);
}

}  // namespace
}  // namespace plantkit
