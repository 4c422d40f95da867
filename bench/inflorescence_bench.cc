// Build time of an inflorescence against its flower count (10^2, 10^3, 10^4
// flowers) with the built-in flower models, and what the GLB costs: flowers
// are instanced (each flower template stored once, placed by node
// transforms). Counters: drawn (expanded) and stored (instanced) triangles,
// the GLB size instanced, with EXT_mesh_gpu_instancing, and the baseline
// "expanded" GLB where every flower node has its own copy of its mesh (what
// the model wrote before instancing). Run with
// --benchmark_counters_tabular=true for one table.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "plantkit/data_formats/scene_io.h"
#include "plantkit/modeling/inflorescence/inflorescence_model.h"

namespace {

using namespace plantkit::inflorescence;

// A compound raceme of n flowers: n / 20 laterals of 20 flowers.
InflorescencePattern Pattern(int flowers) {
  InflorescencePattern p;
  InflorescencePreset("compound-raceme", &p);
  p.levels[0].laterals = flowers / 20;
  p.levels[0].axis_length = 0.02 * (flowers / 20);
  p.levels[1].laterals = 20;
  return p;
}

// Every node its own copy of the mesh it draws (no sharing).
plantkit::Scene Expanded(const plantkit::Scene& scene) {
  plantkit::Scene out;
  out.materials = scene.materials;
  out.metadata = scene.metadata;
  out.nodes = scene.nodes;
  for (plantkit::SceneNode& n : out.nodes) {
    if (n.mesh < 0) continue;
    const plantkit::SceneMesh& m = scene.meshes[n.mesh];
    n.mesh = out.AddMesh(m.geometry, m.material, m.name);
  }
  return out;
}

double GlbMegabytes(const plantkit::Scene& scene, bool gpu_instancing) {
  const std::string path =
      "/tmp/plantkit_inflorescence_bench_" + std::to_string(getpid()) + ".glb";
  plantkit::SceneWriteOptions options;
  options.gpu_instancing = gpu_instancing;
  if (!plantkit::WriteScene(path, scene, options).ok()) std::abort();
  const double mb = std::filesystem::file_size(path) / 1e6;
  std::remove(path.c_str());
  return mb;
}

void BM_BuildInflorescence(benchmark::State& state) {
  const InflorescencePattern p = Pattern(static_cast<int>(state.range(0)));
  const std::vector<FlowerModel> models = DefaultFlowerModels();
  InflorescenceSummary summary;
  plantkit::Scene last;
  for (auto _ : state) {
    plantkit::Scene scene;
    if (!BuildInflorescence(p, models, InflorescenceOptions(), &scene, &summary)
             .ok())
      std::abort();
    benchmark::DoNotOptimize(scene.nodes.data());
    state.PauseTiming();
    last = std::move(scene);
    state.ResumeTiming();
  }
  state.counters["flowers"] = static_cast<double>(summary.flowers);
  state.counters["templates"] = static_cast<double>(summary.templates);
  state.counters["tri_drawn"] = static_cast<double>(summary.triangles);
  state.counters["tri_stored"] = static_cast<double>(summary.stored_triangles);
  state.counters["glb_MB"] = GlbMegabytes(last, false);
  state.counters["glb_gpu_MB"] = GlbMegabytes(last, true);
  state.counters["glb_expanded_MB"] = GlbMegabytes(Expanded(last), false);
}
BENCHMARK(BM_BuildInflorescence)
    ->Arg(100)
    ->Arg(1000)
    ->Arg(10000)
    ->ArgName("flowers")
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
