#ifndef PLANTKIT_DATA_FORMATS_SPECIES_H_
#define PLANTKIT_DATA_FORMATS_SPECIES_H_

/// \file
/// The species file: everything that makes a plant of one species (or
/// cultivar) out of a skeleton. One type, `Species`, read and written here
/// only; docs/species_format.md is the schema (version 2).
///
/// Sections (JSON members of the top-level object):
///   "format": "plantkit-species", "version": 2   -- written by WriteSpecies
///   "name"           display name of the species or cultivar
///   "branch_types"   [ {type, name, color, tip_radius, texture, ...} ]
///   "laws"           { role: {model, params, param_order, x_unit, y_unit} }
///   "segmentation"   internode segmentation of coarse axes (mode, ...)
///   "meshing"        branch-mesh and pipe-model parameters (flag names)
///   "organs"         organ templates and placement rules (species_canopy.h)
///   "seasons"        seasonal states: rules and template stages per season
///   "default_season" the season used when none is asked
///   "extensions"     free-form object for other tools, kept verbatim
///
/// Units: laws are held in SI (y in metres or radians) and each declares the
/// unit its file values are in (`y_unit`); ReadSpecies converts once on
/// reading, WriteSpecies converts back to the declared unit, so a file written
/// in centimetres stays in centimetres.
///
/// Version 1 files (no "version" member, written before the schema) still
/// read: their unknown top-level members and unknown "meshing" keys go to
/// `extensions` instead of being errors. In version 2 any unknown key is an
/// error naming its JSON path.
///
/// Adding a section (e.g. typed organ rules for the canopy): add its struct
/// below and a member of Species, parse it in species.cc's ParseSection table
/// (the JsonPathReader helper of src/json_path_reader.h names paths in
/// errors), write it in SpeciesToJson, document it in docs/species_format.md
/// and bump kSpeciesSchemaVersion only if old readers would misread the file.

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "plantkit/data_formats/branch_type.h"
#include "plantkit/data_formats/species_canopy.h"
#include "plantkit/data_formats/status.h"

namespace plantkit {

/// Schema version WriteSpecies writes; ReadSpecies reads 1 and 2.
constexpr int kSpeciesSchemaVersion = 2;

/// Properties of one branch type (the seed's trunk, main branch, ... or a
/// species-defined one).
struct BranchTypeProperties {
  BranchType type = BranchType::kTrunk;
  std::string name;  ///< display name; defaults to ToString(type)
  Eigen::Vector4f color{0.45f, 0.32f, 0.22f,
                        1.0f};  ///< linear RGBA of the bark
  double tip_radius =
      0.002;            ///< [m] radius at the axis tip, start of the pipe model
  std::string texture;  ///< bark image file, empty for none
  /// Texture mapping along the axis: "tiling" repeats every `texture_length`
  /// metres, "repeat" stretches `texture_repeat` copies over the whole axis.
  std::string texture_mode = "tiling";
  double texture_length = 0.1;  ///< [m] for "tiling"
  double texture_repeat = 1.0;  ///< copies per axis, for "repeat"
  /// Stroke colours ("#rrggbb", lower case) a sketch draws this type with:
  /// a stroke of one of them without a branch-type class is this type
  /// (`--colour-type` flags win).
  std::vector<std::string> sketch_colours;
};

/// A law y = f(x; p) of one role ("internode_length", "leaf_inclination"),
/// named by the fitting module's model ("quadratic", "exp-decay", ...).
/// Values are SI: a parameter carrying y is in metres (lengths) or radians
/// (angles). Make one with MakeLaw(), which converts from the declared unit.
struct Law {
  std::string model;
  std::vector<std::string> names;  ///< parameter names, the model's order
  std::vector<double> values;      ///< SI values, one per name
  std::string x_unit = "rank";     ///< unit of x, as declared (not converted)
  /// SI unit of y: "m", "rad", or the declared unit when it is not a length
  /// or an angle (kept as is, e.g. "1", "count").
  std::string y_unit;
  /// Unit of y in the file ("cm", "deg", "m", ...); WriteSpecies writes the
  /// values in it.
  std::string file_y_unit;
  /// The values as the file (or fit) gave them, in file_y_unit; WriteSpecies
  /// writes one verbatim while it still converts to its SI value.
  std::vector<double> file_values;

