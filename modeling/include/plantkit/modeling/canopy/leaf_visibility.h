#ifndef PLANTKIT_MODELING_CANOPY_LEAF_VISIBILITY_H_
#define PLANTKIT_MODELING_CANOPY_LEAF_VISIBILITY_H_

// Maximum space visibility of leaves (the seed's section 5): on a branch
// inclined 45 degrees or less, each leaf is turned so that it sees as much of
// the sky as its neighbours let it.
//
// The sky is a hemisphere of radius `hemisphere_radius_factor` (10) times the
// radius of the minimum enclosing circle of the skeleton's ground projection,
// centred on that circle at the height of the lowest skeleton point, made of
// the upper half of an octahedron subdivided `hemisphere_subdivisions` times
// (4 * 4^s triangles, vertices pushed onto the sphere). A leaf is visible from
// a hemisphere triangle when the segment from the leaf centre to the
// triangle's centroid meets no other leaf; its visibility is the number of
// such triangles.
//
// The greedy pass [choices, documented here because the seed gives none]:
// - a leaf turns about the world X, then Y, then Z axis through its insertion
//   point (so its centre moves; a turn about the centre would not change what
//   the centre sees), one axis at a time, keeping on each axis the candidate
//   angle with the strictly largest own visibility (ties keep the current
//   pose), within `max_rotation_deg` of the leaf's input orientation;
// - every leaf with optimize = true is evaluated against the same
//   configuration (the pose at the start of the pass), so the result does not
//   depend on the leaf order;
// - the moves are then applied and the total recounted exactly. A move helps
//   its own leaf but may shade others, so when the total does not rise the
//   pass keeps only the half of the moves with the largest own gains, and so
//   on; when no subset raises the total the pass is undone and the
//   optimization stops. The total therefore never decreases;
// - after the first pass only the leaves that moved or whose count changed
//   are examined again (the rest face the sky they already faced).
// Every segment test goes through RayQuery (Embree or CGAL's AABB tree).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "plantkit/data_formats/status.h"
#include "plantkit/data_formats/triangle_mesh.h"
#include "plantkit/geometry/ray_query.h"

namespace plantkit {

/// One leaf (blade) for the visibility count. World position of a local
/// point p: insertion + orientation * p.
struct VisibilityLeaf {
  const TriangleMesh* shape = nullptr;  ///< blade in the organ frame [m]
  Eigen::Vector3d insertion = Eigen::Vector3d::Zero();  ///< [m] world
  /// Organ frame to world; read and, when optimize is true, written.
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  /// [m] leaf centre in the organ frame (where its visibility is measured).
  Eigen::Vector3d centre_local = Eigen::Vector3d::Zero();
  /// False: the leaf only occludes (e.g. on a branch steeper than 45 deg,
  /// inclined by the law instead).
  bool optimize = true;
};

struct LeafVisibilityOptions {
  /// Octahedron subdivisions of the hemisphere: 4 * 4^s triangles (s = 2:
  /// 64). 0..6.
  int hemisphere_subdivisions = 2;
  /// Hemisphere radius over the minimum enclosing circle's radius (> 1).
  double hemisphere_radius_factor = 10.0;
  /// [deg] turns tried about each axis (non-zero, |a| <= 180).
  /// (+-20 on 2,000 apple leaves: a higher total than -30 -15 15 30 for 62 %
  /// of the segment tests, bench/leaf_visibility_bench.cc.)
  std::vector<double> candidate_angles_deg = {-20.0, 20.0};
  /// [deg] a leaf never ends more than this far from its input orientation.
  double max_rotation_deg = 60.0;
  /// Greedy passes at most (0: count only, move nothing).
  int max_passes = 4;
  RayEngine engine = RayEngine::kEmbree;
  /// Threads the ray engine builds its hierarchies with (RayQuery::Options;
  /// 0: one per core). The queries are single-threaded either way.
  int build_threads = 1;

  /// False with a message naming the bad field.
  bool IsValid(std::string* error) const;
};

/// The subdivided sky hemisphere the counts are made against.
struct VisibilityHemisphere {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< [m] base centre
  double radius = 0.0;                               ///< [m]
  /// [m] radius of the minimum enclosing circle of the ground projection.
  double enclosing_circle_radius = 0.0;
  /// True when factor * circle radius was less than 1.5 times the distance
  /// of the farthest leaf vertex or skeleton point from the centre, and the
  /// radius was raised to that (the sky must stay outside the plant).
  bool radius_enlarged = false;
  std::vector<Eigen::Vector3d> vertices;  ///< [m] world
  std::vector<Eigen::Vector3i> triangles;
  std::vector<Eigen::Vector3d> triangle_centres;  ///< [m] centroids, world
};

struct LeafVisibilitySummary {
  std::vector<int> before;  ///< visibility of each leaf, input poses
  std::vector<int> after;   ///< after the greedy passes
  long total_before = 0;
  long total_after = 0;
  int hemisphere_triangles = 0;          ///< the maximum visibility of one leaf
  double hemisphere_radius = 0.0;        ///< [m]
  double enclosing_circle_radius = 0.0;  ///< [m]
  bool hemisphere_radius_enlarged = false;
  int leaves_optimized = 0;  ///< leaves with optimize = true
  int leaves_moved = 0;      ///< of those, turned away from the input pose
  int passes = 0;            ///< passes that raised the total
  long segments_tested = 0;  ///< segment queries cast
  RayEngine engine = RayEngine::kEmbree;
  double seconds = 0.0;  ///< wall time of the whole call

  std::string BriefReport() const;
};

/// The hemisphere for a skeleton (points [m], world; when empty the leaves'
/// vertices stand in) and these leaves. Throws std::invalid_argument on bad
/// options or leaves (see OptimizeLeafVisibility).
VisibilityHemisphere MakeVisibilityHemisphere(
    const std::vector<Eigen::Vector3d>& skeleton_points,
    const std::vector<VisibilityLeaf>& leaves,
    const LeafVisibilityOptions& options);

/// Visibility of every leaf at its current pose (no optimization).
std::vector<int> CountLeafVisibility(const std::vector<VisibilityLeaf>& leaves,
                                     const VisibilityHemisphere& hemisphere,
                                     RayEngine engine);

/// The stage: counts, runs the greedy passes on the leaves with optimize =
/// true (their orientation is rewritten in place), counts again, into
/// *summary (may be null). InvalidInput (`ERROR (OptimizeLeafVisibility):
/// ...`) naming the option field or the leaf index on bad options, a null
/// leaves or shape, a non-finite pose or an index out of range in a shape;
/// the leaves are then left as they were.
Status OptimizeLeafVisibility(
    const std::vector<Eigen::Vector3d>& skeleton_points,
    const LeafVisibilityOptions& options,
    std::vector<VisibilityLeaf>* leaves,
    LeafVisibilitySummary* summary);

}  // namespace plantkit

#endif  // PLANTKIT_MODELING_CANOPY_LEAF_VISIBILITY_H_
