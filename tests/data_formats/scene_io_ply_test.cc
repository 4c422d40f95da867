#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "common/test_util.h"
#include "data_formats/scene_io_test_util.h"
#include "plantkit/data_formats/scene_io.h"

namespace plantkit {
namespace {

using testing::ExpectSameMesh;
using testing::TempDir;
using testing::ThreeNodeScene;

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(SceneIoPly, BinaryLayoutIsWhatTheHeaderSays) {
  const std::string dir = TempDir("scene_io_ply_layout");
  const std::string path = dir + "/tree.ply";
  ASSERT_TRUE(WriteScene(path, ThreeNodeScene()).ok());
  const std::string bytes = ReadBytes(path);
  const size_t end = bytes.find("end_header\n");
  ASSERT_NE(end, std::string::npos);
  const std::string header = bytes.substr(0, end);
  EXPECT_EQ(header.rfind("ply\nformat binary_little_endian 1.0\n", 0), 0u);
  EXPECT_NE(header.find("element vertex 50\n"), std::string::npos);
  EXPECT_NE(header.find("element face 60\n"), std::string::npos);
  EXPECT_NE(header.find("property float nx\n"), std::string::npos);
  EXPECT_NE(header.find("property float texture_u\n"), std::string::npos);
  EXPECT_NE(header.find("property list uchar uint vertex_indices\n"),
            std::string::npos);
  EXPECT_NE(header.find("property uchar red\nproperty uchar green\n"
                        "property uchar blue\n"),
            std::string::npos);
  // 50 vertices of 8 floats and 3 colour bytes, 60 faces of 1 + 3 * 4 bytes.
  EXPECT_EQ(bytes.size() - (end + 11), 50u * 35 + 60u * 13);
  // First vertex: the trunk origin (0, 0, 0), normal -Y, bark colour
  // (0.4, 0.25, 0.1) * 255 rounded.
  float v[8];
  std::memcpy(v, bytes.data() + end + 11, sizeof(v));
  EXPECT_EQ(v[0], 0.0f);
  EXPECT_EQ(v[4], -1.0f);
  const unsigned char* rgb =
      reinterpret_cast<const unsigned char*>(bytes.data() + end + 11 + 32);
  EXPECT_EQ(rgb[0], 102);
  EXPECT_EQ(rgb[1], 64);
  EXPECT_EQ(rgb[2], 26);
}

// Each vertex carries its node's material colour: the trunk's 35 vertices
// bark, the leaf's 9 leaf green, the flower's 6 (no material) the default.
TEST(SceneIoPly, VertexColoursFollowTheMaterials) {
  const std::string dir = TempDir("scene_io_ply_colours");
  const std::string path = dir + "/tree.ply";
  SceneWriteOptions options;
  options.ply_encoding = PlyEncoding::kAscii;
  ASSERT_TRUE(WriteScene(path, ThreeNodeScene(), options).ok());
  std::istringstream in(ReadBytes(path));
  std::string line;
  while (std::getline(in, line) && line != "end_header") {
  }
  std::map<std::string, int> count;
  for (int i = 0; i < 50 && std::getline(in, line); ++i) {
    std::istringstream fields(line);
    std::vector<std::string> f;
    for (std::string t; fields >> t;) f.push_back(t);
    ASSERT_EQ(f.size(), 11u) << line;  // x y z nx ny nz u v r g b
    ++count[f[8] + " " + f[9] + " " + f[10]];
  }
  const Eigen::Vector4f d = Material().base_color;
  const auto byte = [](float c) {
    return std::to_string(std::lround(255 * c));
  };
  EXPECT_EQ(count["102 64 26"], 35);
  EXPECT_EQ(count["26 153 26"], 9);
  EXPECT_EQ(count[byte(d[0]) + " " + byte(d[1]) + " " + byte(d[2])], 6);
  // Off: today's layout without colour.
  options.ply_vertex_colors = false;
  ASSERT_TRUE(WriteScene(path, ThreeNodeScene(), options).ok());
  EXPECT_EQ(ReadBytes(path).find("property uchar red"), std::string::npos);
}

TEST(SceneIoPly, BinaryAndAsciiRoundTrip) {
  const std::string dir = TempDir("scene_io_ply_round_trip");
  const Scene scene = ThreeNodeScene();
  const TriangleMesh merged = scene.Merged();
  for (PlyEncoding encoding :
       {PlyEncoding::kBinaryLittleEndian, PlyEncoding::kAscii}) {
    SCOPED_TRACE(ToString(encoding));
    const std::string path =
        dir + "/tree_" + std::string(ToString(encoding)) + ".ply";
    SceneWriteOptions options;
    options.ply_encoding = encoding;
    ASSERT_TRUE(WriteScene(path, scene, options).ok());
    Scene back;
    const Status status = ReadScene(path, &back);
    ASSERT_TRUE(status.ok()) << status.ToString();
    ASSERT_EQ(back.nodes.size(), 1u);
    ExpectSameMesh(merged, back.MeshOf(0));
    std::vector<PlyElementInfo> elements;
    ASSERT_TRUE(ReadPlyHeader(path, &elements).ok());
    ASSERT_EQ(elements.size(), 2u);
    EXPECT_EQ(elements[0].name, "vertex");
    EXPECT_EQ(elements[0].count, 50);
    EXPECT_EQ(elements[1].name, "face");
    EXPECT_EQ(elements[1].count, 60);
  }
}

TEST(SceneIoPly, ParsesQuadsSkipsOtherElementsAndBigEndian) {
  const std::string ascii =
      "ply\r\nformat ascii 1.0\r\ncomment hand written\r\n"
      "element vertex 4\r\nproperty double x\r\nproperty double y\r\n"
      "property double z\r\nproperty uchar red\r\n"
      "element edge 1\r\nproperty int vertex1\r\nproperty int vertex2\r\n"
      "element face 1\r\nproperty list uchar int vertex_index\r\n"
      "end_header\r\n"
      "0 0 0 255\r\n1 0 0 0\r\n1 1 0 0\r\n0 1 0 0\r\n0 1\r\n4 0 1 2 3\r\n";
  Scene scene;
  Status status = ParsePly(ascii, "quad.ply", &scene);
  ASSERT_TRUE(status.ok()) << status.ToString();
  ASSERT_EQ(scene.nodes.size(), 1u);
  EXPECT_EQ(scene.nodes[0].name, "quad");
  EXPECT_EQ(scene.MeshOf(0).indices,
            (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3}));
  EXPECT_TRUE(scene.MeshOf(0).normals.empty());

