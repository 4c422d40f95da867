#ifndef PLANTKIT_GEOMETRY_TUBE_SWEEP_H_
#define PLANTKIT_GEOMETRY_TUBE_SWEEP_H_

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "plantkit/data_formats/triangle_mesh.h"

namespace plantkit {

/// One cross-section of a swept tube: a circle of `radius` around `center` in
/// the plane spanned by `normal` and the binormal tangent x normal. Successive
/// normals from rotation-minimizing frames give a tube without twist.
struct TubeSection {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();    ///< [m]
  Eigen::Vector3d tangent = Eigen::Vector3d::UnitZ();  ///< unit
  Eigen::Vector3d normal =
      Eigen::Vector3d::UnitX();  ///< unit, orthogonal to tangent
  double radius = 0.0;           ///< [m]
  double radius_slope = 0.0;     ///< dr/ds along the arc length s (normals)
  double v = 0.0;                ///< texture coordinate along the tube
};

/// How the last section ends the tube.
enum class TubeTip {
  /// The last section is closed by a flat cap whose plane is tilted by
  /// TubeSweepOptions::tip_cut_tan about the binormal (an oblique cut).
  kObliqueCap,
  /// The last section is the apex (its radius is ignored): the tube narrows
  /// from the previous section to the apex point (a cone).
  kApex,
};

struct TubeSweepOptions {
  /// Points per circle, >= 3. Each ring stores one more vertex (the seam is
  /// duplicated so u runs from 0 to 1).
  int horizon_division = 12;
  /// Close the first section with a flat cap facing -tangent.
  bool base_cap = false;
  TubeTip tip = TubeTip::kObliqueCap;
  /// kObliqueCap: tangent of the cut angle; the tip ring's point at angle a
  /// moves along the tangent by radius * tip_cut_tan * cos(a). 0 is a square
  /// cut.
  double tip_cut_tan = 0.0;
  /// Write per-vertex UVs (u around, v from the sections).
  bool texture_coordinates = true;
};

/// Vertices of the tube over `num_sections` sections (>= 2):
/// kObliqueCap n (h + 1) + 1 + h, kApex (n - 1)(h + 1) + h, plus 1 + h for a
/// base cap; h = horizon_division.
long long TubeVertexCount(const TubeSweepOptions& options, int num_sections);
/// Triangles of the tube: kObliqueCap 2 h (n - 1) + h, kApex 2 h (n - 2) + h,
/// plus h for a base cap.
long long TubeTriangleCount(const TubeSweepOptions& options, int num_sections);

/// Sweeps circles along sections into triangle meshes. Holds the sine/cosine
/// table of one horizon division so many tubes share it. Vertex order: base
/// cap (centre then rim), the rings (h + 1 vertices each), then the tip (cap
/// centre and rim, or h apex copies, one per face so each carries its cone
/// normal). Normals are the analytic normals of the swept surface
/// (direction - r' tangent) / sqrt(1 + r'^2); triangles are counter-clockwise
/// seen from outside. Positions and normals are float, computed in the same
/// order for every call: output is deterministic byte for byte.
class TubeSweeper {
 public:
  /// Throws std::invalid_argument when horizon_division < 3.
  explicit TubeSweeper(int horizon_division);

  int horizon_division() const { return h_; }

  /// Writes the tube into a mesh already sized for it: vertices from
  /// `first_vertex` (TubeVertexCount of them; uvs too when
  /// options.texture_coordinates), indices from `first_index`
  /// (3 TubeTriangleCount of them), offset by first_vertex. Throws
  /// std::invalid_argument for fewer than 2 sections, a horizon division
  /// other than the sweeper's, or a mesh too small.
  void Write(const std::vector<TubeSection>& sections,
             const TubeSweepOptions& options,
             TriangleMesh* mesh,
             std::size_t first_vertex,
             std::size_t first_index) const;

  /// Appends the tube to *mesh (which must have uvs exactly when it has
  /// vertices and options.texture_coordinates, or be empty).
  void Append(const std::vector<TubeSection>& sections,
              const TubeSweepOptions& options,
              TriangleMesh* mesh) const;

 private:
  int h_;
  std::vector<float> cos_;
  std::vector<float> sin_;
};

}  // namespace plantkit

#endif  // PLANTKIT_GEOMETRY_TUBE_SWEEP_H_
