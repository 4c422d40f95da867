#include "plantkit/modeling/branch_mesh.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <tuple>
#include <utility>

#include "common/test_util.h"
#include "plantkit/data_formats/scene_io.h"
#include "plantkit/geometry/bspline_curve.h"

namespace plantkit {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A vertical trunk of 4 internodes (0.25 m each, radius 0.05 m) bearing two
// main branches, one of which bears a lateral branch.
PlantGraph SmallTree() {
  PlantGraph g;
  const int root = g.AddRoot({0, 0, 0}, 0.05);
  int prev = root;
  int n[5];
  n[0] = root;
  for (int i = 1; i <= 4; ++i) {
    prev = g.AddNode(prev, EdgeType::kSuccessor, {0, 0, 0.25 * i}, 0.05);
    n[i] = prev;
  }
  int b = g.AddNode(n[1], EdgeType::kBranch, {0.2, 0, 0.4}, 0.02,
                    BranchType::kMainBranch);
  b = g.AddNode(b, EdgeType::kSuccessor, {0.4, 0.05, 0.55}, 0.015,
                BranchType::kMainBranch);
  const int b2 = g.AddNode(n[3], EdgeType::kBranch, {-0.15, 0.1, 0.85}, 0.02,
                           BranchType::kMainBranch);
  int l = g.AddNode(b2, EdgeType::kBranch, {-0.2, 0.25, 0.95}, 0.008,
                    BranchType::kLateralBranch);
  g.AddNode(l, EdgeType::kSuccessor, {-0.22, 0.35, 1.05}, 0.006,
            BranchType::kLateralBranch);
  return g;
}

PlantGraph StraightTrunk(int internodes, double length, double radius) {
  PlantGraph g;
  int prev = g.AddRoot({0, 0, 0}, radius);
  for (int i = 1; i <= internodes; ++i) {
    prev = g.AddNode(prev, EdgeType::kSuccessor,
                     {0, 0, length * i / internodes}, radius);
  }
  return g;
}

// A trunk bending in 3D (6 nodes, radius 0.02 m).
PlantGraph CurvedTrunk() {
  PlantGraph g;
  int prev = g.AddRoot({0, 0, 0}, 0.02);
  for (int k = 1; k <= 5; ++k) {
    prev = g.AddNode(
        prev, EdgeType::kSuccessor,
        {0.15 * std::sin(0.8 * k), 0.1 * (1 - std::cos(0.6 * k)), 0.2 * k},
        0.02);
  }
  return g;
}

// Welds vertices by exact position and counts how many triangles use each
// undirected edge.
std::map<std::pair<int, int>, int> EdgeUses(const TriangleMesh& m) {
  std::map<std::tuple<float, float, float>, int> ids;
  std::vector<int> weld(m.num_vertices());
  for (int i = 0; i < m.num_vertices(); ++i) {
    const auto key = std::make_tuple(m.positions[i].x(), m.positions[i].y(),
                                     m.positions[i].z());
    weld[i] = ids.emplace(key, static_cast<int>(ids.size())).first->second;
  }
  std::map<std::pair<int, int>, int> uses;
  for (int t = 0; t < m.num_triangles(); ++t) {
    for (int e = 0; e < 3; ++e) {
      int a = weld[m.indices[3 * t + e]];
      int b = weld[m.indices[3 * t + (e + 1) % 3]];
      if (a > b) std::swap(a, b);
      ++uses[{a, b}];
    }
  }
  return uses;
}

// Signed volume by the divergence theorem: positive when the triangles are
// counter-clockwise seen from outside.
double SignedVolume(const TriangleMesh& m) {
  double v = 0.0;
  for (int t = 0; t < m.num_triangles(); ++t) {
    const Eigen::Vector3d a = m.positions[m.indices[3 * t]].cast<double>();
    const Eigen::Vector3d b = m.positions[m.indices[3 * t + 1]].cast<double>();
    const Eigen::Vector3d c = m.positions[m.indices[3 * t + 2]].cast<double>();
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

TEST(BranchMeshTest, OptionsValidationNamesTheField) {
  BranchMeshOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error));
  o.horizon_division = 2;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("horizon_division = 2"), std::string::npos) << error;
  o = BranchMeshOptions();
  o.convex_ratio = 1.5;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("convex_ratio"), std::string::npos) << error;
  o = BranchMeshOptions();
  o.vertical_division = 0;
  Scene scene;
  BranchMeshSummary summary;
  const Status s =
      BuildBranchMesh(SmallTree(), DefaultAppleSpecies(), o, &scene, &summary);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("vertical_division"), std::string::npos);
  EXPECT_TRUE(scene.nodes.empty());
}

