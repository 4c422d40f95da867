// Time to build and mesh a flower against organ count and mesh resolution
// (issue: a 100-organ flower in under 10 ms on one core). Organ counts come
// from an indefinite stamen whorl whose organ radius is chosen for the count.
#include <benchmark/benchmark.h>

#include <cmath>

#include "plantkit/modeling/flower/flower_description.h"
#include "plantkit/modeling/flower/flower_model.h"

namespace {

using plantkit::flower::FlowerDescription;
using plantkit::flower::FlowerOptions;

// K5 C5 A(n - 11) G1 (K3 C3 A(n - 7) G1 for small n) on the default dome.
FlowerDescription FlowerWithOrgans(int organs) {
  FlowerDescription d;
  const int fixed = organs > 20 ? 11 : 7;  // K5 C5 G1 or K3 C3 G1
  const std::string formula =
      organs > 20 ? "* K5 C5 A" + std::to_string(organs - fixed) + " G1"
                  : "* K3 C3 A" + std::to_string(organs - fixed) + " G1";
  if (!plantkit::flower::FlowerDescriptionFromFormula(formula, &d).ok())
    std::abort();
  // Stamens as an indefinite whorl filled by area, capped at the count.
  plantkit::flower::Whorl& stamens = d.diagram.whorls[2];
  stamens.layout = plantkit::flower::WhorlLayout::kIndefinite;
  stamens.min_count = organs - fixed;
  stamens.count = organs - fixed;
  stamens.organ_radius = 0.01;
  return d;
}

void BM_BuildFlower(benchmark::State& state) {
  const FlowerDescription d =
      FlowerWithOrgans(static_cast<int>(state.range(0)));
  FlowerOptions options;
  const int resolution =
      static_cast<int>(state.range(1));  // 1 coarse, 2 default, 4 fine
  options.resolution.lamina_across = 3 + 2 * resolution;
  options.resolution.lamina_along = 6 * resolution;
  options.resolution.stamen_sides = 3 + 2 * resolution;
  options.resolution.stamen_segments = 3 * resolution;
  options.receptacle_segments = 12 * resolution;
  long long triangles = 0;
  int organs = 0;
  for (auto _ : state) {
    plantkit::Scene scene;
    plantkit::flower::FlowerSummary summary;
    if (!plantkit::flower::BuildFlower(d, options, &scene, &summary).ok())
      std::abort();
    triangles = summary.triangles;
    organs = summary.organs;
    benchmark::DoNotOptimize(scene.nodes.data());
  }
  state.counters["organs"] = organs;
  state.counters["triangles"] = static_cast<double>(triangles);
}
BENCHMARK(BM_BuildFlower)
    ->ArgsProduct({{10, 100, 1000}, {1, 2, 4}})
    ->ArgNames({"organs", "resolution"})
    ->Unit(benchmark::kMillisecond);

void BM_BuildFlowerMesh(benchmark::State& state) {
  const FlowerDescription d =
      FlowerWithOrgans(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    plantkit::TriangleMesh mesh;
    if (!plantkit::flower::BuildFlowerMesh(d, FlowerOptions(), &mesh).ok())
      std::abort();
    benchmark::DoNotOptimize(mesh.positions.data());
  }
}
BENCHMARK(BM_BuildFlowerMesh)
    ->Arg(100)
    ->ArgName("organs")
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
