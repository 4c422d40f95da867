// Canopy placement cost against the number of leaves: organ templates,
// placement by the rules (phyllotaxis, law sizes, inclination law on steep
// axes) and the instanced scene, then the GLB write (each template stored
// once) under one node per axis. Issue target: 1e5 leaves placed and
// written as GLB in under 1 s and under 30 MB on one core. Counters: leaves,
// GLB size [MB]. The second argument writes EXT_mesh_gpu_instancing instead of
// one node per organ.
//
//   build/bench/canopy_placement_bench --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <set>
#include <string>

#include "plantkit/data_formats/scene_io.h"
#include "plantkit/modeling/canopy/canopy_scene.h"
#include "plantkit/modeling/canopy/organ_placement.h"
#include "plantkit/modeling/canopy/organ_template.h"

namespace plantkit {
namespace {

constexpr int kInternodesPerShoot = 20;

// A trunk bearing shoots of 20 internodes (alternately steep and flat,
// spiralling around it): leaves / 20 shoots.
PlantGraph Plant(int leaves) {
  PlantGraph g;
  const int shoots = std::max(1, leaves / kInternodesPerShoot);
  int trunk = g.AddRoot({0, 0, 0}, 0.05);
  for (int s = 0; s < shoots; ++s) {
    trunk =
        g.AddNode(trunk, EdgeType::kSuccessor, {0, 0, 0.02 * (s + 1)}, 0.04);
    const double az = 2.39996 * s;  // golden angle
    const double incl = (s % 2 == 0 ? 60.0 : 20.0) * 3.14159265358979 / 180.0;
    const Eigen::Vector3d d(std::cos(az) * std::cos(incl),
                            std::sin(az) * std::cos(incl), std::sin(incl));
    int n = trunk;
    for (int k = 1; k <= kInternodesPerShoot; ++k)
      n = g.AddNode(n, k == 1 ? EdgeType::kBranch : EdgeType::kSuccessor,
                    g.node(trunk).position + 0.03 * k * d, 0.003,
                    BranchType::kShoot);
  }
  return g;
}

CanopySpec Spec() {
  CanopySpec c;
  for (const char* pos : {"top", "middle", "bottom"}) {
    OrganTemplateSpec t;
    t.name = std::string("blade_") + pos;
    t.organ = "leaf";
    t.position = pos;
    t.length = 0.06;
    c.templates.push_back(t);
  }
  OrganRule r;
  r.name = "leaves";
  r.organ = "leaf";
  r.branch_types = {BranchType::kShoot};
  r.petiole_length_ratio = 2.5;
  r.size_law = "leaf_length";
  r.variation_percent = 10;
  c.rules.push_back(r);
  return c;
}

void BM_PlaceAndWriteGlb(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const PlantGraph plant = Plant(n);
  const CanopySpec spec = Spec();
  canopy::PlacementOptions options;
  options.leaf_inclination = [](int rank) {
    return (116.7 * std::exp(-rank / 1.525) - 29.11) * 3.14159265358979 / 180.0;
  };
  options.size_laws["leaf_length"] = [](int rank) {
    return 0.08 / (1.0 + std::exp(-0.8 * (rank - 1.5)));
  };
  const std::string path =
      "/tmp/canopy_placement_bench_" + std::to_string(::getpid()) + ".glb";
  long leaves = 0;
  double bytes = 0;
  for (auto _ : state) {
    std::vector<canopy::OrganTemplate> templates;
    canopy::BuildOrganTemplates(spec, "bench", &templates);
    std::vector<canopy::PlacedOrgan> organs;
    canopy::PlaceOrgans(plant, spec, templates, options, "bench", &organs);
    // One node per axis, as the branch scene has them (meshes left out), so
    // organs hang under their axis as in `plantkit canopy`.
    Scene scene;
    std::set<int> axes;
    for (const canopy::PlacedOrgan& o : organs) axes.insert(o.axis);
    for (int a : axes) {
      SceneNode axis;
      axis.name = "axis_" + std::to_string(a);
      axis.organ = OrganType::kBranch;
      axis.number_metadata["axis_id"] = a;
      scene.AddNode(std::move(axis));
    }
    canopy::AddOrgansToScene(spec, templates, organs, &scene);
    SceneWriteOptions write;
    write.gpu_instancing = state.range(1) != 0;
    const Status s = WriteScene(path, scene, write);
    if (!s.ok()) state.SkipWithError(s.message().c_str());
    leaves = static_cast<long>(organs.size());
    struct stat st;
    if (::stat(path.c_str(), &st) == 0) bytes = static_cast<double>(st.st_size);
  }
  ::unlink(path.c_str());
  state.counters["leaves"] = static_cast<double>(leaves);
  state.counters["glb_MB"] = bytes / 1e6;
}
// Second argument 1: EXT_mesh_gpu_instancing (no per-organ extras).
BENCHMARK(BM_PlaceAndWriteGlb)
    ->ArgsProduct({{100, 1000, 10000, 100000}, {0, 1}})
    ->Unit(benchmark::kMillisecond);

void BM_PlaceOnly(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const PlantGraph plant = Plant(n);
  const CanopySpec spec = Spec();
  std::vector<canopy::OrganTemplate> templates;
  canopy::BuildOrganTemplates(spec, "bench", &templates);
  canopy::PlacementOptions options;
  options.size_laws["leaf_length"] = [](int) { return 0.06; };
  for (auto _ : state) {
    std::vector<canopy::PlacedOrgan> organs;
    canopy::PlaceOrgans(plant, spec, templates, options, "bench", &organs);
    benchmark::DoNotOptimize(organs.data());
  }
}
BENCHMARK(BM_PlaceOnly)
    ->Arg(100)
    ->Arg(1000)
    ->Arg(10000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace plantkit

BENCHMARK_MAIN();
