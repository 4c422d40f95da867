// Time to write (and read back) a scene of about 1 M triangles as GLB, glTF,
// OBJ and PLY.
//
//   build/bench/scene_io_bench --benchmark_counters_tabular=true
//
// The scene is 100 nodes of 50 x 100 quads (1,000,000 triangles, 515,100
// vertices with normals and UVs), 4 materials, metadata on every node. Files
// go to the system temp directory (page cache: this measures the writers, not
// the disk). Counters: MB_per_s (file bytes / wall time), triangles_per_s,
// file_MB.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <string>

#include "plantkit/data_formats/scene_io.h"

namespace plantkit {
namespace {

constexpr int kNodes = 100;
constexpr int kQuadsU = 50;
constexpr int kQuadsV = 100;

// One curved sheet per node (a leaf-like surface), so positions and normals
// are not all equal.
TriangleMesh Sheet(int k) {
  TriangleMesh mesh;
  const float x0 = 0.1f * (k % 10);
  const float y0 = 0.1f * (k / 10);
  for (int j = 0; j <= kQuadsV; ++j) {
    for (int i = 0; i <= kQuadsU; ++i) {
      const float u = static_cast<float>(i) / kQuadsU;
      const float v = static_cast<float>(j) / kQuadsV;
      const float a = 3.0f * u;
      mesh.positions.emplace_back(x0 + 0.05f * std::cos(a),
                                  y0 + 0.05f * std::sin(a), 0.5f * v);
      mesh.normals.emplace_back(std::cos(a), std::sin(a), 0.0f);
      mesh.uvs.emplace_back(u, v);
    }
  }
  for (int j = 0; j < kQuadsV; ++j) {
    for (int i = 0; i < kQuadsU; ++i) {
      const std::uint32_t a = j * (kQuadsU + 1) + i;
      const std::uint32_t b = a + 1;
      const std::uint32_t c = a + kQuadsU + 1;
      const std::uint32_t d = c + 1;
      mesh.indices.insert(mesh.indices.end(), {a, b, d, a, d, c});
    }
  }
  return mesh;
}

const Scene& BenchScene() {
  static const Scene scene = [] {
    Scene s;
    for (int m = 0; m < 4; ++m) {
      s.FindOrAddMaterial("material_" + std::to_string(m),
                          Eigen::Vector4f(0.2f * m, 0.5f, 0.3f, 1.0f));
    }
    for (int k = 0; k < kNodes; ++k) {
      SceneNode node;
      node.name = "leaf_" + std::to_string(k);
      node.mesh = s.AddMesh(Sheet(k), k % 4, node.name);
      node.organ = OrganType::kLeaf;
      node.number_metadata["rank"] = k;
      s.nodes.push_back(std::move(node));
    }
    return s;
  }();
  return scene;
}

std::string BenchPath(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "plantkit_scene_io_bench";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

void WriteBench(benchmark::State& state,
                const std::string& name,
                SceneWriteOptions options) {
  const Scene& scene = BenchScene();
  const std::string path = BenchPath(name);
  for (auto _ : state) {
    const Status status = WriteScene(path, scene, options);
    if (!status.ok()) {
      state.SkipWithError(status.ToString().c_str());
      return;
    }
  }
  const double bytes = static_cast<double>(std::filesystem::file_size(path));
  state.counters["file_MB"] = bytes / 1e6;
  state.counters["MB_per_s"] = benchmark::Counter(
      bytes / 1e6, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["triangles_per_s"] = benchmark::Counter(
      scene.num_triangles(), benchmark::Counter::kIsIterationInvariantRate);
}

void ReadBench(benchmark::State& state, const std::string& name) {
  const std::string path = BenchPath(name);
  if (!std::filesystem::exists(path)) {
    if (!WriteScene(path, BenchScene()).ok()) {
      state.SkipWithError("cannot write the input");
      return;
    }
  }
  Scene scene;
  for (auto _ : state) {
    const Status status = ReadScene(path, &scene);
    if (!status.ok()) {
      state.SkipWithError(status.ToString().c_str());
      return;
    }
  }
  const double bytes = static_cast<double>(std::filesystem::file_size(path));
  state.counters["file_MB"] = bytes / 1e6;
  state.counters["MB_per_s"] = benchmark::Counter(
      bytes / 1e6, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["triangles_per_s"] = benchmark::Counter(
      scene.num_triangles(), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_WriteGlb(benchmark::State& state) {
  WriteBench(state, "scene.glb", SceneWriteOptions());
}
void BM_WriteGlbMerged(benchmark::State& state) {
  SceneWriteOptions options;
  options.gltf_layout = GltfNodeLayout::kMerged;
  WriteBench(state, "scene_merged.glb", options);
}
void BM_WriteGltfEmbedded(benchmark::State& state) {
  WriteBench(state, "scene.gltf", SceneWriteOptions());
}
void BM_WriteObj(benchmark::State& state) {
  WriteBench(state, "scene.obj", SceneWriteOptions());
}
void BM_WritePlyBinary(benchmark::State& state) {
  WriteBench(state, "scene.ply", SceneWriteOptions());
}
void BM_WritePlyAscii(benchmark::State& state) {
  SceneWriteOptions options;
  options.ply_encoding = PlyEncoding::kAscii;
  WriteBench(state, "scene_ascii.ply", options);
}
void BM_ReadGlb(benchmark::State& state) { ReadBench(state, "scene.glb"); }
void BM_ReadObj(benchmark::State& state) { ReadBench(state, "scene.obj"); }
void BM_ReadPlyBinary(benchmark::State& state) {
  ReadBench(state, "scene.ply");
}

BENCHMARK(BM_WriteGlb)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WriteGlbMerged)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WriteGltfEmbedded)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WriteObj)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WritePlyBinary)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WritePlyAscii)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ReadGlb)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ReadObj)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ReadPlyBinary)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace plantkit

BENCHMARK_MAIN();
