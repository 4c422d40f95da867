#ifndef PLANTKIT_MODELING_CANOPY_LIGHT_FIGURES_H_
#define PLANTKIT_MODELING_CANOPY_LIGHT_FIGURES_H_

// Light figures of a leafy plant: STAR, the silhouette to total area ratio,
// over a standard sky.
//
// STAR(dir) = SA(dir) / TLA, with SA the displayed leaf area seen from the
// sky direction `dir` (leaf surface not hidden by other leaves, projected on
// a plane perpendicular to dir) and TLA the total one-sided leaf area. SA is
// computed by ray casting: parallel rays along -dir from the centres of a
// square grid covering the plant's projection; a ray's first leaf hit adds
// the cell's area to that leaf. The projected area PA(dir) (every leaf facing
// dir, hidden or not: sum of triangle area * |cos|) is exact. A single flat
// leaf has STAR = |cos(angle between dir and its normal)|; a sparse cloud of
// randomly oriented leaves about 0.5; mutual shading only lowers it.
//
// The sky: den Dulk's (1989) "turtle" of 46 directions (elevations 9.23 to
// 90 deg) as used by Sinoquet's RATP and VegeSTAR for digitized apple trees,
// with its uniform-overcast and standard-overcast weights (share of the
// diffuse irradiance on a horizontal plane from each sector), or equal
// weights (each direction the same solid angle). Azimuths are counted
// counter-clockwise from +X (a model has no north).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "plantkit/data_formats/status.h"
#include "plantkit/data_formats/triangle_mesh.h"
#include "plantkit/geometry/ray_query.h"
#include "plantkit/modeling/canopy/leaf_visibility.h"

namespace plantkit {

enum class SkyWeighting {
  kSolidAngle,        ///< 1/46 each: every direction the same solid angle
  kUniformOvercast,   ///< UOC: uniform radiance, horizontal irradiance
  kStandardOvercast,  ///< SOC: radiance (1 + 2 sin elevation) / 3
};
/// "solid_angle", "uoc", "soc".
const char* ToString(SkyWeighting weighting);
bool FromString(const std::string& name, SkyWeighting* weighting);

struct SkyDirection {
  double elevation_deg = 90.0;  ///< [deg] above the horizon
  double azimuth_deg = 0.0;     ///< [deg] counter-clockwise from +X
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  ///< unit, to the sky
  double weight = 1.0;  ///< share in the hemispherical mean (sums to 1)
};

/// The 46 turtle directions with weights normalised to sum to 1.
std::vector<SkyDirection> TurtleSky46(SkyWeighting weighting);

struct LightFiguresOptions {
  /// Directions and weights; empty: TurtleSky46(weighting). Weights must be
  /// >= 0 with a positive sum (they are normalised).
  std::vector<SkyDirection> sky;
  SkyWeighting weighting = SkyWeighting::kUniformOvercast;
  /// [m] grid cell side; 0: the smallest leaf's sqrt(area) divided by
  /// cells_across_smallest_leaf, enlarged if a grid would exceed
  /// max_grid_side cells per side.
  double cell_size = 0.0;
  int cells_across_smallest_leaf = 10;
  int max_grid_side = 2048;
  RayEngine engine = RayEngine::kEmbree;
  /// Threads the ray engine builds its hierarchy with (0: one per core).
  int build_threads = 1;

  bool IsValid(std::string* error) const;
};

/// Figures for one sky direction.
struct DirectionLightFigures {
  SkyDirection sky;
  double silhouette_area = 0.0;  ///< [m^2] SA, displayed
  double projected_area = 0.0;   ///< [m^2] PA, every leaf facing the sky
  double star = 0.0;             ///< SA / TLA
  int grid_u = 0, grid_v = 0;    ///< rays cast = grid_u * grid_v
};

struct LightFigures {
  double total_leaf_area = 0.0;  ///< [m^2] TLA, one-sided
  std::vector<DirectionLightFigures> directions;
  std::vector<double> leaf_area;  ///< [m^2] one-sided, per leaf
  /// Per leaf, weighted mean of displayed / own area (0 for a zero area).
  std::vector<double> leaf_star;
  double mean_star = 0.0;             ///< weighted mean of STAR(dir)
  double mean_projected_ratio = 0.0;  ///< weighted mean of PA / TLA
  double cell_size = 0.0;             ///< [m] used
  long rays_cast = 0;
  RayEngine engine = RayEngine::kEmbree;
  double seconds = 0.0;

  std::string BriefReport() const;
};

/// Light figures of leaves given as world-space meshes [m], one per leaf, into
/// *figures. InvalidInput (`ERROR (ComputeLightFigures): ...`) on bad options
/// (naming the field), a null figures, a non-finite vertex or an index out of
/// range (naming the leaf); *figures is then left as it was.
Status ComputeLightFigures(const std::vector<TriangleMesh>& leaves,
                           const LightFiguresOptions& options,
                           LightFigures* figures);

/// The same for visibility leaves at their current poses (a null shape is
/// InvalidInput naming the leaf).
Status ComputeLightFigures(const std::vector<VisibilityLeaf>& leaves,
                           const LightFiguresOptions& options,
                           LightFigures* figures);

}  // namespace plantkit

#endif  // PLANTKIT_MODELING_CANOPY_LIGHT_FIGURES_H_
