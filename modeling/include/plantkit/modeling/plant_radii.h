#ifndef PLANTKIT_MODELING_PLANT_RADII_H_
#define PLANTKIT_MODELING_PLANT_RADII_H_

/// \file
/// Radii from the plant itself before the species defaults: when a file
/// carries measured radii or diameters (MTG TopDia, PlantNode::
/// radius_source kMeasured), the pipe-model tip radius is estimated from them,
/// and a lateral never starts thicker than its bearer unless both were
/// measured.
///
/// Tip radius estimate. Under the pipe model with n equal tips of radius t,
/// a node whose subtree holds N tips has r^2 = N t^2, so every measured node
/// gives t = r / sqrt(N). The estimate of a branch type is the median of
/// that over the measured nodes on axes of the type; a type without measured
/// nodes takes the median over every measured node of the plant; with no
/// measured node at all the species' values stay (and the summary says the
/// defaults were used). The exponent stays 2: fitting r^a = N t^a needs
/// measured nodes over a wide range of N on one plant, which digitized files
/// rarely have (agraf's TopDia covers a few growth units); a misfit exponent
/// would move every derived radius.

#include <map>
#include <string>
#include <vector>

#include "plantkit/data_formats/branch_type.h"
#include "plantkit/data_formats/plant_graph.h"
#include "plantkit/data_formats/status.h"
#include "plantkit/modeling/pipe_model_radii.h"

namespace plantkit {

struct PlantRadiiOptions {
  /// The pipe model (species tip radii, taper, keep or recompute).
  PipeModelOptions pipe;
  /// Estimate the tip radii from the plant's measured radii (see the file
  /// comment); false keeps the species' tip radii.
  bool tip_radii_from_plant = true;
  /// Reduce a lateral whose base comes out thicker than its bearer at the
  /// insertion (the lateral and what it bears are scaled by the same factor)
  /// unless both radii were measured.
  bool limit_laterals = true;
  /// Name of the species whose defaults are used, and the plant's own species
  /// when known (root feature "species"); a default used on another species
  /// is reported in the summary's warnings.
  std::string species_name;
  std::string plant_species;
};

struct PlantRadiiSummary {
  int measured = 0;  ///< nodes whose radius the file measured
  /// [m] tip radius used per branch type present on the plant, and whether
  /// it came from the plant ("plant") or the species ("species default").
  std::map<BranchType, double> tip_radius;
  std::map<BranchType, std::string> tip_radius_source;
  int laterals_limited = 0;  ///< laterals scaled down to their bearer
  PipeModelSummary pipe;
  std::vector<std::string> warnings;
  /// "tip radii from 41 measured nodes: trunk 0.8 mm, shoot 0.6 mm; 3
  /// laterals limited to their bearer; pipe model: ...".
  std::string BriefReport() const;
};

/// Estimates the tip radius of each branch type from the measured radii of
/// `plant` into *tip_radius (types without an estimate are absent). Returns
/// the number of measured nodes used.
int EstimateTipRadii(const PlantGraph& plant,
                     std::map<BranchType, double>* tip_radius);

/// Scales down every lateral whose first node is thicker than its bearer
/// (unless both radii are measured), with everything it bears. Returns the
/// number of laterals changed.
int LimitLateralRadii(PlantGraph* plant);

/// Tip radii from the plant, the pipe model, then the lateral limit, from
/// `input` into *output. *output may be &input (in place, the common use);
/// otherwise it becomes a copy of input with the radii. summary may be null.
/// InvalidInput (`ERROR (AssignPlantRadii): ...`, naming the bad field) on
/// invalid options, a null output or an invalid plant, and then *output is
/// left as it was.
Status AssignPlantRadii(const PlantGraph& input,
                        const PlantRadiiOptions& options,
                        PlantGraph* output,
                        PlantRadiiSummary* summary);

}  // namespace plantkit

#endif  // PLANTKIT_MODELING_PLANT_RADII_H_
