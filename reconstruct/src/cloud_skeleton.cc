#include "plantkit/reconstruct/cloud_skeleton.h"

#include <ceres/tiny_solver.h>
#include <ceres/tiny_solver_autodiff_function.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <flann/flann.hpp>
#include <limits>
#include <numeric>
#include <queue>
#include <sstream>
#include <utility>
#include <vector>

namespace plantkit {
namespace {

constexpr int kMinPoints = 20;
constexpr int kMinClusterPoints = 3;
// Splitting a level-set component by the shortest-path tree, in bins: seed
// sets closer than kStemGap (geodesic, inside the component) are one part,
// unless that part reaches further than kBandRadius from its centroid (wider
// than any stem section); such a band is cut wherever its seed sets are
// kSplitGap apart.
constexpr double kStemGap = 2.0;
constexpr double kBandRadius = 5.0;
constexpr double kSplitGap = 0.5;
// Default pruning reach, in bins, beyond the bark of the bearing stem plus
// one more stem radius (a half ring or a bump of a thick stem reaches about a
// stem diameter from its axis). On the synthetic trees of
// tests/reconstruct (5 m, 3 cm and 25 m) every noise spur pruned reaches at
// most 1.0 bin beyond bark + radius, every true branch 2.06 bins or more.
// (Was 4 bins from the junction's centroid: a twig of 0.8-1.0 m on a scan
// subsampled to 5 cm, bin 26 cm, reaches 0.40-0.67 m from there and was
// pruned.)
constexpr double kMinBranchBins = 1.5;
// The bin follows the cloud. Where the points are strings at an even spacing
// (a leaf-free twig of a space-subsampled scan: every point has a neighbour
// within kIsolatedBeyond spacings, and its k-th neighbour lies beyond
// kStringBeyond spacings, i.e. the points around it run in a line, not over a
// surface or through a volume) the bin is kFineBin of the coarse one (3 s
// instead of 5 s); elsewhere (bark surfaces, foliage, where scattered
// isolated points show leaves or noise) it stays coarse. Both statistics are
// averaged over kSmoothRounds rounds of neighbour-graph diffusion (a few
// bins), so that a single point never gets its own scale. The level sets run
// on the geodesic distance in local bins (each edge divided by the mean bin
// of its two points).
constexpr double kFineBin = 0.6;
constexpr double kIsolatedBeyond = 1.5;
constexpr double kStringBeyond = 3.0;
constexpr double kMaxIsolatedFraction = 0.08;
constexpr int kSmoothRounds = 3;
constexpr int kMinFitPoints = 12;
constexpr int kMaxFitPoints = 160;
constexpr double kGeoreferencedBeyond = 1000.0;  // [m]
constexpr int kBridgeRounds = 4;

std::string Num(double v) {
  char buf[48];
  std::snprintf(buf, sizeof(buf), "%.4g", v);
  return buf;
}

void Report(const CloudSkeletonOptions& o, double f, const char* stage) {
  if (o.progress) o.progress(f, stage);
}

// Union-find with path halving; sizes kept at the roots.
class UnionFind {
 public:
  explicit UnionFind(int n) : parent_(n), size_(n, 1) {
    std::iota(parent_.begin(), parent_.end(), 0);
  }
  int Find(int i) {
    while (parent_[i] != i) {
      parent_[i] = parent_[parent_[i]];
      i = parent_[i];
    }
    return i;
  }
  void Unite(int a, int b) {
    a = Find(a);
    b = Find(b);
    if (a == b) return;
    if (size_[a] < size_[b]) std::swap(a, b);
    parent_[b] = a;
    size_[a] += size_[b];
  }
  int Size(int i) { return size_[Find(i)]; }

 private:
  std::vector<int> parent_;
  std::vector<int> size_;
};

// Exact kd-tree over float points (FLANN single kd-tree, the fastest exact
// index for 3-D).
class FlannIndex {
 public:
  explicit FlannIndex(const std::vector<Eigen::Vector3f>& points)
      : points_(points),
        index_(flann::Matrix<float>(
                   const_cast<float*>(points_[0].data()), points_.size(), 3),
               flann::KDTreeSingleIndexParams(12)) {
    index_.buildIndex();
  }
  // k nearest of each query (k <= size), indices into the tree's points,
  // squared distances; rows of k entries.
  void Knn(const std::vector<Eigen::Vector3f>& queries,
           int k,
           std::vector<int>* indices,
           std::vector<float>* dist2) const {
    const size_t n = queries.size();
    indices->assign(n * k, -1);
    dist2->assign(n * k, 0.f);
    flann::SearchParams params(flann::FLANN_CHECKS_UNLIMITED, 0.0f, true);
    params.cores = 1;
    constexpr size_t kChunk = 8192;  // bounds the transient size_t buffers
    std::vector<size_t> idx(kChunk * k);
    for (size_t begin = 0; begin < n; begin += kChunk) {
      const size_t m = std::min(kChunk, n - begin);
      flann::Matrix<float> q(const_cast<float*>(queries[begin].data()), m, 3);
      flann::Matrix<size_t> mi(idx.data(), m, k);
      flann::Matrix<float> md(dist2->data() + begin * k, m, k);
      index_.knnSearch(q, mi, md, k, params);
      for (size_t i = 0; i < m * k; ++i) {
        (*indices)[begin * k + i] = static_cast<int>(idx[i]);
      }
    }
  }

  // Nearest point of each query within sqrt(radius2): index -1 and
  // infinite distance when none. The radius bounds the cells a query visits.
  void NearestWithin(const std::vector<Eigen::Vector3f>& queries,
                     float radius2,
                     std::vector<int>* indices,
                     std::vector<float>* dist2) const {
    const size_t n = queries.size();
    indices->assign(n, -1);
    dist2->assign(n, std::numeric_limits<float>::infinity());
    flann::SearchParams params(flann::FLANN_CHECKS_UNLIMITED, 0.0f, true);
    params.cores = 1;
    params.max_neighbors = 1;
    constexpr size_t kChunk = 8192;
    std::vector<size_t> idx(kChunk);
    for (size_t begin = 0; begin < n; begin += kChunk) {
      const size_t m = std::min(kChunk, n - begin);
      flann::Matrix<float> q(const_cast<float*>(queries[begin].data()), m, 3);
      flann::Matrix<size_t> mi(idx.data(), m, 1);
      flann::Matrix<float> md(dist2->data() + begin, m, 1);
      index_.radiusSearch(q, mi, md, radius2, params);
      for (size_t i = 0; i < m; ++i) {
        if (idx[i] != static_cast<size_t>(-1) &&
            std::isfinite((*dist2)[begin + i])) {
          (*indices)[begin + i] = static_cast<int>(idx[i]);
        } else {
          (*indices)[begin + i] = -1;
          (*dist2)[begin + i] = std::numeric_limits<float>::infinity();
        }
      }
    }
  }

