#ifndef PLANTKIT_MODELING_INFLORESCENCE_INFLORESCENCE_MODEL_H_
#define PLANTKIT_MODELING_INFLORESCENCE_INFLORESCENCE_MODEL_H_

// Geometry of an inflorescence from its pattern (inflorescence_pattern.h):
// the axes, the flower positions and frames, and the blooming order and age
// of every flower (Ijiri et al. 2005 fig. 8). Indeterminate levels bloom from
// the bottom or the outside (acropetal, centripetal), determinate levels from
// the terminal flower outward (centrifugal, basipetal); a compound pattern
// orders its flowers level by level (the key of the main axis first).
// Flowers are then drawn from several models by age (bud, open, old).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "plantkit/data_formats/scene.h"
#include "plantkit/data_formats/status.h"
#include "plantkit/modeling/inflorescence/inflorescence_pattern.h"

namespace plantkit {
namespace inflorescence {

/// One flower of the layout.
struct FlowerPlacement {
  Eigen::Vector3d position =
      Eigen::Vector3d::Zero();  ///< [m] the flower's base
  /// Flower frame: column 2 is the flower axis (the model's +Z).
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  double size = 1.0;  ///< scale of the flower model
  int level = 0;      ///< pattern level whose lateral (or terminal) it is
  int generation =
      0;  ///< sympodial: unit generation (0 = the first terminal flower)
  bool terminal = false;  ///< a terminal flower of an axis or a cyme unit
  double azimuth = 0.0;   ///< [rad] of its lateral about the bearing axis
  int order = 0;          ///< blooming order, 0 = first to open (the oldest)
  double age = 0.0;       ///< in [0, 1], 1 = oldest
  int model = 0;          ///< flower model by age (0 = youngest model)
  std::vector<double>
      bloom_key;  ///< per level; lexicographic order = blooming order
};

/// One axis, lateral axis or pedicel as a polyline.
struct AxisPiece {
  std::vector<Eigen::Vector3d> points;  ///< [m] from the base
  double radius = 0.001;                ///< [m]
  int level = 0;
  bool pedicel = false;
  /// Head receptacle: profile (x, y) [m] about the axis tip (empty otherwise).
  std::vector<Eigen::Vector2d> receptacle_profile;
  Eigen::Matrix3d receptacle_rotation = Eigen::Matrix3d::Identity();
};

struct InflorescenceLayout {
  std::vector<FlowerPlacement> flowers;
  std::vector<AxisPiece> axes;
};

/// Number of flowers the pattern makes (before building; bounded checks).
/// Head and spadix levels count their area-rule fill. Saturates at 1e12.
double CountFlowers(const InflorescencePattern& pattern);

/// Positions, frames, orders and ages of the flowers, models assigned for
/// `num_models` models ordered by age. Throws std::invalid_argument when the
/// pattern is invalid or makes more than max_flowers flowers.
InflorescenceLayout LayoutInflorescence(const InflorescencePattern& pattern,
                                        int num_models = 1,
                                        int max_flowers = 100000);

/// A flower template in its own frame (Z = flower axis, base at the origin).
struct FlowerModel {
  std::string name;
  Scene scene;  ///< what BuildFlower made
};

/// Two built-in models (a bud and an open flower, `* K5 C5 A5 G1`) for
/// inflorescences without their own.
std::vector<FlowerModel> DefaultFlowerModels();

struct InflorescenceOptions {
  int stem_sides = 6;        ///< tube sides of axes and pedicels, in [3, 64]
  int max_flowers = 100000;  ///< refuse larger patterns, in [1, 10^7]
  bool IsValid(std::string* error) const;
};

struct InflorescenceSummary {
  int flowers = 0;
  int axes = 0;
  std::vector<int> flowers_per_model;
  /// Drawn (expanded) counts: every flower's mesh counted once per flower.
  long long vertices = 0, triangles = 0;
  /// Stored counts: axes plus each flower template mesh once (what an
  /// instancing file holds).
  long long stored_vertices = 0, stored_triangles = 0;
  /// Flower template meshes in the pool: one per (model, material group) used.
  int templates = 0;
  /// Straight pedicels drawn by a shared unit tube (node scale (r, r, length))
  /// and the unit tubes in the pool; curved ones own their mesh.
  int instanced_pedicels = 0;
  int pedicel_templates = 0;
  double seconds = 0.0;
  std::string BriefReport() const;
};

/// Builds the inflorescence into *scene: axis nodes ("axis_<i>", "pedicel_<i>",
/// organ = axis | pedicel; a straight pedicel references one unit tube scaled
/// by its node), a receptacle for heads, and one node per flower
/// ("flower_<i>") tagged organ = flower, pattern, order, age, model, level.
/// Flowers are instanced: each (model, material group) is one template mesh
/// of the pool, placed by the flower node's transform (translation = flower
/// base, rotation = flower frame, uniform scale = flower size); a model's
/// further material groups are sibling nodes "flower_<i>_<part>" with the
/// same transform.
/// `models` ordered by age (at least one). Errors: kInvalidInput naming the
/// field.
Status BuildInflorescence(const InflorescencePattern& pattern,
                          const std::vector<FlowerModel>& models,
                          const InflorescenceOptions& options,
                          Scene* scene,
                          InflorescenceSummary* summary = nullptr);

}  // namespace inflorescence
}  // namespace plantkit

#endif  // PLANTKIT_MODELING_INFLORESCENCE_INFLORESCENCE_MODEL_H_
