#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/test_util.h"
#include "data_formats/scene_io_test_util.h"
#include "plantkit/data_formats/scene_io.h"

namespace plantkit {
namespace {

using testing::ExpectSameMesh;
using testing::TempDir;
using testing::ThreeNodeScene;

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

int CountLines(const std::string& text, const std::string& prefix) {
  int n = 0;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(prefix, 0) == 0) ++n;
  }
  return n;
}

// Y up by default, as Blender's and three.js's OBJ import expect: plantkit
// (x, y, z) is written (x, z, -y); ReadScene undoes it from the header line.
// --up z (ObjUpAxis::kZ) keeps plantkit's frame.
TEST(SceneIoObj, YUpByDefaultAndReadBackInPlantkitFrame) {
  const std::string dir = TempDir("scene_io_obj_up");
  const Scene scene = ThreeNodeScene();
  ASSERT_TRUE(WriteScene(dir + "/y.obj", scene).ok());
  const std::string y = ReadText(dir + "/y.obj");
  EXPECT_NE(y.find("# plantkit frame: metres, Y up (x, z, -y)\n"),
            std::string::npos);
  // The trunk sheet is 2 m tall along plantkit +Z: file y up to 2, z = 0;
  // its normal -Y becomes +Z.
  float max_y = -1, max_abs_z = 0;
  std::istringstream in(y);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("o ", 0) == 0 && line != "o axis_0") break;
    float a, b, c;
    if (std::sscanf(line.c_str(), "v %f %f %f", &a, &b, &c) == 3) {
      max_y = std::max(max_y, b);
      max_abs_z = std::max(max_abs_z, std::fabs(c));
    }
    if (line.rfind("vn ", 0) == 0) EXPECT_EQ(line, "vn 0 0 1");
  }
  EXPECT_FLOAT_EQ(max_y, 2.0f);
  EXPECT_EQ(max_abs_z, 0.0f);
  Scene back;
  ASSERT_TRUE(ReadScene(dir + "/y.obj", &back).ok());
  ExpectSameMesh(scene.Merged(), back.Merged(), 1e-6f);

  SceneWriteOptions z_up;
  z_up.obj_up = ObjUpAxis::kZ;
  ASSERT_TRUE(WriteScene(dir + "/z.obj", scene, z_up).ok());
  const std::string z = ReadText(dir + "/z.obj");
  EXPECT_NE(z.find("# plantkit frame: metres, Z up\n"), std::string::npos);
  EXPECT_NE(z.find("\nvn 0 -1 0\n"), std::string::npos);
  ASSERT_TRUE(ReadScene(dir + "/z.obj", &back).ok());
  ExpectSameMesh(scene.Merged(), back.Merged(), 1e-6f);
  ObjUpAxis up;
  EXPECT_TRUE(FromString("z", &up));
  EXPECT_EQ(up, ObjUpAxis::kZ);
  EXPECT_FALSE(FromString("x", &up));
}

TEST(SceneIoObj, WritesObjAndMtlWithIndependentCounts) {
  const std::string dir = TempDir("scene_io_obj_write");
  ASSERT_TRUE(WriteScene(dir + "/tree.obj", ThreeNodeScene()).ok());
  const std::string obj = ReadText(dir + "/tree.obj");
  const std::string mtl = ReadText(dir + "/tree.mtl");
  // 4x6, 2x2 and 1x2 grids: 35 + 9 + 6 vertices, 48 + 8 + 4 triangles.
  EXPECT_EQ(CountLines(obj, "v "), 50);
  EXPECT_EQ(CountLines(obj, "vt "), 50);
  EXPECT_EQ(CountLines(obj, "vn "), 50);
  EXPECT_EQ(CountLines(obj, "f "), 60);
  EXPECT_EQ(CountLines(obj, "o "), 3);
  EXPECT_EQ(CountLines(obj, "usemtl "), 3);
  EXPECT_EQ(CountLines(obj, "mtllib tree.mtl"), 1);
  EXPECT_NE(obj.find("o leaf_3\n"), std::string::npos);
  EXPECT_NE(obj.find("usemtl bark\n"), std::string::npos);
  // bark, leaf and the default for the flower, which has no material.
  EXPECT_EQ(CountLines(mtl, "newmtl "), 3);
  EXPECT_NE(mtl.find("newmtl leaf\nKa 0 0 0\nKd 0.1 0.6 0.1\n"),
            std::string::npos)
      << mtl;
  EXPECT_NE(mtl.find("d 0.5\n"), std::string::npos);
  EXPECT_NE(mtl.find("Pm 0.25\n"), std::string::npos);
  // The first face of the second node refers to its own vertices, after the
  // trunk's 35: grid vertex (0,0), (1,0), (1,1) -> 36, 37, 40.
  EXPECT_NE(obj.find("f 36/36/36 37/37/37 40/40/40\n"), std::string::npos);
}

