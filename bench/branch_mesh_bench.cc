// Branch meshing throughput on a synthetic tree of 10,000 axes, and the time
// to write its GLB.
//
//   build-mesh/bench/branch_mesh_bench --benchmark_counters_tabular=true
//
// Counters: triangles_per_s (meshing rate, one core), ns_per_triangle,
// triangles (per run). Target: >= 20 M triangles/s (50 ns per triangle).
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <random>
#include <string>

#include "plantkit/data_formats/scene_io.h"
#include "plantkit/modeling/branch_mesh.h"
#include "plantkit/modeling/pipe_model_radii.h"

namespace plantkit {
namespace {

constexpr int kNumAxes = 10000;
constexpr unsigned kSeed = 20260;

// A deterministic tree with exactly `num_axes` axes: a 40-node trunk, each
// axis bearing branches at its nodes (breadth first) until the count is
// reached. Only mt19937 raw output is used, so the tree is the same on every
// platform.
PlantGraph SyntheticTree(int num_axes, unsigned seed) {
  std::mt19937 rng(seed);
  auto uniform = [&rng]() { return (rng() >> 8) * (1.0 / 16777216.0); };
  auto jitter = [&](const Eigen::Vector3d& dir, double amount) {
    Eigen::Vector3d d =
        dir + amount * Eigen::Vector3d(uniform() - 0.5, uniform() - 0.5,
                                       uniform() - 0.5);
    return Eigen::Vector3d(d.normalized());
  };
  struct Pending {
    int parent_node;
    Eigen::Vector3d direction;
    int order;
    int num_nodes;
  };
  PlantGraph g;
  std::deque<Pending> queue;
  queue.push_back({-1, Eigen::Vector3d::UnitZ(), 0, 40});
  int created = 1;
  while (!queue.empty()) {
    const Pending p = queue.front();
    queue.pop_front();
    const BranchType type = DefaultBranchTypeForOrder(p.order);
    const double internode = 0.12 * std::pow(0.7, p.order);
    Eigen::Vector3d dir = p.direction;
    int prev = p.parent_node;
    Eigen::Vector3d pos = prev < 0 ? Eigen::Vector3d::Zero()
                                   : Eigen::Vector3d(g.node(prev).position);
    for (int k = 0; k < p.num_nodes; ++k) {
      int node;
      if (prev < 0) {
        node = g.AddRoot(pos, 0.0, type);
      } else {
        dir = jitter(dir, 0.3);
        pos += internode * dir;
        node =
            g.AddNode(prev, k == 0 ? EdgeType::kBranch : EdgeType::kSuccessor,
                      pos, 0.0, type);
      }
      if (created < num_axes && k > 0 && uniform() < 0.7) {
        // Branch at ~50 degrees from the bearing axis, random azimuth.
        const Eigen::Vector3d side =
            dir.cross(jitter(Eigen::Vector3d(1, 0.3, 0.2), 2.0)).normalized();
        const Eigen::Vector3d bdir = (0.64 * dir + 0.77 * side).normalized();
        const int len =
            std::max(3, p.num_nodes / 2 + static_cast<int>(rng() % 3));
        queue.push_back({node, bdir, p.order + 1, len});
        ++created;
      }
      prev = node;
    }
  }
  // An empty tree on a refusal: the benchmarks then skip with the mesh error.
  const Status radii = AssignPipeModelRadii(
      g, PipeModelOptions::FromSpecies(DefaultAppleSpecies()), &g, nullptr);
  return radii.ok() ? g : PlantGraph();
}

const PlantGraph& Tree() {
  static const PlantGraph tree = SyntheticTree(kNumAxes, kSeed);
  return tree;
}

// Args: vertical_division, horizon_division, merged. `cold` returns the freed
// memory of the previous run to the kernel first, so the run pays the first
// touch of every output page (what a one-shot CLI run pays); warm runs reuse
// pages the allocator kept (see main), which isolates the meshing itself.
void MeshBenchmark(benchmark::State& state, bool cold) {
  const PlantGraph& tree = Tree();
  const Species species = DefaultAppleSpecies();
  BranchMeshOptions options;
  options.vertical_division = static_cast<int>(state.range(0));
  options.horizon_division = static_cast<int>(state.range(1));
  options.merged = state.range(2) != 0;
  long long triangles = 0;
  if (!cold) {
    // Untimed warm-up: maps the pages the timed runs will reuse.
    Scene scene;
    BranchMeshSummary summary;
    BuildBranchMesh(tree, species, options, &scene, &summary);
  }
  for (auto _ : state) {
    if (cold) {
      state.PauseTiming();
      malloc_trim(0);
      state.ResumeTiming();
    }
    Scene scene;
    BranchMeshSummary summary;
    const Status s = BuildBranchMesh(tree, species, options, &scene, &summary);
    if (!s.ok()) {
      state.SkipWithError(s.ToString().c_str());
      return;
    }
    triangles = summary.num_triangles;
    benchmark::DoNotOptimize(scene.nodes.data());
    state.PauseTiming();  // freeing ~100 MB is not meshing
    scene = Scene();
    state.ResumeTiming();
  }
  state.counters["axes"] = kNumAxes;
  state.counters["triangles"] = static_cast<double>(triangles);
  state.counters["triangles_per_s"] =
      benchmark::Counter(static_cast<double>(triangles) * state.iterations(),
                         benchmark::Counter::kIsRate);
}
void BM_BranchMeshWarm(benchmark::State& state) { MeshBenchmark(state, false); }
void BM_BranchMeshCold(benchmark::State& state) { MeshBenchmark(state, true); }
BENCHMARK(BM_BranchMeshWarm)
    ->ArgNames({"vdiv", "hdiv", "merged"})
    ->Args({4, 12, 0})  // the defaults
    ->Args({4, 12, 1})
    ->Args({2, 8, 0})
    ->Args({8, 24, 0})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BranchMeshCold)
    ->ArgNames({"vdiv", "hdiv", "merged"})
    ->Args({4, 12, 0})  // the defaults
    ->Args({4, 12, 1})
    ->Args({2, 8, 0})
    ->Args({8, 24, 0})
    ->Unit(benchmark::kMillisecond);

// GLB export of the default mesh (one glTF node per axis) or merged.
void BM_WriteGlb(benchmark::State& state) {
  Scene scene;
  BranchMeshOptions options;
  options.merged = state.range(0) != 0;
  BranchMeshSummary summary;
  if (!BuildBranchMesh(Tree(), DefaultAppleSpecies(), options, &scene, &summary)
           .ok()) {
    state.SkipWithError("meshing failed");
    return;
  }
  const std::string path = (std::filesystem::temp_directory_path() /
                            "plantkit_branch_mesh_bench.glb")
                               .string();
  for (auto _ : state) {
    const Status s = WriteScene(path, scene);
    if (!s.ok()) {
      state.SkipWithError(s.ToString().c_str());
      return;
    }
  }
  const double bytes = static_cast<double>(std::filesystem::file_size(path));
  std::filesystem::remove(path);
  state.counters["triangles"] = static_cast<double>(summary.num_triangles);
  state.counters["MB"] = bytes / 1e6;
  state.counters["bytes_per_s"] = benchmark::Counter(
      bytes * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_WriteGlb)
    ->ArgNames({"merged"})
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace plantkit

// Keep freed memory in the process (no mmap for big blocks, no trimming) so
// warm runs measure meshing, not the kernel's first-touch page faults (about
// 16 us per 4 KiB page on the 2-core VM this was tuned on).
int main(int argc, char** argv) {
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