 private:
  std::vector<Eigen::Vector3f> points_;
  mutable flann::Index<flann::L2_Simple<float>> index_;
};

// Symmetric neighbour graph in compressed rows.
struct Graph {
  std::vector<int> offsets;  // n + 1
  std::vector<int> targets;
  std::vector<float> lengths;  // [m]; in local bins once the bins are known
};

struct Edge {
  int a, b;
  float length;
};

Graph BuildGraph(int n, const std::vector<Edge>& edges) {
  Graph g;
  g.offsets.assign(n + 1, 0);
  for (const Edge& e : edges) {
    ++g.offsets[e.a + 1];
    ++g.offsets[e.b + 1];
  }
  for (int i = 0; i < n; ++i) g.offsets[i + 1] += g.offsets[i];
  g.targets.resize(g.offsets[n]);
  g.lengths.resize(g.offsets[n]);
  std::vector<int> fill(g.offsets.begin(), g.offsets.end() - 1);
  for (const Edge& e : edges) {
    g.targets[fill[e.a]] = e.b;
    g.lengths[fill[e.a]++] = e.length;
    g.targets[fill[e.b]] = e.a;
    g.lengths[fill[e.b]++] = e.length;
  }
  return g;
}

// Points grouped by voxel (compressed rows over the voxels in key order).
struct VoxelGrid {
  double size = 0;
  Eigen::Vector3f origin = Eigen::Vector3f::Zero();
  std::vector<std::uint64_t> keys;  // of each occupied voxel, ascending
  std::vector<int> offsets;         // keys.size() + 1
  std::vector<int> points;          // point ids, grouped by voxel

  Eigen::Vector3i Cell(const Eigen::Vector3f& p) const {
    return ((p - origin).cast<double>() / size).array().floor().cast<int>();
  }
  static std::uint64_t Key(const Eigen::Vector3i& c) {
    // 21 bits per axis: the cloud is at most ~2e6 voxels across.
    return (static_cast<std::uint64_t>(c.x() & 0x1FFFFF) << 42) |
           (static_cast<std::uint64_t>(c.y() & 0x1FFFFF) << 21) |
           static_cast<std::uint64_t>(c.z() & 0x1FFFFF);
  }
  // Index of the voxel holding cell c, or -1.
  int Find(const Eigen::Vector3i& c) const {
    const std::uint64_t k = Key(c);
    const auto it = std::lower_bound(keys.begin(), keys.end(), k);
    return it != keys.end() && *it == k ? static_cast<int>(it - keys.begin())
                                        : -1;
  }
};

VoxelGrid MakeVoxelGrid(const std::vector<Eigen::Vector3f>& pts, double size) {
  VoxelGrid grid;
  const int n = static_cast<int>(pts.size());
  Eigen::Vector3f lo = pts[0];
  for (const Eigen::Vector3f& p : pts) lo = lo.cwiseMin(p);
  grid.origin = lo;
  const Eigen::Vector3f hi =
      std::accumulate(pts.begin(), pts.end(), lo,
                      [](const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
                        return Eigen::Vector3f(a.cwiseMax(b));
                      });
  // Coarser voxels when the cloud is wider than 2^20 cells.
  grid.size = std::max(size, static_cast<double>((hi - lo).maxCoeff()) / 1e6);
  std::vector<std::pair<std::uint64_t, int>> order(n);
  for (int i = 0; i < n; ++i) order[i] = {VoxelGrid::Key(grid.Cell(pts[i])), i};
  std::sort(order.begin(), order.end());
  grid.points.resize(n);
  for (int i = 0; i < n; ++i) {
    if (i == 0 || order[i].first != order[i - 1].first) {
      grid.keys.push_back(order[i].first);
      grid.offsets.push_back(i);
    }
    grid.points[i] = order[i].second;
  }
  grid.offsets.push_back(n);
  return grid;
}

// Bridges separate parts of the cloud to the largest one by their shortest
// link, up to max_gap. Returns the number of parts bridged; `edges` gains the
// links, `uf` is updated. The search runs on one representative point per
// voxel and part, so its cost does not grow with the point density (an exact
// nearest-neighbour query across a gap visits more kd-tree cells the denser
// the cloud); the chosen link is then refined exactly among the points of the
// voxels around it. The link found is at most 2 sqrt(3) voxel sizes longer
// than the exact shortest one.
int BridgeParts(const std::vector<Eigen::Vector3f>& pts,
                double max_gap,
                double voxel_size,
                UnionFind* uf,
                std::vector<Edge>* edges) {
  const int n = static_cast<int>(pts.size());
  const VoxelGrid grid = MakeVoxelGrid(pts, voxel_size);
  const int voxels = static_cast<int>(grid.keys.size());
  // Points of voxel v (and of its 26 neighbours) that belong to part `root`.
  auto gather = [&](int point, int root, std::vector<int>* out) {
    out->clear();
    const Eigen::Vector3i c = grid.Cell(pts[point]);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const int v = grid.Find(c + Eigen::Vector3i(dx, dy, dz));
          if (v < 0) continue;
          for (int j = grid.offsets[v]; j < grid.offsets[v + 1]; ++j) {
            if (uf->Find(grid.points[j]) == root)
              out->push_back(grid.points[j]);
          }
        }
  };
  int bridged = 0;
  std::vector<int> slot(n, -1);
  for (int round = 0; round < kBridgeRounds; ++round) {
    int main_root = -1;
    for (int i = 0; i < n; ++i) {
      if (main_root < 0 || uf->Size(i) > uf->Size(main_root)) {
        main_root = uf->Find(i);
      }
    }
    if (uf->Size(main_root) == n) break;
    // One representative per (voxel, part): the first point of that part in
    // the voxel's point order.
    std::vector<Eigen::Vector3f> main_pts, other_pts;
    std::vector<int> main_ids, other_ids;
    std::vector<int> roots_seen;
    for (int v = 0; v < voxels; ++v) {
      roots_seen.clear();
      for (int j = grid.offsets[v]; j < grid.offsets[v + 1]; ++j) {
        const int i = grid.points[j];
        const int root = uf->Find(i);
        if (std::find(roots_seen.begin(), roots_seen.end(), root) !=
            roots_seen.end()) {
          continue;
        }
        if (roots_seen.size() < 8) roots_seen.push_back(root);
        if (root == main_root) {
          main_pts.push_back(pts[i]);
          main_ids.push_back(i);
        } else {
          other_pts.push_back(pts[i]);
          other_ids.push_back(i);
        }
      }
    }
    if (other_pts.empty()) break;
    // Links only ever shorten when refined: search no farther than reach.
    const float slack = static_cast<float>(2 * std::sqrt(3.0) * grid.size);
    const float reach2 = (static_cast<float>(max_gap) + slack) *
                         (static_cast<float>(max_gap) + slack);
    FlannIndex tree(main_pts);
    std::vector<int> nn;
    std::vector<float> d2;
    tree.NearestWithin(other_pts, reach2, &nn, &d2);
    // Shortest representative link of every part to the main part.
    struct Link {
      float d2;
      int from, to;
    };
    std::vector<std::pair<int, Link>> best;  // (part root, link)
    for (size_t k = 0; k < other_ids.size(); ++k) {
      if (nn[k] < 0) continue;
      const int root = uf->Find(other_ids[k]);
      if (slot[root] < 0) {
        slot[root] = static_cast<int>(best.size());
        best.push_back({root, {d2[k], other_ids[k], main_ids[nn[k]]}});
      } else if (d2[k] < best[slot[root]].second.d2) {
        best[slot[root]].second = {d2[k], other_ids[k], main_ids[nn[k]]};
      }
    }
    for (const auto& part : best) slot[part.first] = -1;
    int joined = 0;
    const float gap2 = static_cast<float>(max_gap * max_gap);
    std::vector<int> near_part, near_main;
    for (auto& part : best) {
      Link& link = part.second;
      if (link.d2 > reach2) continue;
      gather(link.from, part.first, &near_part);
      gather(link.to, main_root, &near_main);
      std::vector<Eigen::Vector3f> local(near_main.size());
      for (size_t j = 0; j < near_main.size(); ++j)
        local[j] = pts[near_main[j]];
      std::vector<Eigen::Vector3f> queries(near_part.size());
      for (size_t j = 0; j < near_part.size(); ++j)
        queries[j] = pts[near_part[j]];
      FlannIndex local_tree(local);
      local_tree.NearestWithin(queries, link.d2, &nn, &d2);
      for (size_t j = 0; j < near_part.size(); ++j) {
        if (nn[j] >= 0 && d2[j] < link.d2) {
          link = {d2[j], near_part[j], near_main[nn[j]]};
        }
      }
      if (link.d2 > gap2) continue;
      edges->push_back({link.from, link.to, std::sqrt(link.d2)});
      ++joined;
    }
    // Unite after all parts are linked: the roots above stay valid.
    for (size_t e = edges->size() - joined; e < edges->size(); ++e) {
      uf->Unite((*edges)[e].a, (*edges)[e].b);
    }
    bridged += joined;
    if (joined == 0) break;
  }
  return bridged;
}

// Multi-source Dijkstra; geo = +inf where unreachable.
void ShortestPaths(const Graph& g,
                   const std::vector<int>& sources,
                   std::vector<float>* geo,
                   std::vector<int>* pred) {
  const int n = static_cast<int>(g.offsets.size()) - 1;
  geo->assign(n, std::numeric_limits<float>::infinity());
  pred->assign(n, -1);
  using Item = std::pair<float, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
  for (int s : sources) {
    (*geo)[s] = 0.f;
    heap.push({0.f, s});
  }
  while (!heap.empty()) {
    const auto [d, i] = heap.top();
    heap.pop();
    if (d > (*geo)[i]) continue;
    for (int e = g.offsets[i]; e < g.offsets[i + 1]; ++e) {
      const int j = g.targets[e];
      const float nd = d + g.lengths[e];
      if (nd < (*geo)[j]) {
        (*geo)[j] = nd;
        (*pred)[j] = i;
        heap.push({nd, j});
      }
    }
  }
}

// Residuals of points to a cylinder whose axis is parameterized around an
// initial axis (through the origin, direction d0, orthonormal e1, e2):
// x = (u, v, a, b, r): axis point u e1 + v e2, direction d0 + a e1 + b e2.
// Each residual is scaled by the square root of its IRLS weight.
struct CylinderResiduals {
  enum { NUM_RESIDUALS = Eigen::Dynamic, NUM_PARAMETERS = 5 };
  int NumResiduals() const { return static_cast<int>(q.size()); }
  template <typename T>
  bool operator()(const T* x, T* residual) const {
    Eigen::Matrix<T, 3, 1> d =
        d0.cast<T>() + x[2] * e1.cast<T>() + x[3] * e2.cast<T>();
    d /= d.norm();
    const Eigen::Matrix<T, 3, 1> p0 = x[0] * e1.cast<T>() + x[1] * e2.cast<T>();
    for (size_t i = 0; i < q.size(); ++i) {
      const Eigen::Matrix<T, 3, 1> c = (q[i].cast<T>() - p0).cross(d);
      residual[i] = sqrt_w[i] * (sqrt(c.squaredNorm() + T(1e-18)) - x[4]);
    }
    return true;
  }
  std::vector<Eigen::Vector3d> q;
  std::vector<double> sqrt_w;
  Eigen::Vector3d d0, e1, e2;
};

struct CylinderFit {
  bool reliable = false;
  double radius = 0.0;
};

void Basis(const Eigen::Vector3d& d, Eigen::Vector3d* e1, Eigen::Vector3d* e2) {
  const Eigen::Vector3d helper = std::abs(d.z()) < 0.9
                                     ? Eigen::Vector3d::UnitZ()
                                     : Eigen::Vector3d::UnitX();
  *e1 = d.cross(helper).normalized();
  *e2 = d.cross(*e1);
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + m, v.end());
  return v[m];
}

