// Organs in the PLY skeleton: an "organ" element, written only when the plant
// has organs, read back onto the same nodes (ascii and binary).
#include <gtest/gtest.h>

#include "plantkit/data_formats/ply_skeleton.h"

namespace plantkit {
namespace {

PlantGraph PlantWithLeaves() {
  PlantGraph g;
  g.AddRoot({0, 0, 0}, 0.01);
  g.AddNode(0, EdgeType::kSuccessor, {0, 0, 0.1});
  g.AddNode(1, EdgeType::kSuccessor, {0, 0, 0.2});
  g.AddNode(1, EdgeType::kBranch, {0.1, 0, 0.15});
  for (int i = 1; i < 4; ++i) {
    Organ o;
    o.type = i == 3 ? OrganType::kFlower : OrganType::kLeaf;
    o.node = g.id_of(i);
    o.position = g.node(i).position;
    o.orientation = Eigen::Quaterniond(
        Eigen::AngleAxisd(0.4 * i, Eigen::Vector3d(1, 2, 3).normalized()));
    o.length = 0.05 * i;
    o.width = 0.02 * i;
    g.AddOrgan(o);
  }
  return g;
}

TEST(PlySkeletonOrgans, RoundTripAsciiAndBinary) {
  const PlantGraph g = PlantWithLeaves();
  for (PlyEncoding encoding :
       {PlyEncoding::kAscii, PlyEncoding::kBinaryLittleEndian}) {
    std::string contents;
    ASSERT_TRUE(PlySkeletonToString(g, encoding, &contents).ok());
    EXPECT_NE(contents.find("element organ 3"), std::string::npos);
    PlantGraph back;
    const Status s = ParsePlySkeleton(contents, "t.ply", &back);
    ASSERT_TRUE(s.ok()) << s.message();
    ASSERT_EQ(back.num_organs(), 3);
    const std::vector<OrganId> a = g.organ_ids(), b = back.organ_ids();
    for (size_t k = 0; k < a.size(); ++k) {
      const Organ& x = g.organ(a[k]);
      const Organ& y = back.organ(b[k]);
      EXPECT_EQ(x.type, y.type);
      EXPECT_EQ(g.index_of(x.node), back.index_of(y.node));
      EXPECT_EQ(x.position, y.position);
      EXPECT_EQ(x.orientation.coeffs(), y.orientation.coeffs());
      EXPECT_EQ(x.length, y.length);
      EXPECT_EQ(x.width, y.width);
    }
  }
}

TEST(PlySkeletonOrgans, PlainSkeletonHasNoOrganElement) {
  PlantGraph g;
  g.AddRoot({0, 0, 0});
  g.AddNode(0, EdgeType::kSuccessor, {0, 0, 1});
  std::string contents;
  ASSERT_TRUE(PlySkeletonToString(g, PlyEncoding::kAscii, &contents).ok());
  EXPECT_EQ(contents.find("organ"), std::string::npos);
}

TEST(PlySkeletonOrgans, BadOrganRecordsNameTheOrgan) {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty double x\n"
      "property double y\nproperty double z\nelement edge 1\n"
      "property int vertex1\nproperty int vertex2\n"
      "element organ 1\nproperty int vertex\nproperty uchar organ_type\n"
      "property double x\nproperty double y\nproperty double z\n"
      "property double qw\nproperty double qx\nproperty double qy\n"
      "property double qz\nproperty double length\nproperty double width\n"
      "end_header\n0 0 0\n0 0 1\n0 1\n";
  PlantGraph g;
  Status s =
      ParsePlySkeleton(head + "5 0 0 0 0 1 0 0 0 0.1 0.1\n", "t.ply", &g);
  EXPECT_EQ(s.message(), "t.ply: organ 0 has a bad vertex index 5");
  s = ParsePlySkeleton(head + "1 9 0 0 0 1 0 0 0 0.1 0.1\n", "t.ply", &g);
  EXPECT_EQ(s.message(), "t.ply: organ 0 has an unknown organ_type 9");
  s = ParsePlySkeleton(head + "1 0 0 0 0 2 0 0 0 0.1 0.1\n", "t.ply", &g);
  EXPECT_EQ(s.message(),
            "t.ply: organ 0 has a non-finite value, a negative size or a "
            "non-unit quaternion");
  s = ParsePlySkeleton(head + "1 0 0 0 0.5 1 0 0 0 0.1 0.1\n", "t.ply", &g);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(g.num_organs(), 1);
  EXPECT_EQ(g.organ(g.organ_ids()[0]).node, g.id_of(1));
}

}  // namespace
}  // namespace plantkit
