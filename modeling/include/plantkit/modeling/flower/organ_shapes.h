#ifndef PLANTKIT_MODELING_FLOWER_ORGAN_SHAPES_H_
#define PLANTKIT_MODELING_FLOWER_ORGAN_SHAPES_H_

// Geometry of the floral organs (Ijiri et al. 2005, section 5.1), each in its
// own organ frame: X across (the receptacle's parallel), Y the adaxial side
// (towards the flower's centre for an upright organ), Z along the organ from
// its base (the receptacle normal, tilted by tilt_deg). Lengths in metres.
//
//  - Petal, sepal, tepal, bract: a bicubic B-spline surface whose control
//    grid is built from an outline (left and right edge strokes) and a
//    central vein, then deformed by modifying strokes read as cross-sections
//    (the seed's global and local modes), plus seeded noise.
//  - Stamen: a circle swept along the filament stroke (lifted to 3D by the
//    constant-curvature rule), and an anther: an ellipsoid warped along its
//    own stroke.
//  - Pistil: a 2D outline inflated Teddy-style (inflation.h).

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "plantkit/data_formats/triangle_mesh.h"

namespace plantkit {
namespace flower {

/// A modifying stroke read as a cross-section of a petal (Ijiri et al. 2005,
/// figs. 9-10): it moves control points perpendicular to the petal's base
/// plane (along +Y, the adaxial side).
struct CrossSectionStroke {
  /// kAcross: a stroke in the u direction at one position `at` along the
  /// petal; kAlong: a stroke along the central axis (every control point of a
  /// row moves by the same amount).
  enum class Direction { kAcross, kAlong };
  Direction direction = Direction::kAcross;
  /// kAcross: (u in [-1, 1] across, displacement [m]); kAlong: (v in [0, 1]
  /// from base to tip, displacement [m]). At least 2 points, increasing first
  /// coordinate.
  std::vector<Eigen::Vector2d> points;
  /// kAcross: fraction of the length where the stroke was drawn, in [0, 1].
  double at = 0.5;
  /// kAcross: global (all rows move, decaying to zero toward base and tip)
  /// or local (rows within `local_width` of `at` only).
  bool local = false;
  double local_width = 0.25;  ///< fraction of the length, in (0, 1]
};

/// A laminar organ: petal, sepal, tepal or bract.
struct LaminaShape {
  double length = 0.03;  ///< [m] base to tip along the vein
  double width = 0.016;  ///< [m] largest width
  double widest_at =
      0.6;  ///< fraction of the length where it is widest, in (0, 1)
  double base_width = 0.2;  ///< fraction of `width` at the base, in [0, 1]
  double tip_width = 0.0;   ///< fraction of `width` at the tip, in [0, 1]
  /// Optional outline strokes (x across, y along) [m] from base to tip: the
  /// left (x <= vein) and right edges. Both or neither; they override the
  /// parametric outline. At least 2 points each.
  std::vector<Eigen::Vector2d> left;
  std::vector<Eigen::Vector2d> right;
  /// Optional central vein stroke (x, y) [m] from base to tip (at least 2
  /// points); default: the straight line x = 0.
  std::vector<Eigen::Vector2d> vein;
  std::vector<CrossSectionStroke> strokes;
  /// [deg] angle between the organ's base direction and the receptacle
  /// normal, opening away from the flower axis.
  double tilt_deg = 30.0;
  /// [m] amplitude of seeded noise on the control points (0 = none).
  double noise = 0.0;
  /// Connate whorls: fraction of the length fused into the tube, in [0, 1).
  double tube_fraction = 0.5;
  Eigen::Vector4f color{0.95f, 0.9f, 0.95f, 1.0f};  ///< linear RGBA
};

/// A stamen: filament and anther.
struct StamenShape {
  double length = 0.012;            ///< [m] filament length (when no stroke)
  double filament_radius = 0.0003;  ///< [m]
  /// Optional filament stroke (x outward, y up) [m] from base to top,
  /// lifted to 3D by the constant-curvature rule; its length overrides
  /// `length`.
  std::vector<Eigen::Vector2d> filament;
  double anther_length = 0.003;  ///< [m]
  double anther_width = 0.0012;  ///< [m]
  /// Optional anther stroke (x, y) [m] relative to the filament top, in the
  /// filament's end frame; default: straight on along the filament.
  std::vector<Eigen::Vector2d> anther;
  double tilt_deg = 15.0;  ///< [deg] as LaminaShape::tilt_deg
  /// Stamens fused onto a petal (adnation) start at this fraction of the
  /// petal's length, in [0, 1].
  double adnation_height = 0.3;
  Eigen::Vector4f color{0.95f, 0.85f, 0.3f, 1.0f};         ///< filament
  Eigen::Vector4f anther_color{0.85f, 0.55f, 0.1f, 1.0f};  ///< anther
};

/// A pistil (one carpel, or a compound pistil of fused carpels).
struct PistilShape {
  double ovary_length = 0.004;   ///< [m]
  double ovary_width = 0.003;    ///< [m]
  double style_length = 0.006;   ///< [m]
  double style_width = 0.0008;   ///< [m]
  double stigma_width = 0.0016;  ///< [m]
  /// Optional closed outline (x across, y up) [m] replacing the parametric
  /// ovary-style-stigma silhouette; at least 3 points, simple polygon.
  std::vector<Eigen::Vector2d> outline;
  double tilt_deg = 0.0;  ///< [deg]
  Eigen::Vector4f color{0.55f, 0.75f, 0.35f, 1.0f};
};

/// Resolution of the organ meshes.
struct OrganResolution {
  int lamina_across = 7;    ///< surface samples across a petal, in [2, 200]
  int lamina_along = 12;    ///< surface samples along a petal, in [2, 400]
  int stamen_sides = 6;     ///< filament and anther circle points, in [3, 64]
  int stamen_segments = 6;  ///< filament and anther rings, in [2, 200]
  int pistil_outline = 40;  ///< outline points before inflation, in [8, 2000]
  int pistil_subdivisions =
      1;  ///< 1-to-4 splits of the inflated triangles, in [0, 4]
  bool two_sided =
      true;  ///< laminae get a back side (no double-sided material)
  bool IsValid(std::string* error) const;
};

/// Validation of the shapes; the message names the field ("length", ...).
bool IsValid(const LaminaShape& shape, std::string* error);
bool IsValid(const StamenShape& shape, std::string* error);
bool IsValid(const PistilShape& shape, std::string* error);

/// The evaluated surface of a lamina in its organ frame: rows along (v from
/// base 0 to tip 1), columns across (u from left -1 to right +1).
struct LaminaSurface {
  int rows = 0;
  int cols = 0;
  std::vector<Eigen::Vector3d> points;  ///< [m] row-major
  Eigen::Vector3d at(int row, int col) const {
    return points[row * cols + col];
  }
};

/// Evaluates the B-spline surface of `shape` on a rows x cols grid (seed
/// drives the noise). Throws std::invalid_argument on an invalid shape.
LaminaSurface EvaluateLamina(const LaminaShape& shape,
                             int rows,
                             int cols,
                             std::uint64_t seed);

/// The surface point at (u in [-1, 1], v in [0, 1]) of the surface grid
/// (bilinear between samples).
Eigen::Vector3d LaminaPoint(const LaminaSurface& surface, double u, double v);

/// Meshes: one organ in its organ frame.
TriangleMesh LaminaMesh(const LaminaShape& shape,
                        const OrganResolution& resolution,
                        std::uint64_t seed);
/// Filament (first mesh) and anther (second) of a stamen, plus the filament's
/// top point [m] in the organ frame.
void StamenMeshes(const StamenShape& shape,
                  const OrganResolution& resolution,
                  TriangleMesh* filament,
                  TriangleMesh* anther);
/// The silhouette the pistil is inflated from: the parametric ovary, style
/// and stigma (`points` points, counter-clockwise), or the given outline with
/// every edge longer than 1/`points` of its perimeter split evenly (its own
/// vertices kept, its orientation as given).
std::vector<Eigen::Vector2d> PistilOutline(const PistilShape& shape,
                                           int points);
TriangleMesh PistilMesh(const PistilShape& shape,
                        const OrganResolution& resolution);

}  // namespace flower
}  // namespace plantkit

#endif  // PLANTKIT_MODELING_FLOWER_ORGAN_SHAPES_H_