// Robust cylinder around `centre` with initial direction d0; the checks that
// make a fit reliable are in the header comment.
CylinderFit FitCylinder(const std::vector<Eigen::Vector3d>& points,
                        const Eigen::Vector3d& centre,
                        const Eigen::Vector3d& d0_in,
                        double spacing) {
  CylinderFit fit;
  if (static_cast<int>(points.size()) < kMinFitPoints) return fit;
  const Eigen::Vector3d d0 = d0_in.normalized();
  Eigen::Vector3d e1, e2;
  Basis(d0, &e1, &e2);
  std::vector<double> perp;
  perp.reserve(points.size());
  for (const Eigen::Vector3d& p : points) {
    perp.push_back((p - centre).cross(d0).norm());
  }
  const double r0 = Median(perp);
  if (!(r0 > 0)) return fit;
  // Cauchy-robust least squares by iteratively reweighted Gauss-Newton
  // (Ceres TinySolver: dense, allocation-free, ~100x cheaper per fit than a
  // Problem with one residual block per point).
  CylinderResiduals f;
  f.d0 = d0;
  f.e1 = e1;
  f.e2 = e2;
  for (const Eigen::Vector3d& p : points) f.q.push_back(p - centre);
  f.sqrt_w.assign(points.size(), 1.0);
  const double scale = std::max(0.5 * spacing, 0.05 * r0);
  using AutoDiff =
      ceres::TinySolverAutoDiffFunction<CylinderResiduals, Eigen::Dynamic, 5>;
  Eigen::Matrix<double, 5, 1> x;
  x << 0, 0, 0, 0, r0;
  bool usable = true;
  for (int round = 0; round < 4 && usable; ++round) {
    AutoDiff cost(f);
    ceres::TinySolver<AutoDiff> solver;
    solver.options.max_num_iterations = 15;
    solver.Solve(cost, &x);
    usable = x.allFinite();
    const Eigen::Vector3d d = (d0 + x[2] * e1 + x[3] * e2).normalized();
    const Eigen::Vector3d p0 = x[0] * e1 + x[1] * e2;
    for (size_t i = 0; i < f.q.size(); ++i) {
      const double e = ((f.q[i] - p0).cross(d).norm() - x[4]) / scale;
      f.sqrt_w[i] = 1.0 / std::sqrt(1.0 + e * e);
    }
  }
  if (!usable) return fit;
  const double r = x[4];
  if (!(r > 0) || !std::isfinite(r)) return fit;
  fit.radius = r;
  Eigen::Vector3d d = (d0 + x[2] * e1 + x[3] * e2).normalized();
  const Eigen::Vector3d p0 = x[0] * e1 + x[1] * e2;
  if (std::abs(d.dot(d0)) < std::cos(40.0 * M_PI / 180.0)) return fit;
  if (p0.norm() > 2.0 * r0 + 2.0 * spacing) return fit;
  if (r < 1.5 * spacing) return fit;  // cross-section not resolved
  Eigen::Vector3d f1, f2;
  Basis(d, &f1, &f2);
  const double tol = std::max(0.3 * r, spacing);
  int inliers = 0;
  unsigned sectors = 0;
  std::vector<double> abs_res;
  double max_perp = 0.0;
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d w = p - centre - p0;
    const double dist = w.cross(d).norm();
    max_perp = std::max(max_perp, dist);
    abs_res.push_back(std::abs(dist - r));
    if (std::abs(dist - r) <= tol) {
      ++inliers;
      const double angle = std::atan2(w.dot(f2), w.dot(f1)) + M_PI;
      sectors |= 1u << std::min(7, static_cast<int>(angle / (M_PI / 4)));
    }
  }
  int covered = 0;
  for (int s = 0; s < 8; ++s) covered += (sectors >> s) & 1u;
  if (r > 1.2 * max_perp) return fit;
  if (inliers < 0.5 * points.size()) return fit;
  if (covered < 3) return fit;
  if (Median(abs_res) > 0.25 * r + 0.5 * spacing) return fit;
  fit.reliable = true;
  return fit;
}

