#include "plantkit/modeling/canopy/organ_template.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <map>
#include <utility>

#include "common/test_util.h"

namespace plantkit {
namespace canopy {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Every undirected edge used by exactly two triangles, in opposite
// directions: a closed, consistently oriented surface.
bool ClosedAndOriented(const TriangleMesh& m) {
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  for (size_t t = 0; t < m.indices.size(); t += 3)
    for (int e = 0; e < 3; ++e)
      ++directed[{m.indices[t + e], m.indices[t + (e + 1) % 3]}];
  for (const auto& [edge, n] : directed) {
    if (n != 1) return false;
    if (!directed.count({edge.second, edge.first})) return false;
  }
  return true;
}

double Volume(const TriangleMesh& m) {
  double v = 0;
  for (size_t t = 0; t < m.indices.size(); t += 3)
    v += m.positions[m.indices[t]].cast<double>().dot(
        m.positions[m.indices[t + 1]].cast<double>().cross(
            m.positions[m.indices[t + 2]].cast<double>()));
  return v / 6.0;
}

TEST(OrganTemplate, LeafBladeSizeOutlineUvsAndMidribBend) {
  const TriangleMesh flat = LeafBladeMesh(0.08, 2.0, "elliptic", 0.0, 16);
  Eigen::Vector3f lo, hi;
  flat.Bounds(&lo, &hi);
  EXPECT_NEAR(lo.x(), 0.0, 1e-7);
  EXPECT_NEAR(hi.x(), 0.08, 1e-7);
  // Greatest width length / ratio, reached at mid-blade by an elliptic one.
  EXPECT_NEAR(hi.y() - lo.y(), 0.04, 1e-6);
  EXPECT_NEAR(hi.z() - lo.z(), 0.0, 1e-9);
  EXPECT_EQ(flat.uvs.size(), flat.positions.size());
  EXPECT_EQ(flat.normals.size(), flat.positions.size());
  EXPECT_EQ(flat.num_triangles(), 16 * 4 * 2);
  for (const Eigen::Vector3f& n : flat.normals) EXPECT_NEAR(n.z(), 1.0, 1e-6);
  // A bend of 60 deg: the tip on the arc of radius L / bend.
  const double bend = 60.0 * kPi / 180.0;
  const TriangleMesh bent = LeafBladeMesh(0.08, 2.0, "elliptic", 60.0, 16);
  const Eigen::Vector3f tip = bent.positions[16 * 5 + 2];  // last row, midrib
  const double r = 0.08 / bend;
  EXPECT_NEAR(tip.x(), r * std::sin(bend), 1e-6);
  EXPECT_NEAR(tip.z(), -r * (1 - std::cos(bend)), 1e-6);
  // Ovate: widest in the lower half; obovate: in the upper half.
  double w = 0, w_low = 0, w_high = 0;
  ASSERT_TRUE(OutlineWidth("ovate", 1.0 / 3.0, &w));
  EXPECT_NEAR(w, 1.0, 1e-12);
  ASSERT_TRUE(OutlineWidth("obovate", 0.25, &w_low));
  ASSERT_TRUE(OutlineWidth("obovate", 0.75, &w_high));
  EXPECT_GT(w_high, w_low);
  EXPECT_FALSE(OutlineWidth("hexagonal", 0.5, &w));
}

TEST(OrganTemplate, FruitAndBudAreClosedSurfacesOfRevolution) {
  // A sphere-like profile of radius 3 cm: volume within 3 % of 4/3 pi r^3.
  std::vector<Eigen::Vector2d> sphere;
  for (int i = 0; i <= 32; ++i) {
    const double a = kPi * i / 32;
    sphere.emplace_back(0.03 * (1 - std::cos(a)),
                        i == 0 || i == 32 ? 0.0 : 0.03 * std::sin(a));
  }
  const TriangleMesh s = RevolutionMesh(sphere, 48);
  EXPECT_TRUE(ClosedAndOriented(s));
  EXPECT_NEAR(Volume(s), 4.0 / 3.0 * kPi * std::pow(0.03, 3),
              0.03 * 4.0 / 3.0 * kPi * std::pow(0.03, 3));
  const TriangleMesh pome = RevolutionMesh(PomeProfile(0.065, 0.036), 16);
  EXPECT_TRUE(ClosedAndOriented(pome));
  EXPECT_GT(Volume(pome), 0.0);
  for (const char* kind : {"leaf", "flower", "axillary"}) {
    const TriangleMesh b = BudMesh(0.006, 0.002, kind, 8);
    EXPECT_TRUE(ClosedAndOriented(b)) << kind;
    EXPECT_GT(Volume(b), 0.0) << kind;
    Eigen::Vector3f lo, hi;
    b.Bounds(&lo, &hi);
    EXPECT_NEAR(hi.x(), 0.006, 1e-7);
  }
}

TEST(OrganTemplate, LibraryBuildsEveryShapeAndReadsFiles) {
  const std::string dir = testing::TempDir("organ_template_files");
  {
    std::ofstream obj(dir + "/petal.obj");
    obj << "v 0 0 0\nv 0.02 -0.005 0\nv 0.02 0.005 0\nv 0.03 0 0\n"
           "f 1 2 3\nf 2 4 3\n";
  }
  CanopySpec c;
  c.base_directory = dir;
  for (const char* shape : {"leaf", "bud", "fruit", "flower", "file"}) {
    OrganTemplateSpec t;
    t.name = shape;
    t.organ = "other";
    t.shape = shape;
    if (std::string(shape) == "file") t.file = "petal.obj";
    c.templates.push_back(t);
  }
  std::vector<OrganTemplate> templates;
  Status s = BuildOrganTemplates(c, "s.json", &templates);
  ASSERT_TRUE(s.ok()) << s.ToString();
  ASSERT_EQ(templates.size(), 5u);
  for (const OrganTemplate& t : templates) {
    EXPECT_FALSE(t.mesh.empty()) << t.name;
    EXPECT_GT(t.length, 0.0) << t.name;
  }
  EXPECT_NEAR(templates[4].length, 0.03, 1e-7);  // the file's extent on +X
  EXPECT_EQ(templates[4].mesh.num_triangles(), 2);
  // An unknown file names the template's JSON path.
  c.templates[4].file = "missing.obj";
  s = BuildOrganTemplates(c, "s.json", &templates);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("s.json: /organs/templates/4/file"),
            std::string::npos)
      << s.message();
}

TEST(OrganTemplate, FlowerDescriptionBecomesATemplateFacingX) {
  CanopySpec c;
  c.base_directory = PLANTKIT_SOURCE_DIR "/examples/data";
  OrganTemplateSpec t;
  t.name = "blossom";
  t.organ = "flower";
  t.shape = "file";
  t.file = "flowers/apple_blossom.json";
  c.templates.push_back(t);
  std::vector<OrganTemplate> templates;
  const Status s = BuildOrganTemplates(c, "s.json", &templates);
  ASSERT_TRUE(s.ok()) << s.ToString();
  Eigen::Vector3f lo, hi;
  templates[0].mesh.Bounds(&lo, &hi);
  // The flower's axis (+Z in the flower modeller) is the organ's +X: the
  // blossom is radially symmetric about X (as wide in Y as in Z), and it
  // stands on the insertion (its pedicel end at x = 0).
  const double wy = hi.y() - lo.y(), wz = hi.z() - lo.z();
  EXPECT_GT(wy, 0.01);
  EXPECT_NEAR(wy, wz, 0.15 * wy);
  EXPECT_GT(hi.x(), 0.0);
  EXPECT_NEAR(lo.x(), 0.0, 1e-7);
}

}  // namespace
}  // namespace canopy
}  // namespace plantkit