// Batch edits store a colour or an image on every node of a branch type;
// those axes get a material of their own, the others keep the species'.
TEST(BranchMeshTest, EditedColourAndTextureGiveTheAxisItsOwnMaterial) {
  PlantGraph g = SmallTree();
  for (int i = 0; i < g.size(); ++i) {
    PlantNode& n = g.mutable_node(i);
    if (n.branch_type == BranchType::kMainBranch)
      n.features["colour"] = "#ff8000";
    if (n.branch_type == BranchType::kLateralBranch)
      n.features["texture"] = "/data/my bark.png";
  }
  Scene scene;
  BranchMeshSummary summary;
  ASSERT_TRUE(BuildBranchMesh(g, DefaultAppleSpecies(), BranchMeshOptions(),
                              &scene, &summary)
                  .ok());
  std::map<std::string, std::string> material_of_type;
  for (const SceneNode& node : scene.nodes) {
    const Material& m = scene.materials[scene.meshes[node.mesh].material];
    const std::string type = node.string_metadata.at("branch_type");
    EXPECT_TRUE(material_of_type.emplace(type, m.name).second ||
                material_of_type[type] == m.name);
    if (type == "main_branch") {
      // #ff8000 in linear RGB: 1, SrgbToLinear(128 / 255) = 0.2158605, 0.
      EXPECT_FLOAT_EQ(m.base_color[0], 1.0f);
      EXPECT_NEAR(m.base_color[1], 0.2158605f, 1e-6);
      EXPECT_FLOAT_EQ(m.base_color[2], 0.0f);
      EXPECT_TRUE(m.image_file.empty());
      EXPECT_TRUE(m.procedural_image);
    } else if (type == "lateral_branch") {
      EXPECT_EQ(m.image_file, "/data/my bark.png");
      EXPECT_FALSE(m.procedural_image);
    } else {
      EXPECT_TRUE(m.image_file.empty());
    }
  }
  EXPECT_EQ(material_of_type.at("trunk"), "bark_trunk");
  EXPECT_EQ(material_of_type.at("main_branch"), "bark_main_branch/ff8000");
  EXPECT_EQ(material_of_type.at("lateral_branch"),
            "bark_lateral_branch/my_bark.png");
}

TEST(BranchMeshTest, EmptyPlantIsBadInput) {
  Scene scene;
  BranchMeshSummary summary;
  EXPECT_EQ(BuildBranchMesh(PlantGraph(), DefaultAppleSpecies(),
                            BranchMeshOptions(), &scene, &summary)
                .code(),
            StatusCode::kInvalidInput);
  // A null scene is refused the same way, not thrown.
  const Status status = BuildBranchMesh(PlantGraph(), DefaultAppleSpecies(),
                                        BranchMeshOptions(), nullptr, nullptr);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_NE(status.message().find("scene is null"), std::string::npos);
}

// A plant reaching 20 km from its root cannot keep millimetres in float32
// vertices: refused with the node named, nothing added to the scene.
TEST(BranchMeshTest, PlantBeyondFloatPrecisionIsRefused) {
  PlantGraph g;
  const int r = g.AddRoot({0, 0, 0}, 0.01);
  const int a = g.AddNode(r, EdgeType::kSuccessor, {0, 0, 1}, 0.01);
  g.AddNode(a, EdgeType::kSuccessor, {2e4, 0, 1}, 0.01);
  Scene scene;
  const Status status = BuildBranchMesh(g, DefaultAppleSpecies(),
                                        BranchMeshOptions(), &scene, nullptr);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_NE(status.message().find("20000 m"), std::string::npos)
      << status.message();
  EXPECT_NE(status.message().find("unit"), std::string::npos);
  EXPECT_TRUE(scene.nodes.empty());
  // 9 km is a (long) plant, meshed.
  g.mutable_node(2).position.x() = 9e3;
  EXPECT_TRUE(BuildBranchMesh(g, DefaultAppleSpecies(), BranchMeshOptions(),
                              &scene, nullptr)
                  .ok());
}

