#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/test_util.h"
#include "data_formats/scene_io_test_util.h"
#include "plantkit/data_formats/scene_io.h"

namespace plantkit {
namespace {

using testing::GridMesh;
using testing::TempDir;
using testing::ThreeNodeScene;
using testing::ValidateGltf;

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Parses the GLB container by hand (independent of tinygltf): JSON chunk and
// BIN chunk.
void SplitGlb(const std::string& bytes,
              nlohmann::json* json,
              std::string* bin) {
  ASSERT_GE(bytes.size(), 20u);
  ASSERT_EQ(bytes.substr(0, 4), "glTF");
  std::uint32_t version, length, json_length, json_type;
  std::memcpy(&version, bytes.data() + 4, 4);
  std::memcpy(&length, bytes.data() + 8, 4);
  std::memcpy(&json_length, bytes.data() + 12, 4);
  std::memcpy(&json_type, bytes.data() + 16, 4);
  EXPECT_EQ(version, 2u);
  EXPECT_EQ(length, bytes.size());
  EXPECT_EQ(json_type, 0x4E4F534Au);
  EXPECT_EQ(json_length % 4, 0u);
  *json = nlohmann::json::parse(bytes.substr(20, json_length));
  const size_t bin_start = 20 + json_length;
  ASSERT_GE(bytes.size(), bin_start + 8);
  std::uint32_t bin_length;
  std::memcpy(&bin_length, bytes.data() + bin_start, 4);
  EXPECT_EQ(bin_length % 4, 0u);
  *bin = bytes.substr(bin_start + 8, bin_length);
}

void ExpectValid(const std::string& path) {
  const testing::CommandResult r = ValidateGltf(path);
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST(SceneIoGltf, GlbPerNodeIsValidAndKeepsNamesMaterialsExtras) {
  const std::string dir = TempDir("scene_io_glb_per_node");
  const std::string path = dir + "/tree.glb";
  const Scene scene = ThreeNodeScene();
  ASSERT_TRUE(WriteScene(path, scene).ok());
  ExpectValid(path);

  nlohmann::json json;
  std::string bin;
  SplitGlb(ReadBytes(path), &json, &bin);
  EXPECT_EQ(json["asset"]["generator"], "plantkit");
  ASSERT_EQ(json["nodes"].size(), 3u);
  EXPECT_EQ(json["nodes"][0]["name"], "axis_0");
  EXPECT_EQ(json["nodes"][1]["name"], "leaf_3");
  EXPECT_EQ(json["nodes"][2]["name"], "flower_1");
  EXPECT_EQ(json["nodes"][0]["extras"]["organ"], "branch");
  EXPECT_EQ(json["nodes"][0]["extras"]["rank"], 7.0);
  EXPECT_EQ(json["nodes"][1]["extras"]["organ"], "leaf");
  EXPECT_EQ(json["nodes"][1]["extras"]["rank"], 3.0);
  EXPECT_EQ(json["scenes"][0]["extras"]["species"], "Malus domestica");
  ASSERT_EQ(json["materials"].size(), 2u);
  EXPECT_EQ(json["materials"][1]["name"], "leaf");
  EXPECT_FLOAT_EQ(
      json["materials"][1]["pbrMetallicRoughness"]["baseColorFactor"][1]
          .get<float>(),
      0.6f);
  EXPECT_FLOAT_EQ(json["materials"][1]["pbrMetallicRoughness"]["metallicFactor"]
                      .get<float>(),
                  0.25f);
  EXPECT_EQ(json["materials"][1]["alphaMode"], "BLEND");

  // Z up -> Y up: the trunk is 2 m tall along glTF +Y; the leaf at plantkit
  // y in [0.1, 0.15] lies at glTF z in [-0.15, -0.1].
  const auto& accessors = json["accessors"];
  const auto& trunk = json["meshes"][json["nodes"][0]["mesh"].get<int>()];
  const auto& pos =
      accessors[trunk["primitives"][0]["attributes"]["POSITION"].get<int>()];
  EXPECT_EQ(pos["count"], 35);
  EXPECT_NEAR(pos["max"][1].get<double>(), 2.0, 1e-6);
  EXPECT_NEAR(pos["min"][1].get<double>(), 0.0, 1e-6);
  EXPECT_NEAR(pos["max"][0].get<double>(), 0.2, 1e-6);
  const auto& leaf = json["meshes"][json["nodes"][1]["mesh"].get<int>()];
  const auto& leaf_pos =
      accessors[leaf["primitives"][0]["attributes"]["POSITION"].get<int>()];
  EXPECT_NEAR(leaf_pos["min"][2].get<double>(), -0.15, 1e-6);
  EXPECT_NEAR(leaf_pos["max"][2].get<double>(), -0.1, 1e-6);
  EXPECT_NEAR(leaf_pos["min"][1].get<double>(), 1.5, 1e-6);
  // The trunk normal -Y (plantkit) is +Z in glTF.
  const auto& nrm =
      accessors[trunk["primitives"][0]["attributes"]["NORMAL"].get<int>()];
  const auto& view = json["bufferViews"][nrm["bufferView"].get<int>()];
  float n[3];
  std::memcpy(n, bin.data() + view.value("byteOffset", size_t(0)), 12);
  EXPECT_NEAR(n[0], 0.0f, 1e-6f);
  EXPECT_NEAR(n[1], 0.0f, 1e-6f);
  EXPECT_NEAR(n[2], 1.0f, 1e-6f);
  // Small meshes use uint16 indices (5123); views are 4-byte aligned.
  EXPECT_EQ(
      accessors[trunk["primitives"][0]["indices"].get<int>()]["componentType"],
      5123);
  for (const auto& v : json["bufferViews"]) {
    EXPECT_EQ(v.value("byteOffset", size_t(0)) % 4, 0u);
    EXPECT_TRUE(v["target"] == 34962 || v["target"] == 34963);
  }
}

TEST(SceneIoGltf, GlbMergedHasOnePrimitivePerMaterial) {
  const std::string dir = TempDir("scene_io_glb_merged");
  const std::string path = dir + "/tree.glb";
  SceneWriteOptions options;
  options.gltf_layout = GltfNodeLayout::kMerged;
  ASSERT_TRUE(WriteScene(path, ThreeNodeScene(), options).ok());
  ExpectValid(path);
  nlohmann::json json;
  std::string bin;
  SplitGlb(ReadBytes(path), &json, &bin);
  ASSERT_EQ(json["nodes"].size(), 1u);
  ASSERT_EQ(json["meshes"].size(), 1u);
  ASSERT_EQ(json["meshes"][0]["primitives"].size(), 3u);  // default, bark, leaf
  int triangles = 0;
  for (const auto& p : json["meshes"][0]["primitives"]) {
    triangles +=
        json["accessors"][p["indices"].get<int>()]["count"].get<int>() / 3;
  }
  EXPECT_EQ(triangles, 48 + 8 + 4);
}

TEST(SceneIoGltf, LargeMeshUsesUint32Indices) {
  const std::string dir = TempDir("scene_io_glb_large");
  const std::string path = dir + "/large.glb";
  Scene scene;
  // 300 x 300 quads: 90,601 vertices > 65,535.
  scene.AddMeshNode(
      "big", GridMesh(300, 300, Eigen::Vector3f(0, 0, 0),
                      Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(0, 1, 0)));
  ASSERT_TRUE(WriteScene(path, scene).ok());
  ExpectValid(path);
  nlohmann::json json;
  std::string bin;
  SplitGlb(ReadBytes(path), &json, &bin);
  const auto& prim = json["meshes"][0]["primitives"][0];
  EXPECT_EQ(
      json["accessors"][prim["attributes"]["POSITION"].get<int>()]["count"],
      301 * 301);
  EXPECT_EQ(json["accessors"][prim["indices"].get<int>()]["componentType"],
            5125);
  EXPECT_EQ(json["accessors"][prim["indices"].get<int>()]["count"],
            2 * 300 * 300 * 3);
}

TEST(SceneIoGltf, GltfEmbedsBufferAndIsValid) {
  const std::string dir = TempDir("scene_io_gltf_embedded");
  const std::string path = dir + "/tree.gltf";
  SceneWriteOptions options;
  options.pretty_json = true;
  ASSERT_TRUE(WriteScene(path, ThreeNodeScene(), options).ok());
  ExpectValid(path);
  const nlohmann::json json = nlohmann::json::parse(ReadBytes(path));
  ASSERT_EQ(json["buffers"].size(), 1u);
  EXPECT_EQ(json["buffers"][0]["uri"].get<std::string>().rfind(
                "data:application/octet-stream;base64,", 0),
            0u);
  // One file: nothing else beside it.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1);
}

TEST(SceneIoGltf, EmptySceneIsRefusedAndLeavesNoFile) {
  const std::string dir = TempDir("scene_io_glb_empty");
  for (const char* ext : {".glb", ".gltf", ".obj", ".ply"}) {
    const std::string path = dir + "/empty" + ext;
    Scene scene;
    scene.nodes.emplace_back();  // a node without triangles
    const Status status = WriteScene(path, scene);
    EXPECT_EQ(status.code(), StatusCode::kInvalidInput) << ext;
    EXPECT_NE(status.message().find("no triangles"), std::string::npos)
        << status.message();
    EXPECT_FALSE(std::filesystem::exists(path)) << path;
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

TEST(SceneIoGltf, BadMeshNamesTheNode) {
  const std::string dir = TempDir("scene_io_glb_bad");
  Scene scene = ThreeNodeScene();
  scene.meshes[1].geometry.indices[4] = 1000;
  const Status status = WriteScene(dir + "/bad.glb", scene);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_NE(status.message().find("'leaf_3'"), std::string::npos)
      << status.message();
  EXPECT_FALSE(std::filesystem::exists(dir + "/bad.glb"));

  scene = ThreeNodeScene();
  scene.materials[0].base_color[0] = 1.5f;
  EXPECT_EQ(WriteScene(dir + "/bad.glb", scene).code(),
            StatusCode::kInvalidInput);
  EXPECT_EQ(WriteScene(dir + "/bad.stl", ThreeNodeScene()).code(),
            StatusCode::kInvalidInput);
  SceneWriteOptions options;
  options.generator = "";
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("generator"), std::string::npos);
  EXPECT_EQ(WriteScene(dir + "/bad.glb", ThreeNodeScene(), options).code(),
            StatusCode::kInvalidInput);
}

TEST(SceneIoGltf, EnumStrings) {
  GltfNodeLayout layout;
  ASSERT_TRUE(FromString("merged", &layout));
  EXPECT_EQ(layout, GltfNodeLayout::kMerged);
  EXPECT_STREQ(ToString(GltfNodeLayout::kNodePerSceneNode),
               "node_per_scene_node");
  EXPECT_FALSE(FromString("bogus", &layout));
  PlyEncoding encoding;
  ASSERT_TRUE(FromString("ascii", &encoding));
  EXPECT_EQ(encoding, PlyEncoding::kAscii);
}

}  // namespace
}  // namespace plantkit

namespace plantkit {
namespace {

void ExpectSameScene(const Scene& expected, const Scene& actual) {
  ASSERT_EQ(expected.nodes.size(), actual.nodes.size());
  for (size_t k = 0; k < expected.nodes.size(); ++k) {
    SCOPED_TRACE(expected.nodes[k].name);
    EXPECT_EQ(expected.nodes[k].name, actual.nodes[k].name);
    EXPECT_EQ(expected.MaterialOf(k), actual.MaterialOf(k));
    EXPECT_EQ(expected.nodes[k].string_metadata,
              actual.nodes[k].string_metadata);
    EXPECT_EQ(expected.nodes[k].number_metadata,
              actual.nodes[k].number_metadata);
    testing::ExpectSameMesh(expected.MeshOf(k), actual.MeshOf(k));
  }
  ASSERT_EQ(expected.materials.size(), actual.materials.size());
  for (size_t k = 0; k < expected.materials.size(); ++k) {
    EXPECT_EQ(expected.materials[k].name, actual.materials[k].name);
    EXPECT_TRUE(expected.materials[k].base_color.isApprox(
        actual.materials[k].base_color, 1e-6f));
    EXPECT_FLOAT_EQ(expected.materials[k].roughness,
                    actual.materials[k].roughness);
    EXPECT_FLOAT_EQ(expected.materials[k].metallic,
                    actual.materials[k].metallic);
  }
  EXPECT_EQ(expected.metadata, actual.metadata);
}

TEST(SceneIoGltf, GlbAndGltfRoundTrip) {
  const std::string dir = TempDir("scene_io_gltf_round_trip");
  const Scene scene = ThreeNodeScene();
  for (const char* name : {"/tree.glb", "/tree.gltf", "/TREE.GLB"}) {
    SCOPED_TRACE(name);
    const std::string path = dir + name;
    ASSERT_TRUE(WriteScene(path, scene).ok());
    ExpectValid(path);
    Scene back;
    const Status status = ReadScene(path, &back);
    ASSERT_TRUE(status.ok()) << status.ToString();
    ExpectSameScene(scene, back);
  }
}

// The node array is written as text by plantkit (not tinygltf): names and
// metadata with JSON's special characters, colliding keys, a hierarchy and
// transforms, read back by an independent JSON parser.
TEST(SceneIoGltf, NodeJsonEscapesAndResolvesKeys) {
  const std::string dir = TempDir("scene_io_gltf_node_json");
  Scene scene;
  const int mesh = scene.AddMesh(
      GridMesh(1, 1, {0, 0, 0}, {0.1f, 0, 0}, {0, 0.1f, 0}), -1, "quad");
  SceneNode axis;
  axis.name = "axis \"A\"\\1";
  axis.organ = OrganType::kBranch;
  axis.transform.translation = Eigen::Vector3d(1.0, 2.0, 3.0);
  const int parent = scene.AddNode(axis);
  SceneNode leaf;
  leaf.name = std::string("feuille\t\xc3\xa9\x01");
  leaf.parent = parent;
  leaf.mesh = mesh;
  leaf.organ = OrganType::kLeaf;
  leaf.string_metadata["organ"] = "stray";  // the typed tag wins
  leaf.string_metadata["rank"] = "three";   // the number wins
  leaf.number_metadata["rank"] = 3;
  leaf.string_metadata["note"] = "line\nbreak";
  leaf.number_metadata["inclination_deg"] = -12.125;
  leaf.transform.rotation =
      Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  leaf.transform.scale = Eigen::Vector3d(2.0, 3.0, 4.0);
  scene.AddNode(leaf);
  SceneNode custom;
  custom.name = "tendril_0";
  custom.parent = parent;
  custom.mesh = mesh;
  custom.organ = OrganType::kOther;
  custom.string_metadata["organ"] = "tendril";  // a user organ keeps its name
  scene.AddNode(custom);

  for (const char* name : {"/n.glb", "/n.gltf"}) {
    SCOPED_TRACE(name);
    const std::string path = dir + name;
    ASSERT_TRUE(WriteScene(path, scene).ok());
    ExpectValid(path);
    nlohmann::json json;
    if (std::string(name) == "/n.glb") {
      std::string bin;
      SplitGlb(ReadBytes(path), &json, &bin);
    } else {
      json = nlohmann::json::parse(ReadBytes(path));
    }
    ASSERT_EQ(json["nodes"].size(), 3u);
    EXPECT_EQ(json["scenes"][0]["nodes"], nlohmann::json::array({0}));
    const auto& a = json["nodes"][0];
    EXPECT_EQ(a["name"], "axis \"A\"\\1");
    EXPECT_EQ(a["children"], nlohmann::json::array({1, 2}));
    EXPECT_EQ(a["extras"]["organ"], "branch");
    EXPECT_FALSE(a.contains("mesh"));
    // plantkit (x, y, z) is glTF (x, z, -y).
    EXPECT_EQ(a["translation"], nlohmann::json::array({1.0, 3.0, -2.0}));
    EXPECT_FALSE(a.contains("rotation"));
    const auto& l = json["nodes"][1];
    EXPECT_EQ(l["name"], std::string("feuille\t\xc3\xa9\x01"));
    EXPECT_EQ(l["mesh"], 0);
    EXPECT_EQ(l["extras"]["organ"], "leaf");
    EXPECT_EQ(l["extras"]["rank"], 3);
    EXPECT_EQ(l["extras"]["note"], "line\nbreak");
    EXPECT_EQ(l["extras"]["inclination_deg"], -12.125);
    EXPECT_EQ(l["extras"].size(), 4u);
    EXPECT_EQ(l["scale"], nlohmann::json::array({2.0, 4.0, 3.0}));
    // A turn about plantkit +Z is a turn about glTF +Y.
    ASSERT_EQ(l["rotation"].size(), 4u);
    EXPECT_DOUBLE_EQ(l["rotation"][0].get<double>(), 0.0);
    EXPECT_DOUBLE_EQ(l["rotation"][1].get<double>(), std::sin(0.25));
    EXPECT_DOUBLE_EQ(l["rotation"][3].get<double>(), std::cos(0.25));
    EXPECT_FALSE(l.contains("translation"));
    EXPECT_EQ(json["nodes"][2]["extras"]["organ"], "tendril");
    Scene back;
    ASSERT_TRUE(ReadScene(path, &back).ok());
    ASSERT_EQ(back.nodes.size(), 3u);
    EXPECT_EQ(back.nodes[1].name, leaf.name);
    EXPECT_EQ(back.nodes[1].parent, 0);
    EXPECT_EQ(back.nodes[2].parent, 0);
  }
}

TEST(SceneIoGltf, MergedRoundTripGroupsByMaterial) {
  const std::string dir = TempDir("scene_io_gltf_merged_round_trip");
  const std::string path = dir + "/tree.glb";
  SceneWriteOptions options;
  options.gltf_layout = GltfNodeLayout::kMerged;
  const Scene scene = ThreeNodeScene();
  ASSERT_TRUE(WriteScene(path, scene, options).ok());
  ExpectValid(path);
  Scene back;
  ASSERT_TRUE(ReadScene(path, &back).ok());
  // Primitives in material order: default (flower), bark (trunk), leaf.
  ASSERT_EQ(back.nodes.size(), 3u);
  EXPECT_EQ(back.MaterialOf(0), -1);
  EXPECT_EQ(back.MaterialOf(1), 0);
  EXPECT_EQ(back.MaterialOf(2), 1);
  testing::ExpectSameMesh(scene.MeshOf(2), back.MeshOf(0));
  testing::ExpectSameMesh(scene.MeshOf(0), back.MeshOf(1));
  testing::ExpectSameMesh(scene.MeshOf(1), back.MeshOf(2));
  EXPECT_EQ(back.num_triangles(), scene.num_triangles());
}

TEST(SceneIoGltf, LargeMeshRoundTrip) {
  const std::string dir = TempDir("scene_io_gltf_large_round_trip");
  const std::string path = dir + "/large.glb";
  Scene scene;
  scene.AddMeshNode(
      "big", GridMesh(256, 300, Eigen::Vector3f(-1, -2, 0.5f),
                      Eigen::Vector3f(2, 0, 0), Eigen::Vector3f(0, 0, 3)));
  ASSERT_GT(scene.num_vertices(), 65535);
  ASSERT_TRUE(WriteScene(path, scene).ok());
  ExpectValid(path);
  Scene back;
  ASSERT_TRUE(ReadScene(path, &back).ok());
  ASSERT_EQ(back.nodes.size(), 1u);
  testing::ExpectSameMesh(scene.MeshOf(0), back.MeshOf(0));
}

TEST(SceneIoGltf, ReadErrorsNameTheFile) {
  const std::string dir = TempDir("scene_io_gltf_read_errors");
  Scene scene;
  Status status = ReadScene(dir + "/missing.glb", &scene);
  EXPECT_EQ(status.code(), StatusCode::kNotFound);
  EXPECT_NE(status.message().find("missing.glb"), std::string::npos);
  { std::ofstream(dir + "/junk.glb") << "this is not a GLB"; }
  status = ReadScene(dir + "/junk.glb", &scene);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_NE(status.message().find("junk.glb"), std::string::npos);
  EXPECT_EQ(status.message().find('\n'), std::string::npos);
}

}  // namespace
}  // namespace plantkit

namespace plantkit {
namespace {

// A .gltf with its buffer in a separate .bin (as other tools write them) and
// a node translation: the reader resolves the .bin beside the file and
// applies the transform in the glTF frame.
TEST(SceneIoGltf, ReadsExternalBinAndNodeTransforms) {
  const std::string dir = TempDir("scene_io_gltf_external_bin");
  const Scene scene = ThreeNodeScene();
  ASSERT_TRUE(WriteScene(dir + "/tree.glb", scene).ok());
  nlohmann::json json;
  std::string bin;
  SplitGlb(ReadBytes(dir + "/tree.glb"), &json, &bin);
  json["buffers"][0]["uri"] = "tree data.bin";
  json["nodes"][1]["translation"] = {1.0, 2.0, 3.0};
  {
    std::ofstream(dir + "/tree data.bin", std::ios::binary) << bin;
    std::ofstream(dir + "/tree.gltf") << json.dump();
  }
  ExpectValid(dir + "/tree.gltf");
  Scene back;
  const Status status = ReadScene(dir + "/tree.gltf", &back);
  ASSERT_TRUE(status.ok()) << status.ToString();
  ASSERT_EQ(back.nodes.size(), 3u);
  testing::ExpectSameMesh(scene.MeshOf(0), back.MeshOf(0));
  // glTF translation (1, 2, 3) is plantkit (1, -3, 2): kept on the node, the
  // mesh stays in the node's frame.
  EXPECT_LE(
      (back.nodes[1].transform.translation - Eigen::Vector3d(1, -3, 2)).norm(),
      1e-12);
  testing::ExpectSameMesh(scene.MeshOf(1), back.MeshOf(1));
  const TriangleMesh leaf = back.WorldMesh(1, back.WorldTransforms());
  ASSERT_EQ(leaf.num_vertices(), scene.MeshOf(1).num_vertices());
  for (int i = 0; i < leaf.num_vertices(); ++i) {
    EXPECT_LE((leaf.positions[i] - scene.MeshOf(1).positions[i] -
               Eigen::Vector3f(1, -3, 2))
                  .norm(),
              1e-5f);
  }
}

}  // namespace
}  // namespace plantkit

namespace plantkit {
namespace {

// Appends the bytes of `value` to a little-endian buffer.
template <typename T>
void Put(std::string* bin, T value) {
  bin->append(reinterpret_cast<const char*>(&value), sizeof(T));
}

// One triangle as other tools lay it out, not as plantkit writes it: POSITION
// and NORMAL interleaved in one view (byteStride 24), TEXCOORD_0 as
// normalized unsigned shorts, indices as unsigned bytes. Written by hand, so
// the expected values are the file's, converted to Z up.
struct HandMadeGltf {
  nlohmann::json json;
  std::string bin;
};

HandMadeGltf InterleavedTriangle() {
  HandMadeGltf g;
  const float positions[3][3] = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}};
  const float normals[3][3] = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  for (int v = 0; v < 3; ++v) {
    for (float x : positions[v]) Put(&g.bin, x);
    for (float x : normals[v]) Put(&g.bin, x);
  }
  const std::uint16_t uvs[3][2] = {{0, 0}, {65535, 0}, {0, 32768}};
  for (const auto& uv : uvs) {
    Put(&g.bin, uv[0]);
    Put(&g.bin, uv[1]);
  }
  for (std::uint8_t i : {0, 1, 2, 0}) Put(&g.bin, i);  // 3 + 1 padding
  g.json = {
      {"asset", {{"version", "2.0"}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"name", "leaf"}, {"mesh", 0}}}},
      {"meshes",
       {{{"primitives",
          {{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}, {"TEXCOORD_0", 2}}},
            {"indices", 3}}}}}}},
      {"buffers", {{{"byteLength", g.bin.size()}}}},
      {"bufferViews",
       {{{"buffer", 0},
         {"byteOffset", 0},
         {"byteLength", 72},
         {"byteStride", 24}},
        {{"buffer", 0}, {"byteOffset", 72}, {"byteLength", 12}},
        {{"buffer", 0}, {"byteOffset", 84}, {"byteLength", 3}}}},
      {"accessors",
       {{{"bufferView", 0},
         {"byteOffset", 0},
         {"componentType", 5126},
         {"count", 3},
         {"type", "VEC3"},
         {"min", {0, 0, 0}},
         {"max", {1, 2, 0}}},
        {{"bufferView", 0},
         {"byteOffset", 12},
         {"componentType", 5126},
         {"count", 3},
         {"type", "VEC3"}},
        {{"bufferView", 1},
         {"componentType", 5123},
         {"normalized", true},
         {"count", 3},
         {"type", "VEC2"}},
        {{"bufferView", 2},
         {"componentType", 5121},
         {"count", 3},
         {"type", "SCALAR"}}}}};
  return g;
}

