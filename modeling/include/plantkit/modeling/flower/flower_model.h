#ifndef PLANTKIT_MODELING_FLOWER_FLOWER_MODEL_H_
#define PLANTKIT_MODELING_FLOWER_FLOWER_MODEL_H_

// A whole flower: a floral diagram placed on a receptacle, each organ built
// from its shape and oriented to the receptacle normal (Ijiri et al. 2005,
// figs. 5-6). The flower stands on the origin, its axis along +Z, in metres;
// the receptacle's pedicel end is at the origin's height range below the rim.
//
// BuildFlower writes one scene node per organ, named "<organ>_w<whorl>_<index>"
// ("petal_w2_3"), a connate whorl as one node ("corolla_w2", "calyx_w1",
// "perianth_w1" for tepals) and the receptacle ("receptacle"), each tagged in
// its metadata (glTF extras): organ = pistil|stamen|petal|sepal|bract|
// receptacle, whorl, index, and for fused organs connate = 1, count, and
// adnate_to = the host whorl. BuildFlowerMesh returns the same flower as one
// merged mesh (an organ template for the canopy).

#include <cstdint>
#include <string>

#include "plantkit/data_formats/scene.h"
#include "plantkit/data_formats/status.h"
#include "plantkit/modeling/flower/floral_diagram.h"
#include "plantkit/modeling/flower/organ_shapes.h"

namespace plantkit {
namespace flower {

/// The receptacle's shape: a profile, or a default for the ovary position.
struct ReceptacleShape {
  /// Optional profile (x, y) [m] from the apex (see receptacle.h).
  std::vector<Eigen::Vector2d> profile;
  double radius = 0.003;  ///< [m] default profile: rim radius
  double height = 0.002;  ///< [m] default profile: height
  Eigen::Vector4f color{0.45f, 0.65f, 0.3f, 1.0f};
};

/// Everything that defines one flower.
struct FlowerDescription {
  std::string name = "flower";
  std::string formula;  ///< the floral formula it came from, if any (metadata)
  FloralDiagram diagram;
  ReceptacleShape receptacle;
  LaminaShape sepal;
  LaminaShape petal;
  /// Tepals (formula P) of both perianth whorls.
  LaminaShape tepal;
  LaminaShape bract;
  StamenShape stamen;
  PistilShape pistil;
  std::uint64_t seed = 1;  ///< drives the lamina noise

  /// False with the field path ("petal.width", "diagram.whorls[1].count").
  bool IsValid(std::string* error) const;
};

/// A description with plausible default shapes for a diagram (what
/// `plantkit flower --formula` starts from).
FlowerDescription DefaultFlowerDescription(const FloralDiagram& diagram);

struct FlowerOptions {
  OrganResolution resolution;
  int receptacle_segments = 24;  ///< around, in [3, 1000]
  bool IsValid(std::string* error) const;
};

struct FlowerSummary {
  int pistils = 0, stamens = 0, petals = 0, sepals = 0, bracts = 0;
  int organs = 0;  ///< all of the above
  int scene_nodes = 0;
  long long vertices = 0, triangles = 0;
  double seconds = 0.0;  ///< [s] wall time
  std::string BriefReport() const;
};

/// Builds the flower into *scene (nodes and materials appended). Returns
/// kInvalidInput naming the field when the description or options are bad.
Status BuildFlower(const FlowerDescription& description,
                   const FlowerOptions& options,
                   Scene* scene,
                   FlowerSummary* summary = nullptr);

/// The flower merged into one mesh (canopy organ template).
Status BuildFlowerMesh(const FlowerDescription& description,
                       const FlowerOptions& options,
                       TriangleMesh* mesh,
                       FlowerSummary* summary = nullptr);

}  // namespace flower
}  // namespace plantkit

#endif  // PLANTKIT_MODELING_FLOWER_FLOWER_MODEL_H_
