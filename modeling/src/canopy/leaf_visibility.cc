#include "plantkit/modeling/canopy/leaf_visibility.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Min_circle_2.h>
#include <CGAL/Min_circle_2_traits_2.h>
#include <CGAL/Random.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <utility>

namespace plantkit {
namespace {

constexpr double kPi = 3.14159265358979323846;

[[noreturn]] void Fail(const std::string& what) {
  throw std::invalid_argument("ERROR (OptimizeLeafVisibility): " + what);
}

void CheckInputs(const std::vector<Eigen::Vector3d>& skeleton_points,
                 const std::vector<VisibilityLeaf>& leaves,
                 const LeafVisibilityOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) Fail(error);
  for (size_t i = 0; i < skeleton_points.size(); ++i) {
    if (!skeleton_points[i].allFinite()) {
      Fail("skeleton point " + std::to_string(i) + " is not finite");
    }
  }
  for (size_t i = 0; i < leaves.size(); ++i) {
    const VisibilityLeaf& leaf = leaves[i];
    const std::string name = "leaf " + std::to_string(i);
    if (leaf.shape == nullptr) Fail(name + ": shape is null");
    if (!leaf.insertion.allFinite() || !leaf.centre_local.allFinite() ||
        !leaf.orientation.coeffs().allFinite() ||
        !(leaf.orientation.norm() > 1e-9)) {
      Fail(name + ": insertion, centre_local or orientation is not finite");
    }
    const TriangleMesh& mesh = *leaf.shape;
    if (mesh.indices.size() % 3 != 0) {
      Fail(name + ": shape indices are not a multiple of 3");
    }
    for (std::uint32_t index : mesh.indices) {
      if (index >= mesh.positions.size()) {
        Fail(name + ": shape index " + std::to_string(index) +
             " out of range (" + std::to_string(mesh.positions.size()) +
             " vertices)");
      }
    }
    for (const Eigen::Vector3f& p : mesh.positions) {
      if (!p.allFinite()) Fail(name + ": shape vertex is not finite");
    }
  }
}

// The leaves at given orientations as one triangle set, group = leaf index.
struct LeafSoup {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<std::uint32_t> indices;
  std::vector<int> groups;
};

LeafSoup MakeSoup(const std::vector<VisibilityLeaf>& leaves,
                  const std::vector<Eigen::Quaterniond>& orientations) {
  LeafSoup soup;
  for (size_t i = 0; i < leaves.size(); ++i) {
    const TriangleMesh& mesh = *leaves[i].shape;
    const Eigen::Matrix3d r = orientations[i].toRotationMatrix();
    const std::uint32_t base = static_cast<std::uint32_t>(soup.vertices.size());
    for (const Eigen::Vector3f& p : mesh.positions) {
      soup.vertices.push_back(
          (leaves[i].insertion + r * p.cast<double>()).cast<float>());
    }
    for (std::uint32_t index : mesh.indices)
      soup.indices.push_back(base + index);
    soup.groups.insert(soup.groups.end(), mesh.indices.size() / 3,
                       static_cast<int>(i));
  }
  return soup;
}

Eigen::Vector3d Centre(const VisibilityLeaf& leaf,
                       const Eigen::Quaterniond& orientation) {
  return leaf.insertion + orientation * leaf.centre_local;
}

// Visibility of a leaf centre; with `must_exceed` >= 0 the count stops as
// soon as it can no longer exceed that value (the greedy pass only keeps
// strict gains), returning something <= must_exceed. *segments counts the
// queries made.
int OwnVisibility(const RayQuery& query,
                  const Eigen::Vector3d& centre,
                  int group,
                  const VisibilityHemisphere& hemisphere,
                  int must_exceed,
                  long* segments) {
  const int n = static_cast<int>(hemisphere.triangle_centres.size());
  int visible = 0;
  for (int t = 0; t < n; ++t) {
    if (must_exceed >= 0 && visible + (n - t) <= must_exceed) {
      *segments += t;
      return visible;
    }
    if (!query.SegmentOccluded(centre, hemisphere.triangle_centres[t], group)) {
      ++visible;
    }
  }
  *segments += n;
  return visible;
}

// The visibility of every leaf at `orientations`; the query built for them
// goes to *query_out (when not null), so a configuration that is kept is
// not built again for the next pass.
std::vector<int> CountAt(const std::vector<VisibilityLeaf>& leaves,
                         const std::vector<Eigen::Quaterniond>& orientations,
                         const VisibilityHemisphere& hemisphere,
                         const RayQuery::Options& query_options,
                         long* segments,
                         RayQuery* query_out = nullptr) {
  const LeafSoup soup = MakeSoup(leaves, orientations);
  RayQuery query(soup.vertices, soup.indices, soup.groups, query_options);
  std::vector<int> counts(leaves.size());
  for (size_t i = 0; i < leaves.size(); ++i) {
    counts[i] = OwnVisibility(query, Centre(leaves[i], orientations[i]),
                              static_cast<int>(i), hemisphere, -1, segments);
  }
  if (query_out) *query_out = std::move(query);
  return counts;
}

long Sum(const std::vector<int>& counts) {
  long total = 0;
  for (int c : counts) total += c;
  return total;
}

// Upper half of an octahedron, each triangle split in 4 `subdivisions` times,
// vertices on the unit sphere (shared midpoints, so the mesh stays closed).
void UnitHemisphere(int subdivisions,
                    std::vector<Eigen::Vector3d>* vertices,
                    std::vector<Eigen::Vector3i>* triangles) {
  *vertices = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
               -Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitY(),
               Eigen::Vector3d::UnitZ()};
  *triangles = {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> midpoints;
    const auto midpoint = [&](int a, int b) {
      const std::pair<int, int> key(std::min(a, b), std::max(a, b));
      const auto found = midpoints.find(key);
      if (found != midpoints.end()) return found->second;
      vertices->push_back(((*vertices)[a] + (*vertices)[b]).normalized());
      const int index = static_cast<int>(vertices->size()) - 1;
      midpoints.emplace(key, index);
      return index;
    };
    std::vector<Eigen::Vector3i> finer;
    finer.reserve(triangles->size() * 4);
    for (const Eigen::Vector3i& t : *triangles) {
      const int ab = midpoint(t[0], t[1]);
      const int bc = midpoint(t[1], t[2]);
      const int ca = midpoint(t[2], t[0]);
      finer.emplace_back(t[0], ab, ca);
      finer.emplace_back(ab, t[1], bc);
      finer.emplace_back(ca, bc, t[2]);
      finer.emplace_back(ab, bc, ca);
    }
    *triangles = std::move(finer);
  }
}