// Non-increasing from an axis's base: each value capped by the smallest
// before it. Unlike an isotonic (pool-adjacent-violators) fit, a stretch of
// wide fits above narrower ones does not lift the nodes below it: on a
// scanned stem the lower fits are the trustworthy ones (nearest the scanner,
// free of foliage), the wide ones above them cover fork zones of co-dominant
// stems, junctions and leafy clusters. (Pooling moved DBH on aRchi's Tree_1
// from its fits' 55 cm to 64 cm, on AdTree's tree33 from 36 cm to 57 cm.)
void NonIncreasing(std::vector<double>* v) {
  for (size_t i = 1; i < v->size(); ++i) {
    (*v)[i] = std::min((*v)[i], (*v)[i - 1]);
  }
}

// The skeleton under construction: one node per kept level-set cluster.
struct Tree {
  std::vector<Eigen::Vector3d> position;
  std::vector<int> parent;
  std::vector<std::vector<int>> children;
  std::vector<std::vector<int>> points;  // cloud indices of the cluster
};

}  // namespace

bool CloudSkeletonOptions::IsValid(std::string* error) const {
  auto bad = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (neighbours < 3 || neighbours > 64) {
    return bad("neighbours = " + std::to_string(neighbours) +
               ": expected 3 to 64");
  }
  if (!(bin_width >= 0) || !std::isfinite(bin_width)) {
    return bad("bin_width = " + Num(bin_width) + ": expected >= 0 m");
  }
  if (!(max_gap >= 0) || !std::isfinite(max_gap)) {
    return bad("max_gap = " + Num(max_gap) + ": expected >= 0 m");
  }
  if (!(min_branch_length >= 0) || !std::isfinite(min_branch_length)) {
    return bad("min_branch_length = " + Num(min_branch_length) +
               ": expected >= 0 m");
  }
  if (!(max_dropped_fraction >= 0 && max_dropped_fraction < 1)) {
    return bad("max_dropped_fraction = " + Num(max_dropped_fraction) +
               ": expected in [0, 1)");
  }
  if (has_base && !base.allFinite()) return bad("base: not finite");
  if (max_points < kMinPoints) {
    return bad("max_points = " + std::to_string(max_points) +
               ": expected >= " + std::to_string(kMinPoints));
  }
  return true;
}

std::string CloudSkeletonSummary::BriefReport() const {
  std::ostringstream s;
  s << used_points << " of " << input_points << " points";
  if (dropped_points > 0) s << " (" << dropped_points << " dropped)";
  if (bridged_parts > 0) s << ", " << bridged_parts << " gaps bridged";
  s << "; spacing " << Num(point_spacing) << " m, bin " << Num(bin_width)
    << " m";
  if (fine_bin_points > 0) {
    s << " (" << Num(kFineBin * bin_width) << " m on " << fine_bin_points
      << " string points)";
  }
  s << "; " << nodes << " nodes, " << tips << " tips, " << pruned_branches
    << " side branches pruned; radii: " << radius_fits_reliable << " of "
    << radius_fits << " fits reliable, prior r = " << Num(taper_a) << " W^"
    << Num(taper_b) << "; " << Num(seconds) << " s";
  return s.str();
}