  // The same triangle, big endian floats and ushort indices.
  std::string be =
      "ply\nformat binary_big_endian 1.0\nelement vertex 3\n"
      "property float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar ushort vertex_indices\n"
      "end_header\n";
  const float xyz[9] = {0, 0, 0, 2, 0, 0, 0, 3, 0.5f};
  for (float f : xyz) {
    unsigned char b[4];
    std::memcpy(b, &f, 4);
    be.push_back(b[3]);
    be.push_back(b[2]);
    be.push_back(b[1]);
    be.push_back(b[0]);
  }
  be += std::string("\x03\x00\x00\x00\x01\x00\x02", 7);
  Scene scene_be;
  status = ParsePly(be, "be.ply", &scene_be);
  ASSERT_TRUE(status.ok()) << status.ToString();
  ASSERT_EQ(scene_be.MeshOf(0).num_vertices(), 3);
  EXPECT_EQ(scene_be.MeshOf(0).positions[2], Eigen::Vector3f(0, 3, 0.5f));
  EXPECT_EQ(scene_be.MeshOf(0).indices, (std::vector<std::uint32_t>{0, 1, 2}));
}

TEST(SceneIoPly, ErrorsNameFileAndLine) {
  Scene scene;
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  Status status =
      ParsePly(head + "0 0 0\n1 0 0\n0 one 0\n3 0 1 2\n", "t.ply", &scene);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_EQ(status.message().rfind("t.ply:12: ", 0), 0u) << status.message();
  status = ParsePly(head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "t.ply", &scene);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_NE(status.message().find("vertex 3"), std::string::npos)
      << status.message();
  status = ParsePly(
      "ply\nformat ascii 1.0\nelement vertex 1000000000\n"
      "property float x\nproperty float y\nproperty float z\n"
      "end_header\n0 0 0\n",
      "t.ply", &scene);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_NE(status.message().find("too short"), std::string::npos);
  status = ParsePly("solid stl\n", "t.ply", &scene);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  status = ParsePly(
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty foo x\n"
      "end_header\n",
      "t.ply", &scene);
  EXPECT_EQ(status.message().rfind("t.ply:4: ", 0), 0u) << status.message();
}

}  // namespace
}  // namespace plantkit