TEST(BranchMeshTest, TriangleCountsFollowTheDivisions) {
  // Trunk of 3 internodes, v = 2, h = 6: R = 3 * 2 + 1 = 7 rings, 6 bands of
  // 2 * 6 triangles, an oblique cap of 6 and a base cap of 6.
  BranchMeshOptions o;
  o.vertical_division = 2;
  o.horizon_division = 6;
  Scene scene;
  BranchMeshSummary summary;
  ASSERT_TRUE(BuildBranchMesh(StraightTrunk(3, 1.0, 0.05),
                              DefaultAppleSpecies(), o, &scene, &summary)
                  .ok());
  ASSERT_EQ(scene.nodes.size(), 1u);
  EXPECT_EQ(scene.MeshOf(0).num_triangles(), 6 * 12 + 6 + 6);
  EXPECT_EQ(BranchTubeTriangleCount(o, 3, true), 84);
  // Cuspidal: the last band becomes a fan of 6 triangles to the apex.
  o.tip = TipPosture::kCuspidal;
  scene = Scene();
  ASSERT_TRUE(BuildBranchMesh(StraightTrunk(3, 1.0, 0.05),
                              DefaultAppleSpecies(), o, &scene, &summary)
                  .ok());
  EXPECT_EQ(scene.MeshOf(0).num_triangles(), 5 * 12 + 6 + 6);
  EXPECT_EQ(summary.num_triangles, 5 * 12 + 6 + 6);
}

TEST(BranchMeshTest, EveryAxisTubeHasTheFormulaCount) {
  const PlantGraph g = SmallTree();
  for (TipPosture tip : {TipPosture::kOblique, TipPosture::kCuspidal}) {
    BranchMeshOptions o;
    o.tip = tip;
    o.vertical_division = 3;
    o.horizon_division = 7;
    Scene scene;
    BranchMeshSummary summary;
    ASSERT_TRUE(
        BuildBranchMesh(g, DefaultAppleSpecies(), o, &scene, &summary).ok());
    const std::vector<Axis> axes = g.Axes();
    ASSERT_EQ(scene.nodes.size(), axes.size());
    long long total = 0;
    for (size_t a = 0; a < axes.size(); ++a) {
      // Internodes: trunk = its nodes - 1; a branch adds the internode from
      // its insertion point.
      const int internodes = static_cast<int>(axes[a].nodes.size()) -
                             (axes[a].base_node < 0 ? 1 : 0);
      const int h = 7;
      const int rings = internodes * 3 + 1;
      int expected = tip == TipPosture::kOblique ? 2 * h * (rings - 1) + h
                                                 : 2 * h * (rings - 2) + h;
      expected += h;  // every base is capped (the trunk's and branches')
      EXPECT_EQ(scene.MeshOf(a).num_triangles(), expected) << a;
      total += expected;
    }
    EXPECT_EQ(summary.num_triangles, total);
    EXPECT_EQ(scene.num_triangles(), total);
  }
}

TEST(BranchMeshTest, EveryAxisIsClosedUnlessBranchBasesAreLeftOpen) {
  const PlantGraph g = SmallTree();
  for (TipPosture tip : {TipPosture::kOblique, TipPosture::kCuspidal}) {
    for (BranchPosture posture :
         {BranchPosture::kBend, BranchPosture::kStraight}) {
      BranchMeshOptions o;
      o.tip = tip;
      o.posture = posture;
      o.horizon_division = 9;
      Scene scene;
      BranchMeshSummary summary;
      ASSERT_TRUE(
          BuildBranchMesh(g, DefaultAppleSpecies(), o, &scene, &summary).ok());
      for (size_t a = 0; a < scene.nodes.size(); ++a) {
        int boundary = 0;
        for (const auto& [edge, n] : EdgeUses(scene.MeshOf(a))) {
          EXPECT_LE(n, 2) << "non-manifold edge in axis " << a;
          if (n == 1) ++boundary;
        }
        // Every axis is closed (branch bases are capped inside the bearer).
        EXPECT_EQ(boundary, 0) << "axis " << a;
      }
      o.cap_branch_bases = false;
      Scene open;
      ASSERT_TRUE(
          BuildBranchMesh(g, DefaultAppleSpecies(), o, &open, nullptr).ok());
      for (size_t a = 0; a < open.nodes.size(); ++a) {
        int boundary = 0;
        for (const auto& [edge, n] : EdgeUses(open.MeshOf(a)))
          boundary += n == 1;
        // Without branch base caps a branch is open only at its base ring.
        EXPECT_EQ(boundary, a == 0 ? 0 : 9) << "axis " << a;
      }
      if (tip == TipPosture::kOblique) {
        EXPECT_GT(SignedVolume(scene.MeshOf(0)), 0.0);
      }
    }
  }
}

