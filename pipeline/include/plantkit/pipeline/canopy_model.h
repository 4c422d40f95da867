#ifndef PLANTKIT_PIPELINE_CANOPY_MODEL_H_
#define PLANTKIT_PIPELINE_CANOPY_MODEL_H_

/// \file
/// The one path from a skeleton and a species to a dressed plant, shared by
/// `plantkit canopy`, `plantkit light SKELETON` and `plantkit demo`:
///
///   plant -> BuildPlantModel (segmentation, radii, branch mesh)
///         -> organ templates (species library, files relative to it)
///         -> season (its rules and template stages)
///         -> placement (ownership, phyllotaxis, sizes, inclination law)
///         -> maximum-visibility orientation of leaves on flat axes
///         -> organs instanced into the branch scene
///
/// Laws: the species' "leaf_inclination" law (y an angle, x the leaf rank)
/// inclines leaves on axes steeper than 45 deg; each rule's size_law names a
/// law whose y is a length.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "plantkit/data_formats/plant_graph.h"
#include "plantkit/data_formats/species.h"
#include "plantkit/data_formats/status.h"
#include "plantkit/modeling/canopy/canopy_scene.h"
#include "plantkit/modeling/canopy/organ_placement.h"
#include "plantkit/modeling/canopy/organ_template.h"
#include "plantkit/pipeline/plant_model.h"

namespace plantkit {

struct CanopyOptions {
  /// Branch geometry: from PlantModelOptionsFromSpecies, then flags.
  PlantModelOptions plant;
  /// Season to dress; "" = the species' default_season, or every rule with
  /// every template stage when it has none.
  std::string season;
  uint64_t seed = 1;  ///< mixed with each rule's seed
  /// Run the maximum-visibility orientation on leaves of axes at 45 deg or
  /// less (off: they keep their rule's inclination).
  bool optimize = true;
  int hemisphere_subdivisions = 2;  ///< visibility hemisphere, in [0, 6]
  std::string visibility_engine;    ///< "" = the visibility pass's default
  long max_organs = 2000000;        ///< output budget
  /// Names the species in messages ("apple.json", "built-in species").
  std::string species_source = "species";

  bool IsValid(std::string* error) const;
};

/// What happened to one leaf.
struct CanopyLeafRecord {
  int organ = -1;          ///< index into CanopyResult::organs
  bool by_law = false;     ///< inclined by the leaf-inclination law
  bool optimized = false;  ///< oriented by the visibility pass
  int visibility_before = -1, visibility_after = -1;  ///< -1 when not run
};

struct CanopyResult {
  PlantModel model;         ///< the plant as segmented, and the scene
  PlantModelSummary plant;  ///< the branch part
  std::string season;       ///< the season dressed ("" = all rules)
  std::vector<canopy::PlacedOrgan> organs;  ///< final poses, one per organ
  std::vector<canopy::OrganTemplate> templates;
  std::map<std::string, int> counts;  ///< organs by organ name
  std::vector<CanopyLeafRecord> leaves;
  canopy::PlacementSummary placement;
  canopy::CanopySceneSummary scene;
  /// Organ images added (options.plant.textures); the bark's are in
  /// plant.textures.
  texture::SceneTextureSummary textures;
  /// Visibility pass: whether it ran, and the totals over the leaves.
  bool visibility_run = false;
  std::string visibility_note;  ///< why it did not run, when it did not
  long visibility_before = 0, visibility_after = 0;
  double placement_seconds = 0.0, visibility_seconds = 0.0;  ///< [s] wall

  /// "summer: 1,234 organs (leaf 1,000, fruit 234) on 56 axes; 800 leaves by
  /// the inclination law, 200 optimized (visibility 1,234 -> 2,345)".
  std::string BriefReport() const;
};

/// Dresses `plant`. InvalidInput naming the species source and JSON path for
/// an unknown season, an unusable law, a template file that cannot be read,
/// an impossible rule or a budget overflow; *result is written only on
/// success.
Status BuildCanopy(const PlantGraph& plant,
                   const Species& species,
                   const CanopyOptions& options,
                   CanopyResult* result);

}  // namespace plantkit

#endif  // PLANTKIT_PIPELINE_CANOPY_MODEL_H_