// CGAL's Min_circle_2 (Welzl's randomized algorithm, fixed seed) on the
// ground projection.
void MinEnclosingCircle(const std::vector<Eigen::Vector2d>& points,
                        Eigen::Vector2d* centre,
                        double* radius) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Traits = CGAL::Min_circle_2_traits_2<Kernel>;
  using MinCircle = CGAL::Min_circle_2<Traits>;
  std::vector<Kernel::Point_2> cgal_points;
  cgal_points.reserve(points.size());
  for (const Eigen::Vector2d& p : points) {
    cgal_points.emplace_back(p.x(), p.y());
  }
  CGAL::Random random(0);
  const MinCircle circle(cgal_points.begin(), cgal_points.end(), true, random);
  const Kernel::Point_2 c = circle.circle().center();
  *centre = Eigen::Vector2d(CGAL::to_double(c.x()), CGAL::to_double(c.y()));
  *radius = std::sqrt(
      std::max(0.0, CGAL::to_double(circle.circle().squared_radius())));
}

}  // namespace

bool LeafVisibilityOptions::IsValid(std::string* error) const {
  const auto fail = [&](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (hemisphere_subdivisions < 0 || hemisphere_subdivisions > 6) {
    return fail("hemisphere_subdivisions must be in 0..6, got " +
                std::to_string(hemisphere_subdivisions));
  }
  if (!(hemisphere_radius_factor > 1.0) ||
      !std::isfinite(hemisphere_radius_factor)) {
    return fail("hemisphere_radius_factor must be a finite number > 1");
  }
  for (double a : candidate_angles_deg) {
    if (!std::isfinite(a) || a == 0.0 || std::abs(a) > 180.0) {
      return fail(
          "candidate_angles_deg must be non-zero angles with |a| <= 180");
    }
  }
  if (!(max_rotation_deg >= 0.0) || max_rotation_deg > 180.0) {
    return fail("max_rotation_deg must be in [0, 180]");
  }
  if (max_passes < 0 || max_passes > 1000) {
    return fail("max_passes must be in 0..1000");
  }
  if (build_threads < 0 || build_threads > 1024) {
    return fail("build_threads must be in 0..1024");
  }
  return true;
}

std::string LeafVisibilitySummary::BriefReport() const {
  char line[320];
  std::snprintf(line, sizeof(line),
                "leaf visibility: %zu leaves (%d optimized, %d moved), "
                "hemisphere %d triangles r=%.3g m, total %ld -> %ld, "
                "%d passes, %ld segments (%s), %.3f s",
                before.size(), leaves_optimized, leaves_moved,
                hemisphere_triangles, hemisphere_radius, total_before,
                total_after, passes, segments_tested, ToString(engine),
                seconds);
  return line;
}

VisibilityHemisphere MakeVisibilityHemisphere(
    const std::vector<Eigen::Vector3d>& skeleton_points,
    const std::vector<VisibilityLeaf>& leaves,
    const LeafVisibilityOptions& options) {
  CheckInputs(skeleton_points, leaves, options);
  // Every leaf vertex in world space: the stand-in skeleton when none is
  // given, and what the hemisphere must enclose.
  std::vector<Eigen::Vector3d> leaf_points;
  for (const VisibilityLeaf& leaf : leaves) {
    for (const Eigen::Vector3f& p : leaf.shape->positions) {
      leaf_points.push_back(leaf.insertion +
                            leaf.orientation.normalized() * p.cast<double>());
    }
    leaf_points.push_back(Centre(leaf, leaf.orientation.normalized()));
  }
  const std::vector<Eigen::Vector3d>& base =
      skeleton_points.empty() ? leaf_points : skeleton_points;
  VisibilityHemisphere h;
  if (base.empty()) return h;
  std::vector<Eigen::Vector2d> ground;
  ground.reserve(base.size());
  double z_min = base.front().z();
  for (const Eigen::Vector3d& p : base) {
    ground.emplace_back(p.x(), p.y());
    z_min = std::min(z_min, p.z());
  }
  Eigen::Vector2d c;
  MinEnclosingCircle(ground, &c, &h.enclosing_circle_radius);
  h.centre = Eigen::Vector3d(c.x(), c.y(), z_min);
  h.radius = options.hemisphere_radius_factor * h.enclosing_circle_radius;
  // A plant narrower than it is tall (a single upright shoot) can reach out
  // of 10 circle radii: the sky must stay outside the crown.
  double farthest = 0.0;
  for (const Eigen::Vector3d& p : leaf_points) {
    farthest = std::max(farthest, (p - h.centre).norm());
  }
  for (const Eigen::Vector3d& p : skeleton_points) {
    farthest = std::max(farthest, (p - h.centre).norm());
  }
  if (h.radius < 1.5 * farthest) {
    h.radius = 1.5 * farthest;
    h.radius_enlarged = true;
  }
  if (!(h.radius > 0.0)) h.radius = 1.0;  // a single point: any sky will do
  UnitHemisphere(options.hemisphere_subdivisions, &h.vertices, &h.triangles);
  for (Eigen::Vector3d& v : h.vertices) v = h.centre + h.radius * v;
  // Lowest triangles first: they are the ones other leaves hide, so the
  // greedy pass's early exit on a hopeless candidate comes sooner.
  std::stable_sort(h.triangles.begin(), h.triangles.end(),
                   [&](const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
                     const auto z = [&](const Eigen::Vector3i& t) {
                       return h.vertices[t[0]].z() + h.vertices[t[1]].z() +
                              h.vertices[t[2]].z();
                     };
                     return z(a) < z(b);
                   });
  h.triangle_centres.reserve(h.triangles.size());
  for (const Eigen::Vector3i& t : h.triangles) {
    h.triangle_centres.push_back(
        (h.vertices[t[0]] + h.vertices[t[1]] + h.vertices[t[2]]) / 3.0);
  }
  return h;
}

std::vector<int> CountLeafVisibility(const std::vector<VisibilityLeaf>& leaves,
                                     const VisibilityHemisphere& hemisphere,
                                     RayEngine engine) {
  CheckInputs({}, leaves, LeafVisibilityOptions());
  std::vector<Eigen::Quaterniond> orientations;
  for (const VisibilityLeaf& leaf : leaves) {
    orientations.push_back(leaf.orientation.normalized());
  }
  RayQuery::Options query_options;
  query_options.engine = engine;
  query_options.build_threads = 1;
  long segments = 0;
  return CountAt(leaves, orientations, hemisphere, query_options, &segments);
}

namespace {

// OptimizeLeafVisibility's work; throws std::invalid_argument (before any
// leaf is written) on bad options or leaves.
LeafVisibilitySummary GreedyVisibilityPasses(
    const std::vector<Eigen::Vector3d>& skeleton_points,
    const LeafVisibilityOptions& options,
    std::vector<VisibilityLeaf>* leaves) {
  const auto start = std::chrono::steady_clock::now();
  const VisibilityHemisphere hemisphere =
      MakeVisibilityHemisphere(skeleton_points, *leaves, options);
  LeafVisibilitySummary summary;
  summary.engine = options.engine;
  summary.hemisphere_triangles =
      static_cast<int>(hemisphere.triangle_centres.size());
  summary.hemisphere_radius = hemisphere.radius;
  summary.enclosing_circle_radius = hemisphere.enclosing_circle_radius;
  summary.hemisphere_radius_enlarged = hemisphere.radius_enlarged;

  const size_t n = leaves->size();
  std::vector<Eigen::Quaterniond> input(n), current(n);
  for (size_t i = 0; i < n; ++i) {
    input[i] = current[i] = (*leaves)[i].orientation.normalized();
    if ((*leaves)[i].optimize) ++summary.leaves_optimized;
  }
  RayQuery::Options query_options;
  query_options.engine = options.engine;
  query_options.build_threads = options.build_threads;
  // The query of the current configuration (the one every leaf of a pass
  // is evaluated against).
  RayQuery query;
  std::vector<int> counts = CountAt(*leaves, current, hemisphere, query_options,
                                    &summary.segments_tested, &query);
  summary.before = counts;
  summary.total_before = Sum(counts);
  long total = summary.total_before;

  const double max_rotation = options.max_rotation_deg * kPi / 180.0;
  const Eigen::Vector3d axes[3] = {Eigen::Vector3d::UnitX(),
                                   Eigen::Vector3d::UnitY(),
                                   Eigen::Vector3d::UnitZ()};
  // After the first pass, only leaves that moved or whose count changed are
  // examined again (the others see the sky they saw).
  std::vector<std::uint8_t> examine(n, 1);
  for (int pass = 0; pass < options.max_passes && summary.leaves_optimized > 0;
       ++pass) {
    // Every leaf against the configuration at the start of the pass.
    struct Move {
      int gain;
      int leaf;
      Eigen::Quaterniond orientation;
    };
    std::vector<Move> moves;
    for (size_t i = 0; i < n; ++i) {
      const VisibilityLeaf& leaf = (*leaves)[i];
      if (!leaf.optimize || !examine[i]) continue;
      Eigen::Quaterniond best = current[i];
      int best_count = counts[i];
      for (const Eigen::Vector3d& axis : axes) {
        const Eigen::Quaterniond axis_start = best;
        for (double angle_deg : options.candidate_angles_deg) {
          const Eigen::Quaterniond candidate =
              (Eigen::Quaterniond(
                   Eigen::AngleAxisd(angle_deg * kPi / 180.0, axis)) *
               axis_start)
                  .normalized();
          if (input[i].angularDistance(candidate) > max_rotation + 1e-12) {
            continue;
          }
          const int count =
              OwnVisibility(query, Centre(leaf, candidate), static_cast<int>(i),
                            hemisphere, best_count, &summary.segments_tested);
          if (count > best_count) {
            best_count = count;
            best = candidate;
          }
        }
      }
      if (best_count > counts[i]) {
        moves.push_back({best_count - counts[i], static_cast<int>(i), best});
      }
    }
    if (moves.empty()) break;
    std::stable_sort(
        moves.begin(), moves.end(),
        [](const Move& a, const Move& b) { return a.gain > b.gain; });
    // Apply the moves with the largest own gains first; halve until the
    // exact total rises.
    bool raised = false;
    for (size_t keep = moves.size(); keep > 0; keep /= 2) {
      std::vector<Eigen::Quaterniond> trial = current;
      for (size_t k = 0; k < keep; ++k) {
        trial[moves[k].leaf] = moves[k].orientation;
      }
      RayQuery trial_query;
      std::vector<int> trial_counts =
          CountAt(*leaves, trial, hemisphere, query_options,
                  &summary.segments_tested, &trial_query);
      const long trial_total = Sum(trial_counts);
      if (trial_total > total) {
        query = std::move(trial_query);
        for (size_t i = 0; i < n; ++i) {
          examine[i] = trial_counts[i] != counts[i];
        }
        // Moved leaves, and those whose move was left out, look again.
        for (const Move& move : moves) examine[move.leaf] = 1;
        current = std::move(trial);
        counts = std::move(trial_counts);
        total = trial_total;
        raised = true;
        break;
      }
    }
    if (!raised) break;
    ++summary.passes;
  }

  for (size_t i = 0; i < n; ++i) {
    if (!(*leaves)[i].optimize) continue;
    if (input[i].angularDistance(current[i]) > 1e-12) ++summary.leaves_moved;
    (*leaves)[i].orientation = current[i];
  }
  summary.after = counts;
  summary.total_after = total;
  summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  return summary;
}

}  // namespace

Status OptimizeLeafVisibility(
    const std::vector<Eigen::Vector3d>& skeleton_points,
    const LeafVisibilityOptions& options,
    std::vector<VisibilityLeaf>* leaves,
    LeafVisibilitySummary* summary) {
  if (leaves == nullptr) {
    return Status::InvalidInput(
        "ERROR (OptimizeLeafVisibility): leaves is null");
  }
  try {
    LeafVisibilitySummary result =
        GreedyVisibilityPasses(skeleton_points, options, leaves);
    if (summary) *summary = std::move(result);
  } catch (const std::invalid_argument& e) {
    return Status::InvalidInput(e.what());
  }
  return Status::Ok();
}

}  // namespace plantkit