TEST(BranchMeshTest, StraightCylinderVolumeAndOutwardNormals) {
  // Constant radius, no bulge, flat tip: the tube is a prism over a regular
  // h-gon, volume (h / 2) sin(2 pi / h) r^2 L.
  const double r = 0.05, length = 1.2;
  const int h = 10;
  BranchMeshOptions o;
  o.convex_ratio = 0.0;
  o.tip_cut_angle_deg = 0.0;
  o.horizon_division = h;
  Scene scene;
  BranchMeshSummary summary;
  ASSERT_TRUE(BuildBranchMesh(StraightTrunk(4, length, r),
                              DefaultAppleSpecies(), o, &scene, &summary)
                  .ok());
  const TriangleMesh& m = scene.MeshOf(0);
  const double expected = 0.5 * h * std::sin(2 * kPi / h) * r * r * length;
  EXPECT_NEAR(SignedVolume(m), expected, 1e-6 * expected);
  ASSERT_EQ(m.normals.size(), m.positions.size());
  for (int i = 0; i < m.num_vertices(); ++i) {
    const Eigen::Vector3f& p = m.positions[i];
    const Eigen::Vector3f& n = m.normals[i];
    EXPECT_NEAR(n.norm(), 1.0f, 1e-5f);
    // Side vertices lie on the cylinder; their normal is radial, outward.
    const Eigen::Vector3f radial(p.x(), p.y(), 0.0f);
    if (radial.norm() > 0.5 * r && std::abs(n.z()) < 0.5f) {
      EXPECT_GT(n.dot(radial), 0.0f) << i;
      EXPECT_NEAR(radial.norm(), r, 1e-6);
    } else {
      // Cap vertices: -Z at the base, +Z at the top.
      EXPECT_NEAR(std::abs(n.z()), 1.0f, 1e-5f) << i;
      EXPECT_GT(n.z() * (p.z() - 0.5f * length), 0.0f) << i;
    }
  }
}

TEST(BranchMeshTest, VertexNormalsAgreeWithFaceOrientation) {
  BranchMeshOptions o;
  o.convex_ratio = 0.3;
  for (TipPosture tip : {TipPosture::kOblique, TipPosture::kCuspidal}) {
    o.tip = tip;
    Scene scene;
    BranchMeshSummary summary;
    ASSERT_TRUE(
        BuildBranchMesh(SmallTree(), DefaultAppleSpecies(), o, &scene, &summary)
            .ok());
    for (const SceneNode& node : scene.nodes) {
      const TriangleMesh& m = scene.meshes[node.mesh].geometry;
      for (int t = 0; t < m.num_triangles(); ++t) {
        const Eigen::Vector3f a = m.positions[m.indices[3 * t]];
        const Eigen::Vector3f b = m.positions[m.indices[3 * t + 1]];
        const Eigen::Vector3f c = m.positions[m.indices[3 * t + 2]];
        const Eigen::Vector3f face = (b - a).cross(c - a);
        if (face.norm() < 1e-12f) continue;
        for (int k = 0; k < 3; ++k) {
          EXPECT_GT(m.normals[m.indices[3 * t + k]].dot(face), 0.0f)
              << node.name << " triangle " << t;
        }
      }
    }
  }
}

