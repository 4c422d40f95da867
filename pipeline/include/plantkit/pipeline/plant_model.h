#ifndef PLANTKIT_PIPELINE_PLANT_MODEL_H_
#define PLANTKIT_PIPELINE_PLANT_MODEL_H_

/// \file
/// The one geometry path of plantkit, shared by `plantkit mesh`, `plantkit
/// demo` (and next the canopy and the studio):
///
///   plant -> internode segmentation (the species' internode law)
///         -> pipe-model radii -> branch mesh -> (canopy, next)
///
/// Options come from the species file first (PlantModelOptionsFromSpecies),
/// then whatever the caller's flags override; a command never merges the two
/// its own way.

#include <functional>
#include <string>

#include "plantkit/data_formats/plant_graph.h"
#include "plantkit/data_formats/scene.h"
#include "plantkit/data_formats/species.h"
#include "plantkit/data_formats/status.h"
#include "plantkit/modeling/branch_mesh.h"
#include "plantkit/modeling/internode_segmentation.h"
#include "plantkit/modeling/pipe_model_radii.h"
#include "plantkit/modeling/plant_radii.h"
#include "plantkit/modeling/texture/scene_textures.h"

namespace plantkit {

/// Stages of BuildPlantModel, in order.
enum class PlantModelStage { kSegmentation, kRadii, kBranchMesh };
/// "segmentation", "radii", "branch_mesh".
const char* ToString(PlantModelStage stage);

/// Radii before meshing: keep the input's (pipe model where missing) or
/// recompute all of them with the pipe model.
enum class RadiiMode { kKeep, kPipe };
/// "keep", "pipe".
const char* ToString(RadiiMode mode);
bool FromString(const std::string& name, RadiiMode* mode);

struct PlantModelOptions {
  /// Segment the axes into internodes first (species "segmentation/mode" not
  /// "none", or a flag). Off: the nodes are meshed as read.
  bool segment = false;
  /// Mode, law and variation of the segmentation. PlantModelOptionsFromSpecies
  /// sets `law` from the species' internode_length law.
  InternodeSegmentationOptions segmentation;
  RadiiMode radii = RadiiMode::kKeep;
  /// Tip radii and taper; keep_measured_radii is set from `radii`.
  PipeModelOptions pipe;
  /// Its progress member is ignored: use `progress` below.
  BranchMeshOptions mesh;
  /// Bark images (and, in BuildCanopy, organ images) from the species' files
  /// or procedural (modeling/texture/scene_textures.h). Off: the scene has no
  /// texture and writes the same bytes as before textures existed.
  bool textures = false;
  texture::SceneTextureOptions texture;
  /// Names the species in messages (PlantModelOptionsFromSpecies sets it).
  std::string species_source = "species";
  /// Called with the stage and the overall fraction done in [0, 1]; returning
  /// false cancels (Status kUnavailable "cancelled", no output). May be empty.
  std::function<bool(PlantModelStage stage, double fraction)> progress;

  /// False with the bad field ("mesh.horizon_division = 2 (...)").
  bool IsValid(std::string* error) const;
};

/// Options from a species file: segmentation (mode, lengths, variation, seed
/// and the internode_length law, converted to a function once), meshing
/// (every key of its "meshing" section, "radii" and "taper" included) and
/// the branch types' tip radii. InvalidInput naming the species' path when a
/// law is needed and unusable (e.g. an internode law in degrees).
/// `source` names the species file in messages.
Status PlantModelOptionsFromSpecies(const Species& species,
                                    const std::string& source,
                                    PlantModelOptions* options);

/// Sets options->segmentation.law from the species' internode_length law
/// (the seed's quadratic when the species has none). Called by
/// PlantModelOptionsFromSpecies; exposed for a caller that turns segmentation
/// on after building the options.
Status SetInternodeLawFromSpecies(const Species& species,
                                  const std::string& source,
                                  PlantModelOptions* options);

struct PlantModel {
  PlantGraph plant;  ///< after segmentation, with the radii the mesh used
  Scene scene;       ///< branch tubes (one node per axis, or merged)
};

struct PlantModelSummary {
  bool segmented = false;
  InternodeSegmentationSummary segmentation;  ///< when segmented
  PipeModelSummary radii;
  /// Tip radii estimated from the plant's measured radii, laterals limited to
  /// their bearer, species-default warnings (modeling/plant_radii.h).
  PlantRadiiSummary plant_radii;
  BranchMeshSummary mesh;
  texture::SceneTextureSummary textures;  ///< when options.textures
  /// "young_apple: 21 -> 164 nodes (allometric), 19 radii from the pipe
  /// model, 13 axes, 12,345 triangles".
  std::string BriefReport() const;
};

/// Runs the pipeline on `input`. InvalidInput for invalid options (naming
/// the field), an empty or invalid plant, or a plant that yields no
/// triangle; kUnavailable when cancelled. *model is written only on success.
Status BuildPlantModel(const PlantGraph& input,
                       const Species& species,
                       const PlantModelOptions& options,
                       PlantModel* model,
                       PlantModelSummary* summary);

}  // namespace plantkit

#endif  // PLANTKIT_PIPELINE_PLANT_MODEL_H_
