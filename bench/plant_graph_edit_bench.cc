// Edit-primitive throughput of PlantGraph: 10^6 random edits (add a leaf,
// split an internode, merge a node into its parent, re-parent a subtree,
// remove a leaf, attach an organ) on a random tree of 10^5 nodes, by id.
//
//   build/bench/plant_graph_edit_bench --benchmark_counters_tabular=true
//
// Counters: edits_per_s, nodes (at the end). "with_reads/K"
// reads the index view (Axes of the plant: a re-normalization) every K edits,
// the cost a caller pays when it mixes edits with index reads; "undo" also
// keeps every EditResult and undoes them all.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "plantkit/data_formats/plant_graph.h"

namespace plantkit {
namespace {

constexpr int kTreeNodes = 100000;
constexpr int kEdits = 1000000;

PlantGraph RandomTree(std::mt19937& rng, int n) {
  PlantGraph g;
  g.AddRoot(Eigen::Vector3d::Zero());
  for (int k = 1; k < n; ++k) {
    const int parent = static_cast<int>(rng() % k);
    const EdgeType e = g.Successor(parent) < 0 && rng() % 2
                           ? EdgeType::kSuccessor
                           : EdgeType::kBranch;
    g.AddNode(parent, e, Eigen::Vector3d(k, 0, 0));
  }
  return g;
}

NodeId RandomLive(const PlantGraph& g, std::mt19937& rng) {
  while (true) {
    const NodeId id(static_cast<int>(rng() % g.id_bound()));
    if (g.contains(id)) return id;
  }
}

// Applies kEdits random edits; returns how many were applied.
int64_t RunEdits(PlantGraph& g,
                 std::mt19937& rng,
                 int read_every,
                 std::vector<EditResult>* log) {
  int64_t applied = 0;
  PlantNode data;
  Organ leaf;
  for (int e = 0; e < kEdits; ++e) {
    const NodeId x = RandomLive(g, rng);
    EditResult r;
    switch (rng() % 6) {
      case 0:
        data.position = Eigen::Vector3d(e, 1, 0);
        r = g.AddNode(
            x,
            g.successor(x).valid() ? EdgeType::kBranch : EdgeType::kSuccessor,
            data);
        break;
      case 1:
        if (x == g.root()) continue;
        r = g.SplitInternode(x, data);
        break;
      case 2:
        if (x == g.root()) continue;
        r = g.MergeIntoParent(x);
        break;
      case 3: {
        if (x == g.root()) continue;
        // A new parent outside the subtree: walk up from a random node.
        const NodeId p = RandomLive(g, rng);
        bool inside = false;
        for (NodeId a = p; a.valid() && !inside; a = g.parent(a)) {
          inside = a == x;
        }
        if (inside) continue;
        r = g.ReparentSubtree(x, p, EdgeType::kBranch);
        break;
      }
      case 4:
        if (x == g.root() || g.successor(x).valid() ||
            !g.branch_children(x).empty())
          continue;
        r = g.RemoveSubtree(x);
        break;
      case 5:
        if (log) continue;  // organs attached outside the log cannot be undone
        leaf.node = x;
        g.AddOrgan(leaf);
        ++applied;
        continue;
    }
    ++applied;
    if (log) log->push_back(std::move(r));
    if (read_every > 0 && e % read_every == 0) {
      benchmark::DoNotOptimize(g.Axes().size());
    }
  }
  return applied;
}

void BM_RandomEdits(benchmark::State& state) {
  const int read_every = static_cast<int>(state.range(0));
  int64_t applied = 0;
  int nodes = 0;
  for (auto _ : state) {
    state.PauseTiming();
    std::mt19937 rng(20261);
    PlantGraph g = RandomTree(rng, kTreeNodes);
    state.ResumeTiming();
    applied += RunEdits(g, rng, read_every, nullptr);
    benchmark::DoNotOptimize(g.size());
    nodes = g.size();
  }
  state.counters["edits_per_s"] = benchmark::Counter(
      static_cast<double>(applied), benchmark::Counter::kIsRate);
  state.counters["nodes"] = nodes;
}
BENCHMARK(BM_RandomEdits)
    ->Arg(0)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->ArgName("with_reads");

void BM_RandomEditsThenUndoAll(benchmark::State& state) {
  int64_t applied = 0;
  for (auto _ : state) {
    state.PauseTiming();
    std::mt19937 rng(20262);
    PlantGraph g = RandomTree(rng, kTreeNodes);
    std::vector<EditResult> log;
    log.reserve(kEdits);
    state.ResumeTiming();
    applied += RunEdits(g, rng, 0, &log);
    for (auto it = log.rbegin(); it != log.rend(); ++it) g.Undo(*it);
    benchmark::DoNotOptimize(g.Axes().size());
    if (g.size() != kTreeNodes) state.SkipWithError("undo did not restore");
  }
  state.counters["edits_per_s"] = benchmark::Counter(
      static_cast<double>(applied), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RandomEditsThenUndoAll)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
}  // namespace plantkit

BENCHMARK_MAIN();
