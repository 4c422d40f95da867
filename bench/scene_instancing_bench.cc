// Instanced GLB write of 10^5 organs: one 40-triangle leaf blade shared by
// 10^5 leaf nodes under 10^3 axis nodes, against the same leaves written as
// 10^5 separate meshes (what a scene without instancing stores).
//
//   build/bench/scene_instancing_bench --benchmark_counters_tabular=true
//
// Arguments: mode 0 = one glTF node per organ, shared mesh; 1 = the same with
// EXT_mesh_gpu_instancing; 2 = baseline, every leaf its own copy of the mesh.
// Counters: file_MB, organs_per_s.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <random>
#include <string>

#include "plantkit/data_formats/scene_io.h"

namespace plantkit {
namespace {

constexpr int kAxes = 1000;
constexpr int kLeavesPerAxis = 100;

TriangleMesh Blade() {
  TriangleMesh mesh;
  constexpr int nu = 10, nv = 2;
  for (int j = 0; j <= nv; ++j) {
    for (int i = 0; i <= nu; ++i) {
      const float u = static_cast<float>(i) / nu;
      const float v = static_cast<float>(j) / nv - 0.5f;
      mesh.positions.emplace_back(0.06f * u, 0.03f * v * (1.0f - u), 0.0f);
      mesh.normals.emplace_back(0.0f, 0.0f, 1.0f);
      mesh.uvs.emplace_back(u, v + 0.5f);
    }
  }
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      const std::uint32_t a = j * (nu + 1) + i, b = a + 1, c = a + nu + 1,
                          d = c + 1;
      mesh.indices.insert(mesh.indices.end(), {a, b, d, a, d, c});
    }
  }
  return mesh;
}

Scene LeafScene(bool copies) {
  Scene scene;
  const int material =
      scene.FindOrAddMaterial("leaf", Eigen::Vector4f(0.2f, 0.6f, 0.1f, 1.0f));
  const int blade = scene.AddMesh(Blade(), material, "leaf_blade");
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int a = 0; a < kAxes; ++a) {
    SceneNode axis;
    axis.name = "axis_" + std::to_string(a);
    const int ai = scene.AddNode(axis);
    for (int k = 0; k < kLeavesPerAxis; ++k) {
      SceneNode leaf;
      leaf.name = "leaf_" + std::to_string(a) + "_" + std::to_string(k);
      leaf.parent = ai;
      leaf.organ = OrganType::kLeaf;
      leaf.number_metadata["rank"] = kLeavesPerAxis - k;
      leaf.transform.translation = Eigen::Vector3d(u(rng), u(rng), 1 + u(rng));
      leaf.transform.rotation =
          Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
      leaf.mesh = copies ? scene.AddMesh(Blade(), material, leaf.name) : blade;
      scene.AddNode(leaf);
    }
  }
  return scene;
}

void BM_WriteOrgansGlb(benchmark::State& state) {
  const int mode = static_cast<int>(state.range(0));
  const Scene scene = LeafScene(mode == 2);
  SceneWriteOptions options;
  options.gpu_instancing = mode == 1;
  const std::string path =
      (std::filesystem::temp_directory_path() /
       ("plantkit_instancing_bench_" + std::to_string(mode) + ".glb"))
          .string();
  for (auto _ : state) {
    const Status status = WriteScene(path, scene, options);
    if (!status.ok()) {
      state.SkipWithError(status.ToString().c_str());
      return;
    }
  }
  state.counters["file_MB"] =
      static_cast<double>(std::filesystem::file_size(path)) / 1e6;
  state.counters["organs_per_s"] = benchmark::Counter(
      kAxes * kLeavesPerAxis, benchmark::Counter::kIsIterationInvariantRate);
  std::filesystem::remove(path);
}
BENCHMARK(BM_WriteOrgansGlb)
    ->ArgName("mode")
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace plantkit

BENCHMARK_MAIN();