// A .gltf file with the buffer beside it.
std::string WriteHandMade(const std::string& dir, const HandMadeGltf& g) {
  {
    std::ofstream(dir + "/tri.bin", std::ios::binary) << g.bin;
    nlohmann::json json = g.json;
    json["buffers"][0]["uri"] = "tri.bin";
    std::ofstream(dir + "/tri.gltf") << json.dump();
  }
  return dir + "/tri.gltf";
}

TEST(SceneIoGltf, ReadsInterleavedNormalizedAndByteIndexAccessors) {
  const std::string dir = TempDir("scene_io_gltf_interleaved");
  const std::string path = WriteHandMade(dir, InterleavedTriangle());
  ExpectValid(path);
  Scene scene;
  const Status status = ReadScene(path, &scene);
  ASSERT_TRUE(status.ok()) << status.ToString();
  const TriangleMesh& mesh = scene.MeshOf(0);
  ASSERT_EQ(mesh.num_vertices(), 3);
  // glTF (x, y, z) is plantkit (x, -z, y).
  EXPECT_EQ(mesh.positions[1], Eigen::Vector3f(1, 0, 0));
  EXPECT_EQ(mesh.positions[2], Eigen::Vector3f(0, 0, 2));
  for (const Eigen::Vector3f& n : mesh.normals) {
    EXPECT_LE((n - Eigen::Vector3f(0, -1, 0)).norm(), 1e-6f);
  }
  // uv (u, v) is read as (u, 1 - v); 32768 / 65535 normalized.
  ASSERT_EQ(mesh.uvs.size(), 3u);
  EXPECT_FLOAT_EQ(mesh.uvs[1].x(), 1.0f);
  EXPECT_FLOAT_EQ(mesh.uvs[2].y(), 1.0f - 32768.0f / 65535.0f);
  EXPECT_EQ(mesh.indices, (std::vector<std::uint32_t>{0, 1, 2}));
}

