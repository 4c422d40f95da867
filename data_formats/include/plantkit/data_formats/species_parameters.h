#ifndef PLANTKIT_DATA_FORMATS_SPECIES_PARAMETERS_H_
#define PLANTKIT_DATA_FORMATS_SPECIES_PARAMETERS_H_

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "plantkit/data_formats/branch_type.h"
#include "plantkit/data_formats/status.h"

namespace plantkit {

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
};

/// A fitted or given law: the model name understood by the fitting module
/// ("quadratic", "exp-decay", ...), its parameters by name, and the units of x
/// and y.
struct LawParameters {
  std::string model;
  std::vector<std::string> names;
  std::vector<double> values;
  std::string x_unit;  ///< e.g. "rank"
  std::string y_unit;  ///< e.g. "cm", "deg"
  /// Value of the named parameter; throws std::invalid_argument when absent.
  double Get(const std::string& name) const;
};

/// Everything a species (or cultivar) file holds. Keys of `meshing` equal the
/// `plantkit mesh` flag names without dashes ("vertical_division",
/// "convex_ratio", ...), so a species file and the command line say the same
/// thing.
struct SpeciesParameters {
  std::string name;  ///< e.g. "Malus domestica 'Braeburn'"
  std::vector<BranchTypeProperties> branch_types;
  /// Laws by role: "internode_length", "leaf_inclination", ...
  std::map<std::string, LawParameters> laws;
  std::map<std::string, double> meshing;  ///< numeric meshing parameters
  std::map<std::string, std::string>
      meshing_strings;  ///< e.g. {"posture", "bend"}
  /// Top-level JSON members we do not interpret, kept verbatim (serialized JSON
  /// text).
  std::map<std::string, std::string> extra_json;

  /// Properties of `type`, or nullptr when the file does not define it.
  const BranchTypeProperties* FindBranchType(BranchType type) const;
};

/// The seed's apple parameters: internode law p1 = -0.06, p2 = 0.821, p3
/// = 3.707 (y in cm, x the internode rank from the axis top) and the five
/// branch types with bark colours.
SpeciesParameters DefaultAppleSpecies();

/// JSON I/O. Errors name the file and the JSON path of the bad field.
Status ReadSpeciesParameters(const std::string& path,
                             SpeciesParameters* species);
Status ParseSpeciesParameters(const std::string& json_text,
                              const std::string& source_name,
                              SpeciesParameters* species);
std::string SpeciesParametersToJson(const SpeciesParameters& species);
Status WriteSpeciesParameters(const std::string& path,
                              const SpeciesParameters& species);

}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_SPECIES_PARAMETERS_H_
