#ifndef PLANTKIT_MODELING_TEXTURE_SCENE_TEXTURES_H_
#define PLANTKIT_MODELING_TEXTURE_SCENE_TEXTURES_H_

/// \file
/// Gives a plant scene its images: every bark material ("bark_<branch type>",
/// BuildBranchMesh) and organ material ("organ_<template>", the canopy) whose
/// meshes all carry UVs gets a texture, from the species file when it names
/// one (branch type `texture`, organ template `texture`: a PNG or JPEG path
/// relative to the species file, embedded as it is) or else a procedural
/// image (procedural_texture.h) in the template's colours:
///
///   bark          BarkTexture of the branch type, REPEAT sampler (tiling
///                 mode runs v over many copies along the axis)
///   leaf, leaflet LeafTexture of the template's outline, alpha MASK,
///                 double-sided, clamped; a parametric blade's UVs become
///                 LeafImageUv's (the image is a picture of the leaf), a
///                 petiole drawn with the blade samples the midrib's base
///   flower        PetalTexture, double-sided
///   fruit, bud    FruitTexture (and any other organ)
///
/// Textured materials get a white base colour (the colour is in the image),
/// or keep theirs with a file image, which glTF then multiplies. Materials
/// already textured are left alone, so the branch scene can be textured
/// first and the organs after.

#include <cstdint>
#include <string>
#include <vector>

#include "plantkit/data_formats/scene.h"
#include "plantkit/data_formats/species.h"
#include "plantkit/data_formats/status.h"
#include "plantkit/modeling/canopy/organ_template.h"

namespace plantkit {
namespace texture {

struct SceneTextureOptions {
  /// [pixels] side of every procedural image, a power of two in [4, 4096].
  int size = 256;
  std::uint64_t seed = 1;  ///< mixed with each material's index of source
  /// False with the field and value in *error.
  bool IsValid(std::string* error) const;
};

struct SceneTextureSummary {
  int procedural = 0;      ///< images drawn
  int from_files = 0;      ///< images read from the species' files
  int materials = 0;       ///< materials given a texture
  int skipped_no_uvs = 0;  ///< materials left plain (a mesh without UVs)
  std::int64_t bytes = 0;  ///< encoded image bytes added to the scene
  /// "12 textures (10 procedural 256 px, 2 files), 1.2 MB".
  std::string BriefReport() const;
};

/// Textures `scene` as above. `templates` are the canopy's built templates
/// (for the petiole vertex count; may be empty for a branch-only scene);
/// `source` names the species in messages. InvalidInput naming the species'
/// JSON path and the file for an image that cannot be read or decoded
/// ("apple.json: /branch_types/0/texture: 'bark.png': ..."). The scene is
/// changed only on success.
Status AddSceneTextures(const Species& species,
                        const std::vector<canopy::OrganTemplate>& templates,
                        const std::string& source,
                        const SceneTextureOptions& options,
                        Scene* scene,
                        SceneTextureSummary* summary = nullptr);

/// Every texture AddSceneTextures would give a plant of `species`: one per
/// branch type of the species ("bark_<type>") and per organ template
/// ("organ_<template>"), from its files or procedural. What `plantkit
/// textures` writes out, so a user can paint over the built-in images and
/// point the species file at them.
Status SpeciesTextures(const Species& species,
                       const std::string& source,
                       const SceneTextureOptions& options,
                       std::vector<SceneTexture>* textures,
                       SceneTextureSummary* summary = nullptr);

}  // namespace texture
}  // namespace plantkit

#endif  // PLANTKIT_MODELING_TEXTURE_SCENE_TEXTURES_H_