TEST(SceneIoGltf, BadVertexOrIndexIsNamed) {
  const std::string dir = TempDir("scene_io_gltf_bad_vertex");
  {
    HandMadeGltf g = InterleavedTriangle();
    const float nan = std::numeric_limits<float>::quiet_NaN();
    std::memcpy(&g.bin[24 * 2 + 4], &nan, 4);  // vertex 2, y
    Scene scene;
    const Status status = ReadScene(WriteHandMade(dir, g), &scene);
    EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
    EXPECT_NE(status.message().find("vertex 2: position"), std::string::npos)
        << status.message();
    EXPECT_NE(status.message().find("not finite"), std::string::npos);
  }
  {
    HandMadeGltf g = InterleavedTriangle();
    const float inf = std::numeric_limits<float>::infinity();
    std::memcpy(&g.bin[24 * 1 + 12], &inf, 4);  // normal of vertex 1
    Scene scene;
    const Status status = ReadScene(WriteHandMade(dir, g), &scene);
    // A normal that cannot be normalized reads as +Z (as the writers write
    // it), not as a refusal.
    ASSERT_TRUE(status.ok()) << status.ToString();
    EXPECT_EQ(scene.MeshOf(0).normals[1], Eigen::Vector3f::UnitZ());
  }
  {
    HandMadeGltf g = InterleavedTriangle();
    g.bin[84 + 1] = 7;  // index 7 of 3 vertices
    Scene scene;
    const Status status = ReadScene(WriteHandMade(dir, g), &scene);
    EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
    EXPECT_NE(status.message().find("index 7 out of range (3 vertices)"),
              std::string::npos)
        << status.message();
  }
}

}  // namespace
}  // namespace plantkit
