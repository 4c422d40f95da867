#include "plantkit/data_formats/ply_skeleton.h"

#include <gtest/gtest.h>

#include <fstream>

#include "common/test_util.h"

namespace plantkit {
namespace {

PlantGraph SamplePlant() {
  PlantGraph g;
  g.AddRoot(Eigen::Vector3d(0, 0, 0), 0.02);
  g.AddNode(0, EdgeType::kSuccessor, Eigen::Vector3d(0.01, 0.0, 0.3), 0.015);
  g.AddNode(1, EdgeType::kSuccessor, Eigen::Vector3d(0.0, 0.01, 0.6), 0.01);
  g.AddNode(1, EdgeType::kBranch, Eigen::Vector3d(0.2, 0.0, 0.4), 0.005,
            BranchType::kMainBranch);
  g.AddNode(1, EdgeType::kBranch, Eigen::Vector3d(-0.2, 0.1, 0.45), 0.0,
            BranchType::kMainBranch);
  g.AddNode(3, EdgeType::kSuccessor, Eigen::Vector3d(1.0 / 3.0, 1e-17, 0.5),
            0.004, static_cast<BranchType>(101));
  g.AddNode(5, EdgeType::kBranch, Eigen::Vector3d(0.4, 0.1, 0.55), 0.002,
            BranchType::kLateralBranch);
  return g;
}

void ExpectSameSkeleton(const PlantGraph& a, const PlantGraph& b) {
  ASSERT_EQ(a.size(), b.size());
  for (int i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.node(i).position, b.node(i).position) << i;
    EXPECT_EQ(a.node(i).radius, b.node(i).radius) << i;
    EXPECT_EQ(a.node(i).parent, b.node(i).parent) << i;
    EXPECT_EQ(a.node(i).edge, b.node(i).edge) << i;
    EXPECT_EQ(a.node(i).branch_type, b.node(i).branch_type) << i;
  }
}

TEST(PlySkeleton, AsciiAndBinaryRoundTripsAreExact) {
  const PlantGraph g = SamplePlant();
  const std::string dir = testing::TempDir("ply_skeleton");
  for (PlyEncoding encoding :
       {PlyEncoding::kAscii, PlyEncoding::kBinaryLittleEndian}) {
    const std::string path = dir + "/s.ply";
    ASSERT_TRUE(WritePlySkeleton(path, g, encoding).ok());
    PlantGraph back;
    Status s = ReadPlySkeleton(path, &back);
    ASSERT_TRUE(s.ok()) << s.ToString();
    ExpectSameSkeleton(g, back);
  }
}

TEST(PlySkeleton, HeaderFollowsTheSkeletonConvention) {
  std::string text;
  ASSERT_TRUE(
      PlySkeletonToString(SamplePlant(), PlyEncoding::kAscii, &text).ok());
  for (const char* line : {"ply\nformat ascii 1.0\n", "element vertex 7\n",
                           "property double x\n", "property double radius\n",
                           "property int branch_type\n", "element edge 6\n",
                           "property int vertex1\nproperty int "
                           "vertex2\nproperty uchar edge_type\nend_header\n",
                           "\n0 1 0\n", "\n1 3 1\n"}) {
    EXPECT_NE(text.find(line), std::string::npos) << line;
  }
}

TEST(PlySkeleton, ReadsEasy3dStyleGraphInAnyOrder) {
  // float coordinates, radius as v:radius would be exported, edges as
  // vertex_indices lists, no edge_type and no branch_type, vertices not
  // parent-first, an extra colour property and a face element.
  const std::string text =
      "ply\r\nformat ascii 1.0\r\ncomment from another tool\r\n"
      "element vertex 4\r\nproperty float x\r\nproperty float y\r\nproperty "
      "float z\r\n"
      "property uchar red\r\nproperty float radius\r\n"
      "element edge 3\r\nproperty list uchar int vertex_indices\r\n"
      "element face 0\r\nproperty list uchar int "
      "vertex_indices\r\nend_header\r\n"
      "0 0 1 255 0.01\r\n0 0 0 255 0.02\r\n1 0 1 255 0.005\r\n0 0 2 255 "
      "0.008\r\n"
      "2 1 0\r\n2 0 3\r\n2 0 2\r\n";
  PlantGraph g;
  Status s = ParsePlySkeleton(text, "e.ply", &g);
  ASSERT_TRUE(s.ok()) << s.ToString();
  ASSERT_EQ(g.size(), 4);
  EXPECT_EQ(g.node(0).position, Eigen::Vector3d(0, 0, 0));  // the root first
  EXPECT_FLOAT_EQ(static_cast<float>(g.node(0).radius), 0.02f);
  // Vertex 0 (z = 1): successor is vertex 3 (first edge), branch vertex 2.
  EXPECT_EQ(g.Axes().size(), 2u);
  EXPECT_DOUBLE_EQ(g.TotalLength(), 3.0);
  EXPECT_EQ(g.MaxBranchOrder(), 1);
  const std::vector<Axis> axes = g.Axes();
  EXPECT_EQ(axes[0].nodes.size(), 3u);
  EXPECT_EQ(axes[1].branch_type, BranchType::kMainBranch);
}

TEST(PlySkeleton, ErrorsNameFileAndLine) {
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty double x\nproperty "
      "double y\n"
      "property double z\nelement edge 1\nproperty int vertex1\nproperty int "
      "vertex2\n"
      "end_header\n";
  struct Case {
    std::string text;
    const char* message;
  } cases[] = {
      {header + "0 0 0\n0 0\n0 1\n",
       "t.ply:12: too few values for element 'vertex'"},
      {header + "0 0 0\n0 0 1 5\n0 1\n", "t.ply:12: expected 3 values, got 4"},
      {header + "0 0 0\n0 0 1\n0 7\n",
       "t.ply: edge 0 has bad vertex indices 0 7 (2 vertices)"},
      {header + "0 0 0\n0 0 1\n", "t.ply: file ends inside element 'edge'"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty double "
       "q\nend_header\n1\n",
       "t.ply:3: element vertex needs x, y and z"},
      {"solid\n", "t.ply:1: not a PLY file (no 'ply' line)"},
  };
  for (const Case& c : cases) {
    PlantGraph g;
    Status s = ParsePlySkeleton(c.text, "t.ply", &g);
    EXPECT_EQ(s.code(), StatusCode::kInvalidInput) << c.text;
    EXPECT_EQ(s.message(), c.message) << c.text;
  }
}

}  // namespace
}  // namespace plantkit
