// Build time of an inflorescence against its flower count (10^2, 10^3, 10^4
// flowers) with the built-in flower models; the counters report the stored
// and drawn triangles and the GLB size, to show growth.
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

void BM_BuildInflorescence(benchmark::State& state) {
  const InflorescencePattern p = Pattern(static_cast<int>(state.range(0)));
  const std::vector<FlowerModel> models = DefaultFlowerModels();
  long long triangles = 0;
  plantkit::Scene last;
  for (auto _ : state) {
    plantkit::Scene scene;
    InflorescenceSummary summary;
    if (!BuildInflorescence(p, models, InflorescenceOptions(), &scene, &summary)
             .ok())
      std::abort();
    triangles = summary.triangles;
    benchmark::DoNotOptimize(scene.nodes.data());
    state.PauseTiming();
    last = std::move(scene);
    state.ResumeTiming();
  }
  const std::string path =
      "/tmp/plantkit_inflorescence_bench_" + std::to_string(getpid()) + ".glb";
  if (!plantkit::WriteScene(path, last).ok()) std::abort();
  state.counters["flowers"] = static_cast<double>(state.range(0));
  state.counters["triangles"] = static_cast<double>(triangles);
  state.counters["glb_MB"] = std::filesystem::file_size(path) / 1e6;
  std::remove(path.c_str());
}
BENCHMARK(BM_BuildInflorescence)
    ->Arg(100)
    ->Arg(1000)
    ->Arg(10000)
    ->ArgName("flowers")
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