  /// SI value of the named parameter; throws std::invalid_argument when absent.
  double Get(const std::string& name) const;
};

/// How y of a built-in model scales: for each parameter, the power of y in
/// its unit (1 for amplitudes and offsets, 0 for rates, exponents and
/// positions on x). False for a model this table does not know. The fitting
/// module's ParameterInfo units say the same ("[y]", "[y]/[x]", "1/[x]");
/// tests/pipeline checks the two agree.
bool LawYPowers(const std::string& model, std::vector<int>* powers);

/// A law from values given in `declared_y_unit` (mm, cm, m, in, deg, rad or
/// a unit that is neither a length nor an angle), converted to SI once.
/// InvalidInput (naming `where`) when names and values differ in number, a
/// value is not finite, or a length/angle unit is declared for a model whose
/// parameter scaling is unknown.
Status MakeLaw(const std::string& model,
               const std::vector<std::string>& names,
               const std::vector<double>& declared_values,
               const std::string& x_unit,
               const std::string& declared_y_unit,
               const std::string& where,
               Law* law);

/// Internode segmentation of coarse axes before meshing. Unset fields keep
/// the segmentation's defaults (modeling/internode_segmentation.h).
struct SegmentationParameters {
  /// "none" (keep the nodes as read), "equal" or "allometric" (the
  /// internode_length law).
  std::optional<std::string> mode;
  std::optional<double> internode_length;  ///< [m] equal mode
  std::optional<int> internode_count;      ///< equal mode, per axis
  std::optional<int> max_internodes_per_axis;
  std::optional<double> variation_percent;  ///< [%] in [0, 100)
  std::optional<uint64_t> seed;
  std::optional<bool> keep_branch_nodes;
};

/// Branch-mesh and pipe-model parameters; keys equal the `plantkit mesh`
/// flag names with underscores. Unset fields keep the stage defaults.
struct MeshingParameters {
  std::optional<std::string> posture;  ///< "bend" or "straight"
  std::optional<int> vertical_division;
  std::optional<int> horizon_division;
  std::optional<double> convex_ratio;
  std::optional<std::string> tip;           ///< "oblique" or "cuspidal"
  std::optional<double> tip_cut_angle_deg;  ///< [deg]
  std::optional<bool> cap_trunk_base;
  std::optional<bool> cap_branch_bases;
  std::optional<bool> merged;
  std::optional<bool> texture_coordinates;
  std::optional<bool> fill_missing_radii;
  std::optional<std::string> radii;  ///< "keep" or "pipe"
  std::optional<double> taper;       ///< [m per m] >= 0
};

/// Everything a species (or cultivar) file holds.
struct Species {
  int version = kSpeciesSchemaVersion;  ///< schema version the file had
  std::string name;                     ///< e.g. "Malus domestica 'Braeburn'"
  std::vector<BranchTypeProperties> branch_types;
  /// Laws by role: "internode_length", "leaf_inclination", ...
  std::map<std::string, Law> laws;
  SegmentationParameters segmentation;
  MeshingParameters meshing;
  /// Organ templates, placement rules and seasons (the canopy).
  CanopySpec canopy;
  /// Members for other tools (and a version-1 file's unknown keys, by key:
  /// "meshing.<key>" for its meshing section), serialized JSON text.
  std::map<std::string, std::string> extensions;

  /// Properties of `type`, or nullptr when the file does not define it.
  const BranchTypeProperties* FindBranchType(BranchType type) const;
  /// The law of `role`, or nullptr.
  const Law* FindLaw(const std::string& role) const;
};

/// Role names of the laws the pipeline reads.
constexpr char kInternodeLengthLaw[] = "internode_length";
constexpr char kLeafInclinationLaw[] = "leaf_inclination";

/// The seed's apple: internode law p1 = -0.06, p2 = 0.821, p3 = 3.707 with y
/// in cm (declared so; held as -0.0006, 0.00821, 0.03707 m) and x the
/// internode rank from the axis top, and the five branch types with bark
/// colours and tip radii.
Species DefaultAppleSpecies();

/// JSON I/O. Errors name the file and the JSON path of the bad member
/// ("apple.json: /meshing/vertical_division: must be an integer").
Status ReadSpecies(const std::string& path, Species* species);
Status ParseSpecies(const std::string& json_text,
                    const std::string& source_name,
                    Species* species);
/// Version-2 JSON, laws in their declared units.
std::string SpeciesToJson(const Species& species);
/// Written atomically: an existing file is replaced only when complete.
Status WriteSpecies(const std::string& path, const Species& species);

}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_SPECIES_H_
