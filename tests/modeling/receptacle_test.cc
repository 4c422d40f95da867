#include "plantkit/modeling/flower/receptacle.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace plantkit {
namespace flower {
namespace {

TEST(Receptacle, DiagramRadiusMapsToArcLengthFromTheApex) {
  const Receptacle dome =
      Receptacle::Default(OvaryPosition::kSuperior, 0.004, 0.003);
  const ReceptacleFrame apex = dome.FrameAtDiagram(0.0, 0.3);
  EXPECT_NEAR(apex.point.x(), 0.0, 1e-12);
  EXPECT_NEAR(apex.point.z(), 0.003, 1e-12);
  EXPECT_NEAR(apex.normal.z(), 1.0, 1e-6);
  const ReceptacleFrame rim = dome.FrameAtDiagram(1.0, M_PI / 2);
  EXPECT_NEAR(rim.point.y(), 0.004, 1e-9);  // azimuth 90 deg: on +Y
  EXPECT_NEAR(rim.point.x(), 0.0, 1e-9);
  // Frames are orthonormal and the normal points away from the axis on the
  // side.
  for (double r : {0.1, 0.4, 0.8}) {
    const ReceptacleFrame f = dome.FrameAtDiagram(r, 1.0);
    EXPECT_NEAR(f.normal.norm(), 1.0, 1e-9);
    EXPECT_NEAR(f.normal.dot(f.meridian), 0.0, 1e-9);
    EXPECT_NEAR(f.normal.dot(f.parallel), 0.0, 1e-9);
    EXPECT_GT(f.normal.dot(Eigen::Vector3d(std::cos(1.0), std::sin(1.0), 0.0)),
              0.0);
    EXPECT_GT(f.normal.z(), 0.0);
  }
  // Larger diagram radius -> farther along the profile.
  EXPECT_GT(dome.FrameAtDiagram(0.8, 0).point.x(),
            dome.FrameAtDiagram(0.4, 0).point.x());
}

TEST(Receptacle, CupHoldsTheInferiorOvaryBelowTheRim) {
  const Receptacle cup =
      Receptacle::Default(OvaryPosition::kInferior, 0.004, 0.004);
  const ReceptacleFrame apex = cup.FrameAtDiagram(0.0, 0.0);
  const ReceptacleFrame rim = cup.FrameAtDiagram(1.0, 0.0);
  EXPECT_LT(apex.point.z(), rim.point.z());
  // Inside the cup the surface faces the axis and up.
  const ReceptacleFrame wall = cup.FrameAtDiagram(0.7, 0.0);
  EXPECT_LT(wall.normal.x(), 0.0);
  EXPECT_GT(wall.normal.z(), 0.0);
}

TEST(Receptacle, MeshIsASurfaceOfRevolutionWithOutwardNormals) {
  const Receptacle dome(std::vector<Eigen::Vector2d>{
      {0.0, 0.002}, {0.002, 0.0015}, {0.003, 0.0}, {0.001, -0.002}});
  const TriangleMesh mesh = dome.Mesh(16, 1);
  ASSERT_GT(mesh.num_triangles(), 0);
  ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
  ASSERT_EQ(mesh.uvs.size(), mesh.positions.size());
  for (size_t t = 0; t < mesh.indices.size(); t += 3) {
    const Eigen::Vector3f a = mesh.positions[mesh.indices[t]],
                          b = mesh.positions[mesh.indices[t + 1]],
                          c = mesh.positions[mesh.indices[t + 2]];
    const Eigen::Vector3f n = (b - a).cross(c - a);
    const Eigen::Vector3f centroid = (a + b + c) / 3.0f;
    // Outward: away from the axis point at the same height (or up at the top).
    const Eigen::Vector3f radial(centroid.x(), centroid.y(), 0.0f);
    EXPECT_GT(n.dot(radial) + n.z() * std::abs(centroid.z()) *
                                  (centroid.z() > 0 ? 1.f : -1.f),
              0.0f);
  }
  // Every vertex lies at its profile radius.
  for (const Eigen::Vector3f& p : mesh.positions) {
    EXPECT_LE(std::hypot(p.x(), p.y()), 0.003 + 1e-6);
  }
  EXPECT_THROW(Receptacle(std::vector<Eigen::Vector2d>{{0, 0}, {0, 1}}),
               std::invalid_argument);
  EXPECT_THROW(Receptacle(std::vector<Eigen::Vector2d>{{-1, 0}, {0, 1}}),
               std::invalid_argument);
}

}  // namespace
}  // namespace flower
}  // namespace plantkit