TEST(SceneIoObj, RoundTrip) {
  const std::string dir = TempDir("scene_io_obj_round_trip");
  const std::string path = dir + "/tree.obj";
  const Scene scene = ThreeNodeScene();
  ASSERT_TRUE(WriteScene(path, scene).ok());
  Scene back;
  const Status status = ReadScene(path, &back);
  ASSERT_TRUE(status.ok()) << status.ToString();
  ASSERT_EQ(back.nodes.size(), 3u);
  ASSERT_EQ(back.materials.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    SCOPED_TRACE(k);
    EXPECT_EQ(back.nodes[k].name, scene.nodes[k].name);
    ExpectSameMesh(scene.MeshOf(k), back.MeshOf(k));
  }
  EXPECT_EQ(back.MaterialOf(0), 0);
  EXPECT_EQ(back.MaterialOf(1), 1);
  EXPECT_EQ(back.MaterialOf(2), 2);
  EXPECT_EQ(back.materials[2].name, "default");
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(back.materials[k].name, scene.materials[k].name);
    EXPECT_TRUE(back.materials[k].base_color.isApprox(
        scene.materials[k].base_color, 1e-6f));
    EXPECT_FLOAT_EQ(back.materials[k].roughness, scene.materials[k].roughness);
    EXPECT_FLOAT_EQ(back.materials[k].metallic, scene.materials[k].metallic);
  }
}

TEST(SceneIoObj, NoMaterialsMeansNoMtl) {
  const std::string dir = TempDir("scene_io_obj_no_mtl");
  Scene scene = ThreeNodeScene();
  scene.materials.clear();
  for (SceneMesh& mesh : scene.meshes) mesh.material = -1;
  ASSERT_TRUE(WriteScene(dir + "/plain.obj", scene).ok());
  EXPECT_FALSE(std::filesystem::exists(dir + "/plain.mtl"));
  Scene back;
  ASSERT_TRUE(ReadScene(dir + "/plain.obj", &back).ok());
  EXPECT_TRUE(back.materials.empty());
  EXPECT_EQ(back.num_triangles(), 60);
}

TEST(SceneIoObj, ParsesHandWrittenObj) {
  // A unit square as one quad (fan-split into 2 triangles), a triangle with
  // negative (relative) indices, shared positions with different normals.
  const std::string text =
      "# hand written\n"
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\r\n"
      "vn 0 0 1\nvn 0 0 -1\n"
      "g quad\n"
      "f 1//1 2//1 3//1 4//1\n"
      "g flip\n"
      "usemtl red\n"
      "f -4//2 -2//2 -3//2\n";
  Scene scene;
  const Status status = ParseObj(text, "hand.obj", &scene);
  ASSERT_TRUE(status.ok()) << status.ToString();
  ASSERT_EQ(scene.nodes.size(), 2u);
  EXPECT_EQ(scene.nodes[0].name, "quad");
  EXPECT_EQ(scene.MeshOf(0).num_vertices(), 4);
  EXPECT_EQ(scene.MeshOf(0).num_triangles(), 2);
  EXPECT_EQ(scene.MeshOf(0).indices,
            (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3}));
  EXPECT_EQ(scene.MaterialOf(0), -1);
  EXPECT_TRUE(scene.MeshOf(0).uvs.empty());
  EXPECT_EQ(scene.nodes[1].name, "flip");
  EXPECT_EQ(scene.MaterialOf(1), 0);
  ASSERT_EQ(scene.materials.size(), 1u);
  EXPECT_EQ(scene.materials[0].name, "red");
  ASSERT_EQ(scene.MeshOf(1).num_vertices(), 3);
  // Vertices in the order of their `v` lines: v1, v2, v3; the face is
  // v1 v3 v2.
  EXPECT_EQ(scene.MeshOf(1).positions[1], Eigen::Vector3f(1, 0, 0));
  EXPECT_EQ(scene.MeshOf(1).positions[2], Eigen::Vector3f(1, 1, 0));
  EXPECT_EQ(scene.MeshOf(1).indices, (std::vector<std::uint32_t>{0, 2, 1}));
  EXPECT_EQ(scene.MeshOf(1).normals[0], Eigen::Vector3f(0, 0, -1));
}

