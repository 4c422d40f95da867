// Maximum-visibility leaf orientation and light figures on a synthetic apple
// shoot system: time against the leaf count (10^2 .. 10^5) and the
// hemisphere subdivision, and segment / ray throughput of Embree and CGAL's
// AABB tree side by side (both behind RayQuery).
//
//   build/bench/leaf_visibility_bench --benchmark_counters_tabular=true
//
// CPU times are the process's (Embree builds its hierarchy on worker
// threads: their time counts too), the one-core cost on a shared machine.
//
// The plant: a 1.6 m trunk, scaffold branches every 15 cm turning around it
// (137.5 deg) and rising 30 deg, shoots every 10 cm on them alternately left
// and right, rising 15 deg, with a leaf every 2.5 cm (divergence 144 deg, a
// 2/5 phyllotaxis) on a 4 cm petiole: a 7 x 3.5 cm elliptic blade of 10
// triangles, inclined 30 deg. Every shoot is at 45 deg or less, so every leaf
// is optimized. Seeded: the same plant for a given leaf count.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "plantkit/modeling/canopy/leaf_visibility.h"
#include "plantkit/modeling/canopy/light_figures.h"

namespace plantkit {
namespace {

constexpr double kPi = 3.14159265358979323846;

TriangleMesh EllipticBlade(double length, double width, int segments) {
  TriangleMesh m;
  // Fan from the blade centre around an elliptic outline, in local XY, the
  // base (petiole end) at the origin.
  m.positions.push_back(Eigen::Vector3f(0.5 * length, 0, 0));
  for (int k = 0; k <= segments; ++k) {
    const double t = kPi * k / segments;  // 0 .. pi along the outline
    const double x = 0.5 * length * (1 - std::cos(t));
    const double y = 0.5 * width * std::sin(t);
    m.positions.push_back(Eigen::Vector3f(x, y, 0));
  }
  for (int k = segments; k >= 0; --k) {
    const double t = kPi * k / segments;
    if (k == 0 || k == segments) continue;
    const double x = 0.5 * length * (1 - std::cos(t));
    const double y = -0.5 * width * std::sin(t);
    m.positions.push_back(Eigen::Vector3f(x, y, 0));
  }
  const std::uint32_t n = static_cast<std::uint32_t>(m.positions.size());
  for (std::uint32_t k = 1; k + 1 < n; ++k) {
    m.indices.insert(m.indices.end(), {0, k, k + 1});
  }
  m.indices.insert(m.indices.end(), {0, n - 1, 1});
  return m;
}

struct ShootSystem {
  TriangleMesh blade;
  std::vector<Eigen::Vector3d> skeleton;
  std::vector<VisibilityLeaf> leaves;
};

ShootSystem MakeApple(int num_leaves) {
  ShootSystem s;
  s.blade = EllipticBlade(0.07, 0.035, 5);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> jitter(-0.1, 0.1);
  const double kLeafStep = 0.025, kShootStep = 0.10, kScaffoldStep = 0.15;
  const int leaves_per_shoot = 12;
  const int shoots = (num_leaves + leaves_per_shoot - 1) / leaves_per_shoot;
  // Scaffold length grows with the plant so density stays about constant.
  const int shoots_per_scaffold = std::max(
      2,
      static_cast<int>(std::round(std::cbrt(static_cast<double>(shoots)) * 2)));
  const int scaffolds =
      (shoots + shoots_per_scaffold - 1) / shoots_per_scaffold;
  s.skeleton.push_back({0, 0, 0});
  int placed = 0;
  for (int b = 0; b < scaffolds && placed < num_leaves; ++b) {
    const double azimuth = b * 137.5 * kPi / 180;
    const double height = 0.6 + kScaffoldStep * (b % 7) + 0.02 * (b / 7);
    const Eigen::Vector3d base(0, 0, height);
    s.skeleton.push_back(base);
    const Eigen::Vector3d dir = Eigen::Vector3d(
        std::cos(azimuth) * std::cos(kPi / 6),
        std::sin(azimuth) * std::cos(kPi / 6), std::sin(kPi / 6));
    for (int k = 0; k < shoots_per_scaffold && placed < num_leaves; ++k) {
      const Eigen::Vector3d shoot_base = base + (k + 1) * kShootStep * dir;
      s.skeleton.push_back(shoot_base);
      const double side = (k % 2 == 0) ? 1.0 : -1.0;
      const double shoot_azimuth = azimuth + side * kPi / 3 + jitter(rng);
      const Eigen::Vector3d axis(std::cos(shoot_azimuth) * std::cos(kPi / 12),
                                 std::sin(shoot_azimuth) * std::cos(kPi / 12),
                                 std::sin(kPi / 12));
      const Eigen::Vector3d side_axis =
          axis.cross(Eigen::Vector3d::UnitZ()).normalized();
      for (int l = 0; l < leaves_per_shoot && placed < num_leaves; ++l) {
        const Eigen::Vector3d node = shoot_base + (l + 1) * kLeafStep * axis;
        if (l + 1 == leaves_per_shoot) s.skeleton.push_back(node);
        // Petiole 4 cm out of the axis at the phyllotaxis angle, rising.
        const double phi = l * 144.0 * kPi / 180 + jitter(rng);
        const Eigen::Vector3d out =
            std::cos(phi) * side_axis +
            std::sin(phi) * axis.cross(side_axis).normalized();
        const Eigen::Vector3d petiole_dir =
            (out + 0.5 * Eigen::Vector3d::UnitZ()).normalized();
        VisibilityLeaf leaf;
        leaf.shape = &s.blade;
        leaf.insertion = node + 0.04 * petiole_dir;
        // Blade along the petiole's horizontal direction, inclined 30 deg.
        Eigen::Vector3d along(petiole_dir.x(), petiole_dir.y(), 0);
        if (along.norm() < 1e-6) along = axis;
        along.normalize();
        const double yaw = std::atan2(along.y(), along.x());
        leaf.orientation =
            Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
            Eigen::AngleAxisd(30.0 * kPi / 180, Eigen::Vector3d::UnitY());
        leaf.centre_local = Eigen::Vector3d(0.035, 0, 0);
        s.leaves.push_back(leaf);
        ++placed;
      }
    }
  }
  return s;
}

RayEngine Engine(int64_t k) {
  return k == 0 ? RayEngine::kEmbree : RayEngine::kCgalAabb;
}

// Whole optimization (count before, greedy passes, count after).
void BM_OptimizeVisibility(benchmark::State& state) {
  const ShootSystem apple = MakeApple(static_cast<int>(state.range(1)));
  LeafVisibilityOptions options;
  options.engine = Engine(state.range(0));
  options.hemisphere_subdivisions = static_cast<int>(state.range(2));
  options.max_passes = static_cast<int>(state.range(3));
  if (state.range(4) == 4) {
    options.candidate_angles_deg = {-30.0, -15.0, 15.0, 30.0};
  }
  LeafVisibilitySummary summary;
  for (auto _ : state) {
    std::vector<VisibilityLeaf> leaves = apple.leaves;
    if (!OptimizeLeafVisibility(apple.skeleton, options, &leaves, &summary)
             .ok()) {
      state.SkipWithError("OptimizeLeafVisibility refused the shoot system");
      return;
    }
    benchmark::DoNotOptimize(summary.total_after);
  }
  state.counters["leaves"] = static_cast<double>(apple.leaves.size());
  state.counters["hemi_tris"] = summary.hemisphere_triangles;
  state.counters["total_before"] = static_cast<double>(summary.total_before);
  state.counters["total_after"] = static_cast<double>(summary.total_after);
  state.counters["passes"] = summary.passes;
  state.counters["segments"] = static_cast<double>(summary.segments_tested);
  state.counters["segments_per_s"] =
      benchmark::Counter(static_cast<double>(summary.segments_tested),
                         benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel(ToString(options.engine));
}

// One count of every leaf (no optimization): the segment-query rate.
void BM_CountVisibility(benchmark::State& state) {
  const ShootSystem apple = MakeApple(static_cast<int>(state.range(1)));
  LeafVisibilityOptions options;
  options.hemisphere_subdivisions = static_cast<int>(state.range(2));
  const VisibilityHemisphere h =
      MakeVisibilityHemisphere(apple.skeleton, apple.leaves, options);
  const RayEngine engine = Engine(state.range(0));
  for (auto _ : state) {
    benchmark::DoNotOptimize(CountLeafVisibility(apple.leaves, h, engine));
  }
  const double segments =
      static_cast<double>(apple.leaves.size() * h.triangle_centres.size());
  state.counters["leaves"] = static_cast<double>(apple.leaves.size());
  state.counters["segments_per_s"] = benchmark::Counter(
      segments, benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel(ToString(engine));
}

// STAR over the 46 turtle directions (first-hit rays).
void BM_LightFigures(benchmark::State& state) {
  const ShootSystem apple = MakeApple(static_cast<int>(state.range(1)));
  LightFiguresOptions options;
  options.engine = Engine(state.range(0));
  options.cells_across_smallest_leaf = static_cast<int>(state.range(2));
  LightFigures figures;
  for (auto _ : state) {
    const Status s = ComputeLightFigures(apple.leaves, options, &figures);
    if (!s.ok()) {
      state.SkipWithError(s.ToString().c_str());
      break;
    }
    // Through a const reference: GCC with Google Benchmark 1.7's "+m,r"
    // DoNotOptimize(T&) left figures.mean_star uninitialised in this loop.
    const LightFigures& result = figures;
    benchmark::DoNotOptimize(result.mean_star);
  }
  state.counters["leaves"] = static_cast<double>(apple.leaves.size());
  state.counters["star"] = figures.mean_star;
  state.counters["rays"] = static_cast<double>(figures.rays_cast);
  state.counters["rays_per_s"] =
      benchmark::Counter(static_cast<double>(figures.rays_cast),
                         benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel(ToString(options.engine));
}

// engine, leaves, subdivisions, passes, angles per axis (4: -30 -15 15 30;
// 2: the default, -20 20)
BENCHMARK(BM_OptimizeVisibility)
    ->ArgNames({"engine", "leaves", "subdiv", "passes", "angles"})
    ->Args({0, 100, 2, 4, 2})
    ->Args({1, 100, 2, 4, 2})
    ->Args({0, 1000, 2, 4, 2})
    ->Args({1, 1000, 2, 4, 2})
    ->Args({0, 2000, 2, 1, 2})
    ->Args({0, 2000, 2, 2, 2})
    ->Args({0, 2000, 2, 4, 2})
    ->Args({0, 2000, 2, 4, 4})
    ->Args({0, 2000, 2, 8, 2})
    ->Args({1, 2000, 2, 4, 2})
    ->Args({0, 2000, 1, 4, 2})
    ->Args({0, 2000, 3, 4, 2})
    ->Args({0, 10000, 2, 4, 2})
    ->Args({0, 100000, 2, 1, 2})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->Iterations(1);
BENCHMARK(BM_CountVisibility)
    ->ArgNames({"engine", "leaves", "subdiv"})
    ->ArgsProduct({{0, 1}, {100, 1000, 10000, 100000}, {2}})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->Iterations(1);
BENCHMARK(BM_LightFigures)
    ->ArgNames({"engine", "leaves", "cells"})
    ->ArgsProduct({{0, 1}, {100, 2000}, {5}})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->Iterations(1);

}  // namespace
}  // namespace plantkit

BENCHMARK_MAIN();