TEST(BranchMeshTest, BentNormalsPointAwayFromTheAxisCurve) {
  const PlantGraph g = CurvedTrunk();
  BranchMeshOptions o;
  o.horizon_division = 8;
  o.vertical_division = 4;
  Scene scene;
  BranchMeshSummary summary;
  ASSERT_TRUE(
      BuildBranchMesh(g, DefaultAppleSpecies(), o, &scene, &summary).ok());
  // The trunk's curve, rebuilt independently from its nodes, sampled densely.
  std::vector<Eigen::Vector3d> pts;
  const std::vector<Axis> axes = g.Axes();
  for (int k : axes[0].nodes) pts.push_back(g.node(k).position);
  const BSplineCurve curve = BSplineCurve::Through(pts);
  std::vector<Eigen::Vector3d> samples;
  for (int i = 0; i <= 4000; ++i) samples.push_back(curve.Evaluate(i / 4000.0));
  const TriangleMesh& m = scene.MeshOf(0);
  const int h = 8;
  const int side_begin = 1 + h;  // after the base cap
  const int rings = 5 * 4 + 1;
  ASSERT_EQ(scene.nodes.size(), 1u);
  for (int i = side_begin; i < side_begin + rings * (h + 1); ++i) {
    const Eigen::Vector3d p = m.positions[i].cast<double>();
    double best = 1e30;
    Eigen::Vector3d closest;
    for (const Eigen::Vector3d& s : samples) {
      if ((s - p).squaredNorm() < best) {
        best = (s - p).squaredNorm();
        closest = s;
      }
    }
    EXPECT_GT(m.normals[i].cast<double>().dot(p - closest), 0.0) << i;
  }
}

TEST(BranchMeshTest, ChildBaseStartsInsideItsParent) {
  const PlantGraph g = SmallTree();
  const std::vector<Axis> axes = g.Axes();
  BranchMeshOptions o;
  o.horizon_division = 12;
  Scene scene;
  BranchMeshSummary summary;
  ASSERT_TRUE(
      BuildBranchMesh(g, DefaultAppleSpecies(), o, &scene, &summary).ok());
  for (size_t a = 1; a < axes.size(); ++a) {
    const TriangleMesh& m = scene.MeshOf(a);
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int j = 0; j < 12; ++j) centre += m.positions[j].cast<double>();
    centre /= 12;
    // Distance to the parent's skeleton polyline near the insertion node.
    const PlantNode& base = g.node(axes[a].base_node);
    double dist = (centre - base.position).norm();
    EXPECT_LE(dist, base.radius) << "axis " << a;
    // Every vertex of the base ring lies within the parent's radius of it.
    for (int j = 0; j < 12; ++j) {
      EXPECT_LE((m.positions[j].cast<double>() - base.position).norm(),
                base.radius + 1e-6)
          << "axis " << a;
    }
  }
}

TEST(BranchMeshTest, TextureCoordinatesTilingAndRepeat) {
  const double length = 1.0;
  Species species = DefaultAppleSpecies();
  BranchTypeProperties& trunk = species.branch_types[0];
  ASSERT_EQ(trunk.type, BranchType::kTrunk);
  BranchMeshOptions o;
  o.convex_ratio = 0.0;
  o.tip_cut_angle_deg = 0.0;
  o.cap_trunk_base = false;
  o.horizon_division = 8;
  for (const char* mode : {"tiling", "repeat"}) {
    trunk.texture_mode = mode;
    trunk.texture_length = 0.2;
    trunk.texture_repeat = 3.0;
    Scene scene;
    BranchMeshSummary summary;
    ASSERT_TRUE(BuildBranchMesh(StraightTrunk(5, length, 0.03), species, o,
                                &scene, &summary)
                    .ok());
    const TriangleMesh& m = scene.MeshOf(0);
    ASSERT_EQ(m.uvs.size(), m.positions.size());
    const int rings = 5 * 4 + 1;
    for (int i = 0; i < rings * 9; ++i) {
      const double z = m.positions[i].z();
      const double v = std::string(mode) == "tiling" ? z / 0.2 : 3.0 * z;
      EXPECT_NEAR(m.uvs[i].y(), v, 1e-5) << mode << " " << i;
      EXPECT_NEAR(m.uvs[i].x(), (i % 9) / 8.0, 1e-6) << mode << " " << i;
    }
  }
}

TEST(BranchMeshTest, NodeBulgeEnlargesTheNodeRing) {
  const double r = 0.04;
  BranchMeshOptions o;
  o.convex_ratio = 0.5;
  o.vertical_division = 4;
  o.horizon_division = 6;
  o.cap_trunk_base = false;
  o.posture = BranchPosture::kStraight;
  Scene scene;
  BranchMeshSummary summary;
  ASSERT_TRUE(BuildBranchMesh(StraightTrunk(2, 1.0, r), DefaultAppleSpecies(),
                              o, &scene, &summary)
                  .ok());
  const TriangleMesh& m = scene.MeshOf(0);
  for (int ring = 0; ring < 9; ++ring) {
    const Eigen::Vector3f p = m.positions[ring * 7];
    const double radial = std::hypot(p.x(), p.y());
    // Ring 4 is the interior node: r (1 + 0.5); rings at d >= 0.25 are plain.
    EXPECT_NEAR(radial, ring == 4 ? 1.5 * r : r, 1e-6) << ring;
  }
}