TEST(SceneIoObj, PositionSharedByManyTextureCoordinates) {
  // Position 1 is used with 30 texture coordinates (past the reader's short
  // per-position chain), each combination twice: 30 vertices, each face's
  // corner keeps its own uv, the repeated combinations share a vertex.
  std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  for (int t = 0; t < 30; ++t) text += "vt " + std::to_string(t) + " 0\n";
  text += "vt 0 1\n";  // 31: for positions 2 and 3
  for (int rep = 0; rep < 2; ++rep) {
    for (int t = 1; t <= 30; ++t) {
      text += "f 1/" + std::to_string(t) + " 2/31 3/31\n";
    }
  }
  Scene scene;
  const Status status = ParseObj(text, "fan.obj", &scene);
  ASSERT_TRUE(status.ok()) << status.ToString();
  ASSERT_EQ(scene.nodes.size(), 1u);
  const TriangleMesh& mesh = scene.MeshOf(0);
  EXPECT_EQ(mesh.num_vertices(), 32);
  ASSERT_EQ(mesh.num_triangles(), 60);
  for (int f = 0; f < 60; ++f) {
    const std::uint32_t corner = mesh.indices[3 * f];
    EXPECT_EQ(mesh.positions[corner], Eigen::Vector3f(0, 0, 0));
    EXPECT_EQ(mesh.uvs[corner].x(), static_cast<float>(f % 30)) << f;
    EXPECT_EQ(mesh.indices[3 * f + 1], mesh.indices[1]);
  }
  // A second object reuses the same indices afresh.
  Scene two;
  ASSERT_TRUE(
      ParseObj(text + "o second\nf 1/5 2/31 3/31\n", "two.obj", &two).ok());
  ASSERT_EQ(two.nodes.size(), 2u);
  EXPECT_EQ(two.MeshOf(1).num_vertices(), 3);
  EXPECT_EQ(two.MeshOf(1).uvs[0].x(), 4.0f);
}

TEST(SceneIoObj, ErrorsNameFileAndLine) {
  Scene scene;
  Status status =
      ParseObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "t.obj", &scene);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_EQ(status.message().rfind("t.obj:4: ", 0), 0u) << status.message();
  status = ParseObj("v 0 0 0\nv 1 zero 0\n", "t.obj", &scene);
  EXPECT_EQ(status.message().rfind("t.obj:2: ", 0), 0u) << status.message();
  status = ParseObj("v 0 0 0\nv 1 0 0\nf 1 2\n", "t.obj", &scene);
  EXPECT_EQ(status.message().rfind("t.obj:3: ", 0), 0u) << status.message();
  status = ParseMtl("Kd 1 0 0\n", "t.mtl", &scene);
  EXPECT_EQ(status.message().rfind("t.mtl:1: ", 0), 0u) << status.message();

  const std::string dir = TempDir("scene_io_obj_errors");
  { std::ofstream(dir + "/bad.obj") << "o a\nv 0 0 0\nf 1 1 x\n"; }
  status = ReadScene(dir + "/bad.obj", &scene);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_NE(status.message().find("bad.obj:3: "), std::string::npos)
      << status.message();
  EXPECT_TRUE(scene.nodes.empty());
  EXPECT_EQ(ReadScene(dir + "/missing.obj", &scene).code(),
            StatusCode::kNotFound);
}

}  // namespace
}  // namespace plantkit
