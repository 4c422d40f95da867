#ifndef PLANTKIT_MODELING_FLOWER_INFLATION_H_
#define PLANTKIT_MODELING_FLOWER_INFLATION_H_

// Teddy-style inflation of a closed 2D outline into a closed 3D surface
// (Igarashi, Matsuoka, Tanaka, "Teddy", SIGGRAPH 1999, section 5.1): a
// constrained Delaunay triangulation of the outline (CGAL), the chordal axis
// through the midpoints of its internal edges (and the centroids of junction
// triangles), spine heights equal to the mean distance to the connected
// outline vertices, and quarter-ellipse cross-sections from the spine to the
// outline, mirrored for the back. Unlike Teddy the small branches of the axis
// at terminal triangles are kept (no semicircle pruning), and the surface is
// refined by uniform 1-to-4 splits rather than re-triangulated along the spine.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "plantkit/data_formats/status.h"
#include "plantkit/data_formats/triangle_mesh.h"

namespace plantkit {
namespace flower {

struct InflationOptions {
  int subdivisions = 1;  ///< 1-to-4 splits of the triangulation, in [0, 4]
  /// Height of the inflation as a multiple of the Teddy height, in (0, 10].
  double thickness = 1.0;
  bool IsValid(std::string* error) const;
};

struct InflationSummary {
  int outline_points = 0;
  int triangles_2d = 0;  ///< constrained Delaunay triangles inside the outline
  int terminal = 0, sleeve = 0, junction = 0;  ///< triangle classes
  int spine_points = 0;
};

/// Inflates the simple polygon `outline` (x, y) [m] (either orientation, at
/// least 3 points) into a closed mesh: the outline stays in z = 0, the front
/// bulges to +z, the back to -z; boundary vertices are shared (watertight).
/// kInvalidInput when the outline has fewer than 3 distinct points, crosses
/// itself or has no area.
Status InflateOutline(const std::vector<Eigen::Vector2d>& outline,
                      const InflationOptions& options,
                      TriangleMesh* mesh,
                      InflationSummary* summary = nullptr);

}  // namespace flower
}  // namespace plantkit

#endif  // PLANTKIT_MODELING_FLOWER_INFLATION_H_
