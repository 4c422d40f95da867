#ifndef PLANTKIT_DATA_FORMATS_SPECIES_CANOPY_H_
#define PLANTKIT_DATA_FORMATS_SPECIES_CANOPY_H_

/// \file
/// The canopy sections of the species file (docs/species_format.md): the
/// organ template library, the ownership and placement rules per organ type,
/// and the seasons that pick which rules and template stages apply.
///
///   "organs": {"templates": [ {...} ], "rules": [ {...} ]},
///   "seasons": [ {"name": "summer", "rules": ["leaves", "fruits"],
///                 "stages": ["mature", "old"]} ],
///   "default_season": "summer"
///
/// Read and written by species.h (ReadSpecies / SpeciesToJson); values are SI
/// (metres, degrees only where the name ends in _deg).

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "plantkit/data_formats/branch_type.h"

namespace plantkit {

/// One organ template. Its mesh is given in the organ frame: origin at the
/// insertion point, +X along the organ (midrib, fruit stalk, bud axis), +Z
/// the upper side (blade normal); the mesh's extent along +X is its
/// reference length, which placement scales to the organ's size.
struct OrganTemplateSpec {
  std::string name;   ///< unique in the library, e.g. "blade_mature_1"
  std::string organ;  ///< "leaf", "bud", "flower", "fruit" or a user name
  /// Where on the shoot it grows: "top", "middle", "bottom" (thirds of the
  /// axis by rank) or "any".
  std::string position = "any";
  std::string stage = "mature";  ///< "tender", "mature" or "old"
  /// Geometry source: "file" (OBJ/PLY/glTF/GLB mesh, or a flower
  /// description JSON built by the flower modeller), "inflorescence" (many
  /// flowers on their axes, built by the inflorescence modeller), or a
  /// built-in parametric shape "leaf", "bud", "fruit", "flower".
  std::string shape = "leaf";
  /// For "file": path as written, relative to the species file.
  std::string file;
  /// For "file": scale from the file's units to metres (0.01 for cm).
  double file_scale = 1.0;
  /// For "inflorescence": an inflorescence spec JSON (path ending in .json,
  /// relative to the species file) or a bundled preset name ("corymb",
  /// "cymose-umbel", ...; `plantkit inflorescence --list-presets`).
  std::string inflorescence;
  Eigen::Vector4f color{0.25f, 0.5f, 0.15f, 1.0f};  ///< linear RGBA
  /// Image drawn on the organ (PNG or JPEG, relative to the species file),
  /// empty for the built-in procedural texture of its organ type
  /// (modeling/texture/scene_textures.h).
  std::string texture;

  // "leaf": a blade from its length, length/width ratio, outline, midrib.
  double length = 0.06;             ///< [m] blade length (leaf, bud, fruit)
  double length_width_ratio = 2.0;  ///< blade length / greatest width
  /// "elliptic", "ovate", "obovate", "lanceolate", "linear" or "cordate".
  std::string outline = "elliptic";
  /// [deg] midrib curvature as the angle the midrib turns from base to tip
  /// (positive bends the tip down, toward -Z).
  double midrib_bend_deg = 20.0;
  int segments = 8;  ///< divisions along the blade / around a bud or fruit

  // "bud": "leaf", "flower" or "axillary" (its proportions).
  std::string bud_kind = "leaf";
  double radius = 0.003;  ///< [m] bud or fruit greatest radius

  // "fruit": profile of the surface of revolution about +X, as
  // (x along the axis [m], radius [m]) pairs from the stalk end; empty
  // means a pome of `length` and `radius`.
  std::vector<Eigen::Vector2d> profile;

  // "flower" (placeholder until a flower file is given).
  int petals = 5;
};

/// Where on an axis a rule puts organs.
struct OrganRule {
  std::string name;   ///< unique, what seasons name
  std::string organ;  ///< organ type it places (matches templates' organ)
  /// Branch types that carry it; empty means every branch type.
  std::vector<BranchType> branch_types;
  /// "all" internodes, only the "top" one, or a rank "range" (ranks from
  /// the axis top, 1 = the tip node).
  std::string nodes = "all";
  int rank_min = 1, rank_max = 1;  ///< for "range", inclusive
  int per_node = 1;                ///< organs per node, >= 1
  /// "spiral" (divergence_deg between successive nodes), "distichous"
  /// (180 deg), "opposite" (2 per node, same plane), "decussate" (2 per
  /// node, 90 deg between nodes), "whorled" (per_node around the node,
  /// successive whorls offset by half the in-whorl angle).
  std::string phyllotaxis = "spiral";
  double divergence_deg = 137.5;  ///< [deg] spiral
  /// Petiole ("handle"): organ length / petiole length and organ width /
  /// petiole radius (the seed's "ratio of organ/handle"); 0 = no petiole.
  double petiole_length_ratio = 0.0;
  double petiole_radius_ratio = 20.0;
  double max_length = 0.0;          ///< [m] size cap, 0 = none
  double length_width_ratio = 0.0;  ///< overrides the template's, 0 = keep
  /// Size by rank from the axis top: a law of the species' "laws" (its role
  /// name, y a length), else a table (one [m] per rank from 1, the last
  /// repeats), else `length` [m], else the template's own length.
  std::string size_law;
  std::vector<double> size_table;
  double length = 0.0;
  double variation_percent = 0.0;  ///< [%] seeded uniform size variation
  uint64_t seed = 1;
  /// [deg] angle of the organ's +X to the horizontal, positive up, for
  /// organs the leaf-inclination law does not set (and leaves when the
  /// species has no such law).
  double inclination_deg = 30.0;
  /// Leaves: on axes steeper than 45 deg use the species'
  /// "leaf_inclination" law at the leaf rank (the seed's rule); on flatter
  /// axes mark them for the maximum-visibility orientation.
  bool inclination_law = true;
  /// "radial" (out from the branch surface) or "axis" (along the axis
  /// direction, e.g. a terminal bud).
  std::string direction = "radial";
  /// Templates it may use (names); empty = every template of `organ`.
  std::vector<std::string> templates;
};

/// A seasonal state: which rules apply and which template stages they use.
struct SeasonSpec {
  std::string name;                 ///< e.g. "spring", "summer"
  std::vector<std::string> rules;   ///< rule names; empty = no organs
  std::vector<std::string> stages;  ///< template stages; empty = all
};

/// The canopy part of a species.
struct CanopySpec {
  std::vector<OrganTemplateSpec> templates;
  std::vector<OrganRule> rules;
  std::vector<SeasonSpec> seasons;
  std::string default_season;  ///< "" = every rule, every stage
  /// Directory of the species file (set by ReadSpecies, not written), that
  /// template files are relative to.
  std::string base_directory;

  bool empty() const { return templates.empty() && rules.empty(); }
  const OrganTemplateSpec* FindTemplate(const std::string& name) const;
  const OrganRule* FindRule(const std::string& name) const;
  const SeasonSpec* FindSeason(const std::string& name) const;
};

}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_SPECIES_CANOPY_H_
