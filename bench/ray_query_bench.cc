// Embree and CGAL's AABB tree side by side behind RayQuery: hierarchy build
// time and segment-occlusion rays per second on leaf-like triangle soups
// (2 triangles per "leaf" of 5 cm in a 2 m crown), the query the canopy's
// visibility pass makes (leaf centre -> hemisphere point, own leaf ignored).
//
//   build/bench/ray_query_bench --benchmark_counters_tabular=true
//
// Arguments: engine (0 Embree, 1 CGAL), leaves.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <random>

#include "plantkit/geometry/ray_query.h"

namespace plantkit {
namespace {

struct Crown {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<std::uint32_t> indices;
  std::vector<int> groups;
  std::vector<Eigen::Vector3d> centres;
};

Crown MakeCrown(int leaves) {
  Crown c;
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int k = 0; k < leaves; ++k) {
    Eigen::Vector3f centre;
    do {
      centre = Eigen::Vector3f(u(rng), u(rng), u(rng));
    } while (centre.norm() > 1.0f);
    centre.z() += 2.0f;
    const Eigen::Vector3f a =
        Eigen::Vector3f(u(rng), u(rng), u(rng)).normalized();
    const Eigen::Vector3f b = a.unitOrthogonal();
    const Eigen::Vector3f e1 = 0.025f * a, e2 = 0.0125f * b;
    const std::uint32_t base = static_cast<std::uint32_t>(c.vertices.size());
    c.vertices.insert(c.vertices.end(), {centre - e1 - e2, centre + e1 - e2,
                                         centre + e1 + e2, centre - e1 + e2});
    c.indices.insert(c.indices.end(),
                     {base, base + 1, base + 2, base, base + 2, base + 3});
    c.groups.insert(c.groups.end(), {k, k});
    c.centres.push_back(centre.cast<double>());
  }
  return c;
}

RayQuery::Options EngineOptions(int engine) {
  RayQuery::Options options;
  options.engine = engine == 0 ? RayEngine::kEmbree : RayEngine::kCgalAabb;
  return options;
}

void BM_Build(benchmark::State& state) {
  const Crown crown = MakeCrown(static_cast<int>(state.range(1)));
  const RayQuery::Options options = EngineOptions(state.range(0));
  for (auto _ : state) {
    RayQuery query(crown.vertices, crown.indices, crown.groups, options);
    benchmark::DoNotOptimize(query.num_triangles());
  }
  state.counters["triangles"] = static_cast<double>(crown.groups.size());
}

void BM_SegmentOcclusion(benchmark::State& state) {
  const int leaves = static_cast<int>(state.range(1));
  const Crown crown = MakeCrown(leaves);
  const RayQuery query(crown.vertices, crown.indices, crown.groups,
                       EngineOptions(state.range(0)));
  // Sky points on a hemisphere of radius 20 m around the crown.
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  constexpr int kRays = 20000;
  std::vector<Eigen::Vector3d> from(kRays), to(kRays);
  std::vector<int> ignore(kRays);
  for (int i = 0; i < kRays; ++i) {
    const int leaf = i % leaves;
    Eigen::Vector3d d(n(rng), n(rng), std::abs(n(rng)));
    from[i] = crown.centres[leaf];
    to[i] = Eigen::Vector3d(0, 0, 2) + 20.0 * d.normalized();
    ignore[i] = leaf;
  }
  std::vector<std::uint8_t> occluded;
  for (auto _ : state) {
    query.SegmentsOccluded(from, to, ignore, &occluded);
    benchmark::DoNotOptimize(occluded.data());
  }
  int blocked = 0;
  for (std::uint8_t o : occluded) blocked += o;
  state.counters["occluded_fraction"] = static_cast<double>(blocked) / kRays;
  state.counters["rays_per_s"] =
      benchmark::Counter(kRays, benchmark::Counter::kIsIterationInvariantRate);
}

BENCHMARK(BM_Build)
    ->ArgNames({"engine", "leaves"})
    ->ArgsProduct({{0, 1}, {1000, 10000, 100000}})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SegmentOcclusion)
    ->ArgNames({"engine", "leaves"})
    ->ArgsProduct({{0, 1}, {1000, 10000, 100000}})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace plantkit

BENCHMARK_MAIN();