TEST(BranchMeshTest, CuspidalTipEndsAtTheTipNode) {
  BranchMeshOptions o;
  o.tip = TipPosture::kCuspidal;
  o.horizon_division = 5;
  Scene scene;
  BranchMeshSummary summary;
  ASSERT_TRUE(BuildBranchMesh(StraightTrunk(2, 1.0, 0.05),
                              DefaultAppleSpecies(), o, &scene, &summary)
                  .ok());
  const TriangleMesh& m = scene.MeshOf(0);
  float top = -1;
  int at_top = 0;
  for (const Eigen::Vector3f& p : m.positions) top = std::max(top, p.z());
  for (const Eigen::Vector3f& p : m.positions) {
    if (p.z() == top) {
      ++at_top;
      EXPECT_NEAR(p.head<2>().norm(), 0.0f, 1e-7f);
    }
  }
  EXPECT_NEAR(top, 1.0f, 1e-6f);
  EXPECT_EQ(at_top, 5);  // one apex copy per side face
}

TEST(BranchMeshTest, SceneNodesCarryMetadataAndMaterials) {
  const PlantGraph g = SmallTree();
  const Species species = DefaultAppleSpecies();
  Scene scene;
  BranchMeshSummary summary;
  ASSERT_TRUE(
      BuildBranchMesh(g, species, BranchMeshOptions(), &scene, &summary).ok());
  const std::vector<Axis> axes = g.Axes();
  ASSERT_EQ(scene.nodes.size(), axes.size());
  std::set<int> materials;
  for (size_t a = 0; a < axes.size(); ++a) {
    const SceneNode& n = scene.nodes[a];
    EXPECT_EQ(n.name, "axis_" + std::to_string(a));
    EXPECT_EQ(n.organ, OrganType::kBranch);
    EXPECT_EQ(n.parent, -1);
    EXPECT_EQ(n.string_metadata.at("branch_type"),
              ToString(axes[a].branch_type));
    EXPECT_EQ(n.number_metadata.at("order"), axes[a].order);
    EXPECT_EQ(n.number_metadata.at("axis_id"), a);
    const int material = scene.MaterialOf(static_cast<int>(a));
    ASSERT_GE(material, 0);
    const Material& mat = scene.materials[material];
    EXPECT_EQ(mat.name, "bark_" + ToString(axes[a].branch_type));
    EXPECT_EQ(mat.base_color,
              species.FindBranchType(axes[a].branch_type)->color);
    materials.insert(material);
  }
  EXPECT_EQ(materials.size(), 3u);  // trunk, main branch, lateral branch
  EXPECT_EQ(scene.materials.size(), 3u);
}

TEST(BranchMeshTest, MergedHasOneNodeWithEveryTriangle) {
  const PlantGraph g = SmallTree();
  BranchMeshOptions o;
  Scene per_axis, merged;
  BranchMeshSummary s1, s2;
  ASSERT_TRUE(
      BuildBranchMesh(g, DefaultAppleSpecies(), o, &per_axis, &s1).ok());
  o.merged = true;
  ASSERT_TRUE(BuildBranchMesh(g, DefaultAppleSpecies(), o, &merged, &s2).ok());
  ASSERT_EQ(merged.nodes.size(), 1u);
  EXPECT_EQ(merged.nodes[0].name, "branches");
  const TriangleMesh a = per_axis.Merged();
  const TriangleMesh& b = merged.MeshOf(0);
  EXPECT_EQ(a.num_triangles(), b.num_triangles());
  ASSERT_EQ(a.positions.size(), b.positions.size());
  EXPECT_EQ(a.indices, b.indices);
  for (size_t i = 0; i < a.positions.size(); ++i) {
    EXPECT_EQ(a.positions[i], b.positions[i]);
    EXPECT_EQ(a.normals[i], b.normals[i]);
  }
}