Status SkeletonFromCloud(const PointCloud& cloud,
                         const CloudSkeletonOptions& options,
                         PlantGraph* graph,
                         CloudSkeletonSummary* summary_out) {
  const auto start = std::chrono::steady_clock::now();
  constexpr char kWhere[] = "cloud skeleton: ";
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidInput(kWhere + error);
  CloudSkeletonSummary summary;
  const int n = cloud.size();
  summary.input_points = n;
  if (n == 0) return Status::InvalidInput("the point cloud is empty");
  if (n > options.max_points) {
    return Status::InvalidInput("the cloud has " + std::to_string(n) +
                                " points, more than max_points = " +
                                std::to_string(options.max_points));
  }
  for (int i = 0; i < n; ++i) {
    if (!cloud.positions[i].allFinite()) {
      return Status::InvalidInput("point " + std::to_string(i) +
                                  " has a non-finite coordinate (NaN or "
                                  "infinity); clean the cloud first");
    }
  }
  if (n < kMinPoints) {
    return Status::InvalidInput("the cloud has only " + std::to_string(n) +
                                " point" + (n == 1 ? "" : "s") +
                                "; a skeleton needs at least " +
                                std::to_string(kMinPoints));
  }
  Eigen::Vector3d lo, hi;
  cloud.Bounds(&lo, &hi);
  const double extent = (hi - lo).maxCoeff();
  if (!(extent > 0)) {
    return Status::InvalidInput("all points of the cloud coincide");
  }
  if (lo.cwiseAbs().maxCoeff() > kGeoreferencedBeyond ||
      hi.cwiseAbs().maxCoeff() > kGeoreferencedBeyond) {
    summary.recentred = true;
    const Eigen::Vector3d c = 0.5 * (lo + hi);
    summary.origin = Eigen::Vector3d(std::round(c.x()), std::round(c.y()),
                                     std::floor(lo.z()));
  }
  // Work in float relative to the lower corner (sub-micrometre for a 25 m
  // tree); add `shift` back at the end.
  const Eigen::Vector3d shift = lo;
  std::vector<Eigen::Vector3f> pts(n);
  for (int i = 0; i < n; ++i)
    pts[i] = (cloud.positions[i] - shift).cast<float>();

  // Flatness: a plant is not a plane (nor a line of coincident scan rows).
  {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& p : pts) mean += p.cast<double>();
    mean /= n;
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& p : pts) {
      const Eigen::Vector3d d = p.cast<double>() - mean;
      cov += d * d.transpose();
    }
    cov /= n;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    const Eigen::Vector3d ev = eig.eigenvalues().cwiseMax(0.0);
    if (std::sqrt(ev(0)) < 1e-4 * std::sqrt(ev(2)) &&
        std::sqrt(ev(1)) > 1e-2 * std::sqrt(ev(2))) {
      return Status::InvalidInput(
          "the points lie on a plane (thickness " + Num(std::sqrt(ev(0))) +
          " m over " + Num(std::sqrt(ev(2))) +
          " m): not a plant; is this a ground or a wall scan?");
    }
  }
  Report(options, 0.05, "neighbour graph");

  // k nearest neighbours (the first is the point itself or a duplicate).
  const int k = std::min(options.neighbours + 1, n);
  std::vector<int> knn;
  std::vector<float> knn_d2;
  {
    FlannIndex tree(pts);
    tree.Knn(pts, k, &knn, &knn_d2);
  }
  {
    std::vector<double> nearest;
    nearest.reserve(n);
    for (int i = 0; i < n; ++i) {
      for (int j = 1; j < k; ++j) {
        if (knn_d2[i * k + j] > 0) {
          nearest.push_back(std::sqrt(knn_d2[i * k + j]));
          break;
        }
      }
    }
    summary.point_spacing = Median(nearest);
  }
  const double s = summary.point_spacing;
  if (!(s > 0)) return Status::InvalidInput("all points of the cloud coincide");
  const double w = options.bin_width > 0 ? options.bin_width
                                         : std::max(5.0 * s, extent / 125);
  // Occlusion gaps of a single scan (a branch in front of the trunk) are a
  // few percent of the plant's size whatever the point density, so the bound
  // follows the extent too, not only the bin width (which shrinks with
  // spacing).
  const double gap =
      options.max_gap > 0 ? options.max_gap : std::max(3.0 * w, extent / 40);
  const double min_branch = options.min_branch_length > 0
                                ? options.min_branch_length
                                : kMinBranchBins * w;
  summary.bin_width = w;
  summary.max_gap = gap;
  summary.min_branch_length = min_branch;

  std::vector<Edge> edges;
  edges.reserve(static_cast<size_t>(n) * (k - 1));
  UnionFind uf(n);
  const float gap2 = static_cast<float>(gap * gap);
  for (int i = 0; i < n; ++i) {
    for (int j = 1; j < k; ++j) {
      const int t = knn[i * k + j];
      if (t < 0 || t == i || knn_d2[i * k + j] > gap2) continue;
      // Keep one copy of a mutual pair.
      if (t < i) {
        bool mutual = false;
        for (int m = 1; m < k; ++m) mutual |= knn[t * k + m] == i;
        if (mutual) continue;
      }
      edges.push_back({i, t, std::sqrt(knn_d2[i * k + j])});
      uf.Unite(i, t);
    }
  }
  // Per-point statistics for the local bin: isolated (no neighbour within
  // kIsolatedBeyond s) and the k-th neighbour's distance in spacings.
  std::vector<float> isolated(n, 0.f), kth(n, 0.f);
  const bool adaptive = options.bin_width <= 0;
  if (adaptive) {
    const float iso2 =
        static_cast<float>(kIsolatedBeyond * kIsolatedBeyond * s * s);
    for (int i = 0; i < n; ++i) {
      float d1 = std::numeric_limits<float>::infinity();
      for (int j = 1; j < k; ++j) {
        if (knn_d2[i * k + j] > 0) {
          d1 = knn_d2[i * k + j];
          break;
        }
      }
      isolated[i] = d1 > iso2 ? 1.f : 0.f;
      kth[i] = static_cast<float>(std::sqrt(knn_d2[i * k + k - 1]) / s);
    }
  }
  std::vector<int>().swap(knn);
  std::vector<float>().swap(knn_d2);
  Report(options, 0.35, "bridging gaps");
  summary.bridged_parts = BridgeParts(pts, gap, w / 4, &uf, &edges);

  int main_root = uf.Find(0);
  for (int i = 0; i < n; ++i) {
    if (uf.Size(i) > uf.Size(main_root)) main_root = uf.Find(i);
  }
  const int main_size = uf.Size(main_root);
  const int dropped = n - main_size;
  if (dropped > options.max_dropped_fraction * n) {
    int second = 0;
    for (int i = 0; i < n; ++i) {
      if (uf.Find(i) != main_root) second = std::max(second, uf.Size(i));
    }
    return Status::InvalidInput(
        "the cloud holds separate parts more than max_gap = " + Num(gap) +
        " m apart: the largest has " + std::to_string(main_size) +
        " points, the next " + std::to_string(second) +
        " (two plants? segment the cloud into single plants, or raise "
        "max_gap)");
  }
  summary.dropped_points = dropped;
  Graph g = BuildGraph(n, edges);
  std::vector<Edge>().swap(edges);

  // Local bin width of every point (see kFineBin); from here on the graph's
  // edge lengths are in local bins (each edge divided by the mean bin of its
  // two points).
  std::vector<float> wloc(n, static_cast<float>(w));
  if (adaptive) {
    for (int round = 0; round < kSmoothRounds; ++round) {
      std::vector<float> iso_next(n), kth_next(n);
      for (int i = 0; i < n; ++i) {
        float a = isolated[i], b = kth[i];
        for (int e = g.offsets[i]; e < g.offsets[i + 1]; ++e) {
          a += isolated[g.targets[e]];
          b += kth[g.targets[e]];
        }
        const float m = 1.f + (g.offsets[i + 1] - g.offsets[i]);
        iso_next[i] = a / m;
        kth_next[i] = b / m;
      }
      isolated.swap(iso_next);
      kth.swap(kth_next);
    }
    for (int i = 0; i < n; ++i) {
      if (isolated[i] <= kMaxIsolatedFraction && kth[i] >= kStringBeyond) {
        wloc[i] = static_cast<float>(kFineBin * w);
        ++summary.fine_bin_points;
      }
    }
  }
  std::vector<float>().swap(isolated);
  std::vector<float>().swap(kth);
  for (int i = 0; i < n; ++i) {
    for (int e = g.offsets[i]; e < g.offsets[i + 1]; ++e) {
      g.lengths[e] *= 2.f / (wloc[i] + wloc[g.targets[e]]);
    }
  }

  // Base: the largest connected cluster of the lowest slab, or near `base`.
  std::vector<int> sources;
  if (options.has_base) {
    const Eigen::Vector3f b = (options.base - shift).cast<float>();
    int nearest = -1;
    for (int i = 0; i < n; ++i) {
      if (uf.Find(i) != main_root) continue;
      const float d = (pts[i] - b).norm();
      if (d <= w) sources.push_back(i);
      if (nearest < 0 || d < (pts[nearest] - b).norm()) nearest = i;
    }
    if (sources.empty()) sources.push_back(nearest);
  } else {
    float zmin = std::numeric_limits<float>::infinity();
    for (int i = 0; i < n; ++i) {
      if (uf.Find(i) == main_root) zmin = std::min(zmin, pts[i].z());
    }
    const float top = zmin + static_cast<float>(w);
    UnionFind slab(n);
    for (int i = 0; i < n; ++i) {
      if (pts[i].z() > top || uf.Find(i) != main_root) continue;
      for (int e = g.offsets[i]; e < g.offsets[i + 1]; ++e) {
        if (pts[g.targets[e]].z() <= top) slab.Unite(i, g.targets[e]);
      }
    }
    int best = -1;
    for (int i = 0; i < n; ++i) {
      if (pts[i].z() > top || uf.Find(i) != main_root) continue;
      if (best < 0 || slab.Size(i) > slab.Size(best)) best = i;
    }
    for (int i = 0; i < n; ++i) {
      if (pts[i].z() <= top && uf.Find(i) == main_root &&
          slab.Find(i) == slab.Find(best)) {
        sources.push_back(i);
      }
    }
  }
  Report(options, 0.45, "geodesic distances");
  std::vector<float> geo;
  std::vector<int> pred;
  ShortestPaths(g, sources, &geo, &pred);

  // Level sets split into connected clusters.
  Report(options, 0.6, "level sets");
  std::vector<int> bin(n, -1);
  for (int i = 0; i < n; ++i) {
    if (std::isfinite(geo[i])) {
      bin[i] = static_cast<int>(geo[i]);  // in local bins
      ++summary.used_points;
    }
  }
  UnionFind level(n);
  for (int i = 0; i < n; ++i) {
    if (bin[i] < 0) continue;
    for (int e = g.offsets[i]; e < g.offsets[i + 1]; ++e) {
      if (bin[g.targets[e]] == bin[i]) level.Unite(i, g.targets[e]);
    }
  }
  std::vector<int> cluster_of(n, -1);
  std::vector<int> cluster_bin;
  std::vector<int> cluster_entry;  // point of least geodesic distance
  std::vector<std::vector<int>> members;
  for (int i = 0; i < n; ++i) {
    if (bin[i] < 0) continue;
    const int r = level.Find(i);
    if (cluster_of[r] < 0) {
      cluster_of[r] = static_cast<int>(members.size());
      members.emplace_back();
      cluster_bin.push_back(bin[i]);
      cluster_entry.push_back(i);
    }
    const int c = cluster_of[r];
    cluster_of[i] = c;
    members[c].push_back(i);
    if (geo[i] < geo[cluster_entry[c]]) cluster_entry[c] = i;
  }
  // The mean local bin of a cluster's points (the scale its splits and its
  // pruning use).
  const auto mean_bin = [&](int c) {
    double sum = 0.0;
    for (int i : members[c]) sum += wloc[i];
    return sum / static_cast<double>(members[c].size());
  };
  // A level-set component may span a whole leafy crown (the geodesic level
  // set of a dense foliage shell is one connected band), and its centroid
  // then lies in the air: every child joined it by a long straight chord.
  // Split it by the shortest-path tree: the points of a bin that feed the
  // next bin directly are seeds, labelled by the node they feed, and a
  // geodesic Voronoi partition inside the component grows from them. Labels
  // whose seed sets come within kStemGap bins (single linkage) form one
  // part: a stem section is never split when it feeds one child, however
  // thick, and below a fork or a side branch the seed sets meet within a
  // bin or two. Only a part reaching beyond kBandRadius bins from its
  // centroid, wider than a stem section, is a band: it is cut where its
  // seed sets are more than kSplitGap apart, and each piece becomes a node
  // at the centroid of its cells. (Linkage at 2 bins alone chained AdTree
  // Lille_2's crown back into parts of 1,163 points across 16 bins;
  // linkage at 0.5-1 bin alone split bark junctions of the synthetic tree
  // into 3-5 extra branches.) Bins are done from the top, so a band's split
  // carries down through the bins below it.
  {
    const int nc = static_cast<int>(members.size());
    std::vector<int> group_of(cluster_of);
    std::vector<std::vector<std::pair<int, int>>> feeds(nc);  // (p, q)
    for (int q = 0; q < n; ++q) {
      const int p = pred[q];
      if (p >= 0 && bin[q] >= 0 && bin[p] == bin[q] - 1) {
        feeds[cluster_of[p]].push_back({p, q});
      }
    }
    std::vector<int> by_bin(nc);
    std::iota(by_bin.begin(), by_bin.end(), 0);
    std::stable_sort(by_bin.begin(), by_bin.end(), [&](int a, int b) {
      return cluster_bin[a] > cluster_bin[b];
    });
    // Geodesic distances inside a component are in local bins.
    const float join = static_cast<float>(kSplitGap);
    const float join_coarse = static_cast<float>(kStemGap);
    std::vector<float> dist(n, std::numeric_limits<float>::infinity());
    std::vector<int> lab(n, -1);
    int next_id = nc;
    using Item = std::pair<float, int>;
    for (int c : by_bin) {
      if (feeds[c].size() < 2) continue;
      std::vector<int> labels;
      for (const auto& [p, q] : feeds[c]) labels.push_back(group_of[q]);
      std::sort(labels.begin(), labels.end());
      labels.erase(std::unique(labels.begin(), labels.end()), labels.end());
      if (labels.size() < 2) continue;
      const double wc = mean_bin(c);
      const double band2 = kBandRadius * kBandRadius * wc * wc;
      const auto index = [&](int l) {
        return static_cast<int>(
            std::lower_bound(labels.begin(), labels.end(), l) - labels.begin());
      };
      UnionFind joined(static_cast<int>(labels.size()));
      UnionFind coarse(static_cast<int>(labels.size()));
      std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
      for (const auto& [p, q] : feeds[c]) {
        const int l = index(group_of[q]);
        if (lab[p] >= 0) {
          joined.Unite(lab[p], l);
          coarse.Unite(lab[p], l);
        } else {
          lab[p] = l;
          dist[p] = 0.f;
          heap.push({0.f, p});
        }
      }
      while (!heap.empty()) {
        const auto [d, i] = heap.top();
        heap.pop();
        if (d > dist[i]) continue;
        for (int e = g.offsets[i]; e < g.offsets[i + 1]; ++e) {
          const int j = g.targets[e];
          if (cluster_of[j] != c) continue;
          const float nd = d + g.lengths[e];
          if (nd < dist[j]) {
            dist[j] = nd;
            lab[j] = lab[i];
            heap.push({nd, j});
          }
        }
      }
      // Single linkage on the geodesic distance between seed sets: the
      // closest pair of seeds of two labels meets across the border of
      // their cells or of a cell between them, which is then closer still.
      for (int i : members[c]) {
        if (lab[i] < 0) continue;
        for (int e = g.offsets[i]; e < g.offsets[i + 1]; ++e) {
          const int j = g.targets[e];
          if (j < i || cluster_of[j] != c || lab[j] < 0 || lab[j] == lab[i]) {
            continue;
          }
          const float d = dist[i] + g.lengths[e] + dist[j];
          if (d <= join) joined.Unite(lab[i], lab[j]);
          if (d <= join_coarse) coarse.Unite(lab[i], lab[j]);
        }
      }
      // A stem-gap part that stays within kBandRadius of its centroid is a
      // stem section (or a small leafy lobe) and stays whole.
      {
        const int nl = static_cast<int>(labels.size());
        std::vector<Eigen::Vector3d> mid(nl, Eigen::Vector3d::Zero());
        std::vector<int> count(nl, 0);
        for (int i : members[c]) {
          if (lab[i] < 0) continue;
          const int r = coarse.Find(lab[i]);
          mid[r] += pts[i].cast<double>();
          ++count[r];
        }
        for (int l = 0; l < nl; ++l) {
          if (count[l] > 0) mid[l] /= count[l];
        }
        std::vector<double> reach2(nl, 0.0);
        for (int i : members[c]) {
          if (lab[i] < 0) continue;
          const int r = coarse.Find(lab[i]);
          reach2[r] = std::max(reach2[r],
                               (pts[i].cast<double>() - mid[r]).squaredNorm());
        }
        for (int l = 0; l < nl; ++l) {
          const int r = coarse.Find(l);
          if (reach2[r] <= band2) joined.Unite(l, r);
        }
      }
      // A part too small for a cylinder fit joins the neighbouring part it
      // meets across the shortest border path (sparse leaves at a band's
      // rim would otherwise each become a node).
      for (int round = 0; round < 4; ++round) {
        const int nl = static_cast<int>(labels.size());
        std::vector<int> count(nl, 0);
        for (int i : members[c]) {
          if (lab[i] >= 0) ++count[joined.Find(lab[i])];
        }
        std::vector<float> best(nl, std::numeric_limits<float>::infinity());
        std::vector<int> to(nl, -1);
        for (int i : members[c]) {
          if (lab[i] < 0) continue;
          const int a = joined.Find(lab[i]);
          if (count[a] >= kMinFitPoints) continue;
          for (int e = g.offsets[i]; e < g.offsets[i + 1]; ++e) {
            const int j = g.targets[e];
            if (cluster_of[j] != c || lab[j] < 0) continue;
            const int b = joined.Find(lab[j]);
            const float d = dist[i] + g.lengths[e] + dist[j];
            if (b != a && d < best[a]) {
              best[a] = d;
              to[a] = b;
            }
          }
        }
        bool merged = false;
        for (int l = 0; l < nl; ++l) {
          if (to[l] >= 0 && joined.Find(l) != joined.Find(to[l])) {
            joined.Unite(l, to[l]);
            merged = true;
          }
        }
        if (!merged) break;
      }
      // The part holding the component's entry keeps its id.
      const int entry_label = lab[cluster_entry[c]];
      if (entry_label < 0) continue;  // not reached; cannot happen
      std::vector<int> id_of(labels.size(), -1);
      int parts = 0;
      for (size_t l = 0; l < labels.size(); ++l) {
        const int r = joined.Find(static_cast<int>(l));
        if (id_of[r] >= 0) continue;
        ++parts;
        id_of[r] = r == joined.Find(entry_label) ? c : next_id++;
      }
      if (parts < 2) continue;
      for (int i : members[c]) {
        group_of[i] = lab[i] < 0 ? c : id_of[joined.Find(lab[i])];
      }
    }
    if (next_id > nc) {
      cluster_of.swap(group_of);
      std::vector<std::vector<int>> parts(next_id);
      for (int c = 0; c < nc; ++c) {
        for (int i : members[c]) parts[cluster_of[i]].push_back(i);
      }
      cluster_bin.resize(next_id);
      cluster_entry.assign(next_id, -1);
      for (int c = 0; c < next_id; ++c) {
        for (int i : parts[c]) {
          cluster_bin[c] = bin[i];
          if (cluster_entry[c] < 0 || geo[i] < geo[cluster_entry[c]]) {
            cluster_entry[c] = i;
          }
        }
      }
      members.swap(parts);
    }
  }
  const int nc = static_cast<int>(members.size());
  summary.clusters = nc;
  const int root_cluster = cluster_of[sources.front()];
  std::vector<int> cparent(nc, -1);
  for (int c = 0; c < nc; ++c) {
    if (c == root_cluster) continue;
    // A part of a split component hangs from the bin below, like any
    // cluster: its own entry's shortest path says where.
    int q = pred[cluster_entry[c]];
    while (q >= 0 && bin[q] == cluster_bin[c]) q = pred[q];
    cparent[c] = q >= 0 ? cluster_of[q] : root_cluster;
  }
  // Clusters in increasing bin order: parents come first.
  std::vector<int> order(nc);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return cluster_bin[a] < cluster_bin[b];
  });
  std::swap(order[0], *std::find(order.begin(), order.end(), root_cluster));
  std::stable_sort(order.begin() + 1, order.end(), [&](int a, int b) {
    return cluster_bin[a] < cluster_bin[b];
  });
  // Tiny clusters (stray points) hand their children to their parent.
  std::vector<char> kept(nc, 1);
  std::vector<int> kparent(nc, -1);
  for (int c : order) {
    if (c == root_cluster) continue;
    int p = cparent[c];
    kparent[c] = kept[p] ? p : kparent[p];
    if (static_cast<int>(members[c].size()) < kMinClusterPoints) kept[c] = 0;
  }
  std::vector<Eigen::Vector3d> centroid(nc, Eigen::Vector3d::Zero());
  for (int c = 0; c < nc; ++c) {
    for (int i : members[c]) centroid[c] += pts[i].cast<double>();
    centroid[c] /= static_cast<double>(members[c].size());
  }
  // Reach of every cluster beyond itself, then scale-aware pruning.
  Report(options, 0.7, "pruning");
  std::vector<std::vector<int>> kchildren(nc);
  for (int c : order) {
    if (kept[c] && c != root_cluster) kchildren[kparent[c]].push_back(c);
  }
  std::vector<double> reach(nc, 0.0);
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    const int c = *it;
    if (!kept[c] || c == root_cluster) continue;
    const int p = kparent[c];
    reach[p] =
        std::max(reach[p], reach[c] + (centroid[c] - centroid[p]).norm());
  }
  // A side branch is measured from the bark of its bearing cluster plus one
  // more radius, not from its centroid by a fixed length: a bump or a half
  // ring on a thick stem reaches about the stem's diameter from its axis
  // without being a branch, a twig on a thin branch is a branch well before
  // that. The radius is the median distance of the cluster's points to the
  // axis through its centroid, directed from its parent's centroid
  // (vertical at the root).
  const auto bark_radius = [&](int c) {
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
    if (c != root_cluster) {
      const Eigen::Vector3d v = centroid[c] - centroid[kparent[c]];
      if (v.norm() > 0) axis = v.normalized();
    }
    std::vector<double> d;
    d.reserve(members[c].size());
    for (int i : members[c]) {
      d.push_back((pts[i].cast<double>() - centroid[c]).cross(axis).norm());
    }
    return Median(d);
  };
  std::vector<char> alive(nc, 0);
  alive[root_cluster] = 1;
  for (int c : order) {
    if (!alive[c]) continue;
    const double bark = kchildren[c].size() > 1 ? bark_radius(c) : 0.0;
    int main_child = -1;
    double main_reach = -1;
    for (int ch : kchildren[c]) {
      const double r = reach[ch] + (centroid[ch] - centroid[c]).norm();
      if (r > main_reach) {
        main_reach = r;
        main_child = ch;
      }
    }
    for (int ch : kchildren[c]) {
      const double r = reach[ch] + (centroid[ch] - centroid[c]).norm();
      // The reach needed, in the side branch's own local bins.
      double need = min_branch;
      if (options.min_branch_length <= 0) need = kMinBranchBins * mean_bin(ch);
      if (ch == main_child || r - 2.0 * bark >= need) {
        alive[ch] = 1;
      } else {
        ++summary.pruned_branches;
      }
    }
  }

  // The tree of alive clusters, depth first with the longest child as the
  // successor (so an axis follows the most carried skeleton).
  Report(options, 0.75, "skeleton");
  Tree tree;
  std::vector<int> node_of(nc, -1);
  {
    std::vector<std::pair<int, int>> stack{{root_cluster, -1}};
    while (!stack.empty()) {
      const auto [c, parent] = stack.back();
      stack.pop_back();
      const int id = static_cast<int>(tree.position.size());
      node_of[c] = id;
      tree.position.push_back(centroid[c]);
      tree.parent.push_back(parent);
      tree.children.emplace_back();
      tree.points.push_back(members[c]);
      if (parent >= 0) tree.children[parent].push_back(id);
      std::vector<std::pair<double, int>> kids;
      for (int ch : kchildren[c]) {
        if (alive[ch]) {
          kids.push_back({reach[ch] + (centroid[ch] - centroid[c]).norm(), ch});
        }
      }
      // Ascending reach: the longest is pushed last, popped first.
      std::sort(kids.begin(), kids.end());
      for (const auto& kid : kids) stack.push_back({kid.second, id});
    }
  }
  const int nn = static_cast<int>(tree.position.size());
  // children[i].front() is the successor (the first popped child).
  // Root at the foot of the base cluster.
  {
    float zmin = std::numeric_limits<float>::infinity();
    for (int i : tree.points[0]) zmin = std::min(zmin, pts[i].z());
    if (!options.has_base) tree.position[0].z() = zmin;
  }
  // Light smoothing of axis interiors (level-set centroids zigzag by a
  // fraction of a bin).
  for (int iter = 0; iter < 2; ++iter) {
    std::vector<Eigen::Vector3d> next = tree.position;
    for (int i = 1; i < nn; ++i) {
      if (tree.children[i].size() != 1) continue;
      next[i] = 0.25 * tree.position[tree.parent[i]] + 0.5 * tree.position[i] +
                0.25 * tree.position[tree.children[i][0]];
    }
    tree.position.swap(next);
  }

  // A tip ends where its points end: the last level set's centroid lies
  // about half a bin inside the end of the twig, so every tip moves along
  // its last edge to the furthest of its cluster's points.
  for (int i = 1; i < nn; ++i) {
    if (!tree.children[i].empty()) continue;
    const Eigen::Vector3d d0 = tree.position[i] - tree.position[tree.parent[i]];
    if (!(d0.norm() > 0)) continue;
    const Eigen::Vector3d d = d0.normalized();
    double ext = 0.0;
    for (int q : tree.points[i]) {
      ext = std::max(ext, (pts[q].cast<double>() - tree.position[i]).dot(d));
    }
    tree.position[i] += ext * d;
  }

  // Radii.
  Report(options, 0.8, "radii");
  std::vector<double> carried(nn, 0.0);  // [m] skeleton length above a node
  for (int i = nn - 1; i > 0; --i) {
    carried[tree.parent[i]] +=
        carried[i] + (tree.position[i] - tree.position[tree.parent[i]]).norm();
  }
  std::vector<CylinderFit> fits(nn);
  std::vector<double> spread(nn, 0.0);
  for (int i = 0; i < nn; ++i) {
    std::vector<int> window = tree.points[i];
    const int succ = tree.children[i].empty() ? -1 : tree.children[i][0];
    const int par = tree.parent[i];
    if (succ >= 0) {
      window.insert(window.end(), tree.points[succ].begin(),
                    tree.points[succ].end());
    }
    if (par >= 0 && tree.children[par][0] == i) {
      window.insert(window.end(), tree.points[par].begin(),
                    tree.points[par].end());
    }
    const int stride =
        std::max(1, static_cast<int>(window.size()) / kMaxFitPoints);
    std::vector<Eigen::Vector3d> wp;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (size_t m = 0; m < window.size(); m += stride) {
      wp.push_back(pts[window[m]].cast<double>());
      centre += wp.back();
    }
    centre /= static_cast<double>(wp.size());
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d a = par >= 0 ? tree.position[par] : tree.position[i];
    const Eigen::Vector3d b =
        succ >= 0 ? tree.position[succ] : tree.position[i];
    if ((b - a).norm() > 1e-9) axis = (b - a).normalized();
    std::vector<double> perp;
    for (const auto& p : wp) perp.push_back((p - centre).cross(axis).norm());
    spread[i] = Median(perp);
    if (options.fit_radii) {
      ++summary.radius_fits;
      fits[i] = FitCylinder(wp, centre, axis, s);
    }
    if (options.progress && i % 256 == 0) {
      Report(options, 0.8 + 0.18 * i / nn, "radii");
    }
  }
  // Pipe-model prior r = a W^b through the reliable fits (least squares in
  // log-log, two rounds of outlier trimming).
  std::vector<double> lw(nn), lr(nn);
  std::vector<int> use;
  for (int i = 0; i < nn; ++i) {
    lw[i] = std::log(carried[i] + w);
    if (fits[i].reliable) {
      lr[i] = std::log(fits[i].radius);
      use.push_back(i);
    }
  }
  double b_exp = 0.5, log_a = 0.0;
  bool have_prior = false;
  for (int round = 0; round < 3 && use.size() >= 6; ++round) {
    double mx = 0, my = 0;
    for (int i : use) {
      mx += lw[i];
      my += lr[i];
    }
    mx /= use.size();
    my /= use.size();
    double sxx = 0, sxy = 0;
    for (int i : use) {
      sxx += (lw[i] - mx) * (lw[i] - mx);
      sxy += (lw[i] - mx) * (lr[i] - my);
    }
    b_exp = sxx > 0.25 * use.size() ? std::clamp(sxy / sxx, 0.35, 0.75) : 0.5;
    // Scale from the fits that carry the most skeleton (stem, main
    // branches): weighted median, weight W, so many poorly resolved twig fits
    // cannot inflate the whole tree.
    std::vector<std::pair<double, double>> la;
    double total = 0;
    for (int i : use) {
      la.push_back({lr[i] - b_exp * lw[i], std::exp(lw[i])});
      total += la.back().second;
    }
    std::sort(la.begin(), la.end());
    double acc = 0;
    for (const auto& v : la) {
      acc += v.second;
      log_a = v.first;
      if (acc >= 0.5 * total) break;
    }
    have_prior = true;
    std::vector<double> res;
    for (int i : use) res.push_back(std::abs(lr[i] - log_a - b_exp * lw[i]));
    const double mad = Median(res);
    std::vector<int> next;
    for (int i : use) {
      if (std::abs(lr[i] - log_a - b_exp * lw[i]) <= 3.0 * mad + 1e-9) {
        next.push_back(i);
      }
    }
    use.swap(next);
  }
  if (!have_prior) {
    // Few fits: scale the square-root pipe model by the reliable fits, else
    // by the base cluster's spread.
    std::vector<double> la;
    for (int i : use) la.push_back(lr[i] - b_exp * lw[i]);
    if (la.empty()) {
      la.push_back(std::log(std::max(spread[0], 0.5 * s)) - b_exp * lw[0]);
    }
    log_a = Median(la);
  }
  summary.taper_a = std::exp(log_a);
  summary.taper_b = b_exp;
  std::vector<double> radius(nn);
  for (int i = 0; i < nn; ++i) {
    const double prior = std::exp(log_a + b_exp * lw[i]);
    const bool use_fit = fits[i].reliable && fits[i].radius <= 2.0 * prior &&
                         fits[i].radius >= 0.33 * prior;
    radius[i] = use_fit ? fits[i].radius : prior;
    summary.radius_fits_reliable += use_fit;
  }
  // Non-increasing toward the tips: along each axis a running median of 5
  // (an isolated bad fit must not lift a whole stem), then capped by the
  // narrowest node below (nor a run of wide fits at a fork the stem below
  // it); a branch never thicker than its bearing node.
  std::vector<char> done(nn, 0);
  for (int i = 0; i < nn; ++i) {
    if (done[i]) continue;
    std::vector<int> axis_nodes;
    for (int j = i; j >= 0;
         j = tree.children[j].empty() ? -1 : tree.children[j][0]) {
      axis_nodes.push_back(j);
      done[j] = 1;
    }
    std::vector<double> r;
    for (size_t m = 0; m < axis_nodes.size(); ++m) {
      std::vector<double> around;
      for (size_t q = m >= 2 ? m - 2 : 0;
           q < std::min(axis_nodes.size(), m + 3); ++q) {
        around.push_back(radius[axis_nodes[q]]);
      }
      r.push_back(Median(around));
    }
    NonIncreasing(&r);
    for (size_t m = 0; m < axis_nodes.size(); ++m) radius[axis_nodes[m]] = r[m];
  }
  for (int i = 1; i < nn; ++i) {
    radius[i] = std::min(radius[i], radius[tree.parent[i]]);
  }

  // PlantGraph: depth-first ids are already topological.
  PlantGraph out;
  std::vector<int> order_of(nn, 0);
  const auto type_of = [](int o) {
    return o == 0   ? BranchType::kTrunk
           : o == 1 ? BranchType::kMainBranch
                    : BranchType::kLateralBranch;
  };
  const Eigen::Vector3d to_output = shift - summary.origin;
  for (int i = 0; i < nn; ++i) {
    const Eigen::Vector3d p = tree.position[i] + to_output;
    const double r = std::max(radius[i], 1e-6);
    if (i == 0) {
      out.AddRoot(p, r, BranchType::kTrunk);
      continue;
    }
    const int par = tree.parent[i];
    const bool succ = tree.children[par][0] == i;
    order_of[i] = order_of[par] + (succ ? 0 : 1);
    out.AddNode(par, succ ? EdgeType::kSuccessor : EdgeType::kBranch, p, r,
                type_of(order_of[i]));
  }
  if (summary.recentred) {
    char buf[96];
    std::snprintf(buf, sizeof(buf), "%.3f %.3f %.3f", summary.origin.x(),
                  summary.origin.y(), summary.origin.z());
    out.mutable_node(0).features["local_origin_m"] = buf;
  }
  summary.nodes = nn;
  for (int i = 0; i < nn; ++i) summary.tips += tree.children[i].empty();
  summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  Report(options, 1.0, "done");
  *graph = std::move(out);
  if (summary_out) *summary_out = summary;
  return Status::Ok();
}

}  // namespace plantkit
