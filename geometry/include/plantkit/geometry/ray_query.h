#ifndef PLANTKIT_GEOMETRY_RAY_QUERY_H_
#define PLANTKIT_GEOMETRY_RAY_QUERY_H_

// Ray and segment queries against a fixed set of triangles (leaves, organs,
// branches), a facade over a bounding volume hierarchy: Intel Embree or
// CGAL's AABB tree, both kept out of this header. What the canopy's
// visibility optimization and the light figures (STAR) cast their rays with.
//
// Each triangle carries a group id (e.g. the leaf it belongs to), so a query
// from a point on leaf i can ignore leaf i's own triangles: a segment from a
// leaf centre toward the sky must not count the leaf itself as an occluder.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace plantkit {

/// Which BVH answers the queries. Both give the same answers up to
/// floating-point ties at triangle edges; bench/ray_query_bench.cc measures
/// them side by side (Embree is the faster, hence the default).
enum class RayEngine {
  kEmbree,    ///< Intel Embree 3 (float, SIMD traversal)
  kCgalAabb,  ///< CGAL AABB_tree over Simple_cartesian<double> triangles
};
/// "embree" or "cgal_aabb".
const char* ToString(RayEngine engine);
/// Inverse of ToString; false for an unknown name.
bool FromString(const std::string& name, RayEngine* engine);

/// The nearest hit of a ray.
struct RayHit {
  double distance = 0.0;  ///< [m] along the unit ray direction
  int triangle = -1;      ///< index of the triangle hit
  int group = -1;         ///< its group id
};

class RayQuery {
 public:
  struct Options {
    RayEngine engine = RayEngine::kEmbree;
    /// Threads Embree may build the hierarchy with (0: one per core, its
    /// default). Queries always run on the calling thread; 1 keeps a whole
    /// computation on one core (a shared machine, the one-core benchmarks).
    int build_threads = 0;
  };

  /// An empty set: every query misses.
  RayQuery();
  /// Builds the hierarchy over `vertices` [m] and `indices` (3 per triangle,
  /// counter-clockwise; orientation does not matter to the queries) with one
  /// group id per triangle in `groups` (or all 0 when `groups` is empty).
  /// Throws std::invalid_argument with `ERROR (RayQuery): ...` on an index
  /// out of range, a non-finite vertex, a `groups` of the wrong size or an
  /// engine that cannot start.
  RayQuery(const std::vector<Eigen::Vector3f>& vertices,
           const std::vector<std::uint32_t>& indices,
           const std::vector<int>& groups,
           const Options& options);
  ~RayQuery();
  RayQuery(RayQuery&&) noexcept;
  RayQuery& operator=(RayQuery&&) noexcept;
  RayQuery(const RayQuery&) = delete;
  RayQuery& operator=(const RayQuery&) = delete;

  int num_triangles() const;
  RayEngine engine() const;

  /// True when the closed segment [from, to] [m] meets a triangle whose group
  /// is not `ignore_group` (pass -1 to ignore none).
  bool SegmentOccluded(const Eigen::Vector3d& from,
                       const Eigen::Vector3d& to,
                       int ignore_group = -1) const;

  /// SegmentOccluded for many segments: from[i] -> to[i], ignoring group
  /// ignore_groups[i] (or none when ignore_groups is empty). One byte per
  /// segment (1 occluded, 0 free) in *occluded.
  void SegmentsOccluded(const std::vector<Eigen::Vector3d>& from,
                        const std::vector<Eigen::Vector3d>& to,
                        const std::vector<int>& ignore_groups,
                        std::vector<std::uint8_t>* occluded) const;

  /// Nearest hit along the ray origin + t * direction, 0 <= t <= max_distance
  /// [m] (direction need not be unit; distances are along its unit vector).
  /// False when nothing is hit; *hit may be nullptr.
  bool FirstHit(const Eigen::Vector3d& origin,
                const Eigen::Vector3d& direction,
                double max_distance,
                RayHit* hit,
                int ignore_group = -1) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace plantkit

#endif  // PLANTKIT_GEOMETRY_RAY_QUERY_H_