TEST(BranchMeshTest, OutputIsDeterministic) {
  const PlantGraph g = SmallTree();
  Scene a, b;
  BranchMeshSummary s;
  ASSERT_TRUE(
      BuildBranchMesh(g, DefaultAppleSpecies(), BranchMeshOptions(), &a, &s)
          .ok());
  ASSERT_TRUE(
      BuildBranchMesh(g, DefaultAppleSpecies(), BranchMeshOptions(), &b, &s)
          .ok());
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  for (size_t i = 0; i < a.nodes.size(); ++i) {
    const TriangleMesh& x = a.MeshOf(i);
    const TriangleMesh& y = b.MeshOf(i);
    ASSERT_EQ(x.positions.size(), y.positions.size());
    EXPECT_EQ(0, std::memcmp(x.positions.data(), y.positions.data(),
                             x.positions.size() * sizeof(Eigen::Vector3f)));
    EXPECT_EQ(0, std::memcmp(x.normals.data(), y.normals.data(),
                             x.normals.size() * sizeof(Eigen::Vector3f)));
    EXPECT_EQ(0, std::memcmp(x.uvs.data(), y.uvs.data(),
                             x.uvs.size() * sizeof(Eigen::Vector2f)));
    EXPECT_EQ(x.indices, y.indices);
  }
}

TEST(BranchMeshTest, MissingRadiiComeFromThePipeModel) {
  PlantGraph g = SmallTree();
  for (int i = 0; i < g.size(); ++i) g.mutable_node(i).radius = 0.0;
  Scene scene;
  BranchMeshSummary summary;
  ASSERT_TRUE(BuildBranchMesh(g, DefaultAppleSpecies(), BranchMeshOptions(),
                              &scene, &summary)
                  .ok());
  EXPECT_EQ(summary.num_radii_filled, g.size());
  BranchMeshOptions strict;
  strict.fill_missing_radii = false;
  const Status s =
      BuildBranchMesh(g, DefaultAppleSpecies(), strict, &scene, &summary);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("node 0"), std::string::npos) << s.message();
}

TEST(BranchMeshTest, ProgressCanCancel) {
  BranchMeshOptions o;
  std::vector<double> seen;
  o.progress = [&](double f) {
    seen.push_back(f);
    return seen.size() < 2;
  };
  Scene scene;
  BranchMeshSummary summary;
  ASSERT_TRUE(
      BuildBranchMesh(SmallTree(), DefaultAppleSpecies(), o, &scene, &summary)
          .ok());
  EXPECT_TRUE(summary.cancelled);
  EXPECT_TRUE(scene.nodes.empty());
  EXPECT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0], 0.0);
}

TEST(BranchMeshTest, GlbOfTheMeshPassesTheValidator) {
  const std::string dir = testing::TempDir("branch_mesh_glb");
  for (bool merged : {false, true}) {
    BranchMeshOptions o;
    o.merged = merged;
    o.tip = merged ? TipPosture::kCuspidal : TipPosture::kOblique;
    Scene scene;
    BranchMeshSummary summary;
    ASSERT_TRUE(
        BuildBranchMesh(SmallTree(), DefaultAppleSpecies(), o, &scene, &summary)
            .ok());
    const std::string path =
        dir + (merged ? "/tree_merged.glb" : "/tree_axes.glb");
    const Status s = WriteScene(path, scene);
    ASSERT_TRUE(s.ok()) << s.ToString();
    const testing::CommandResult v = testing::ValidateGltf(path);
    EXPECT_EQ(v.exit_code, 0) << v.output;
    Scene back;
    ASSERT_TRUE(ReadScene(path, &back).ok());
    EXPECT_EQ(back.num_triangles(), scene.num_triangles());
    EXPECT_EQ(back.nodes.size(), scene.nodes.size());
  }
}

TEST(BranchMeshTest, EnumStrings) {
  BranchPosture p;
  TipPosture t;
  EXPECT_TRUE(FromString(ToString(BranchPosture::kStraight), &p));
  EXPECT_EQ(p, BranchPosture::kStraight);
  EXPECT_TRUE(FromString(ToString(TipPosture::kCuspidal), &t));
  EXPECT_EQ(t, TipPosture::kCuspidal);
  EXPECT_FALSE(FromString("curly", &p));
  EXPECT_FALSE(FromString("round", &t));
}

}  // namespace
}  // namespace plantkit
