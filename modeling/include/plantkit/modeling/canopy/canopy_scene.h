#ifndef PLANTKIT_MODELING_CANOPY_CANOPY_SCENE_H_
#define PLANTKIT_MODELING_CANOPY_CANOPY_SCENE_H_

/// \file
/// Placed organs into a scene, instanced: each (template, petiole) pair is
/// one pool mesh that every organ node of that template references (glTF:
/// one mesh, many nodes; EXT_mesh_gpu_instancing when the writer is asked).
/// Organ nodes hang under their axis node (plant -> axes -> organs) when the
/// branch scene has one per axis, else under one "organs" group node. Each
/// organ node carries the typed organ tag and, in its metadata (glTF
/// extras): "template", "stage" (strings) and "rank", "axis",
/// "inclination_deg", "branch_inclination_deg" (of the bearing axis, 0.001
/// deg) (numbers); a user-defined
/// organ keeps its name under "organ". A multi-part template is one pool
/// mesh and one material ("organ_<template>/<part>") per part: the organ
/// node draws the first part, and each further part is an untagged child
/// node ("<organ node>/<part>") in the organ's frame. An inflorescence's
/// organ node also holds "flowers" (its flower count).

#include <cstdint>
#include <vector>

#include "plantkit/data_formats/scene.h"
#include "plantkit/data_formats/species_canopy.h"
#include "plantkit/data_formats/status.h"
#include "plantkit/modeling/canopy/organ_placement.h"
#include "plantkit/modeling/canopy/organ_template.h"

namespace plantkit {
namespace canopy {

struct CanopySceneSummary {
  int pool_meshes = 0;                  ///< organ meshes added to the pool
  std::int64_t organ_nodes = 0;         ///< organ nodes added
  std::int64_t stored_triangles = 0;    ///< organ triangles in the pool
  std::int64_t expanded_triangles = 0;  ///< organ triangles drawn
};

/// The pool mesh of `templ` with a petiole of length organ / length_ratio
/// and radius width / radius_ratio (length_ratio 0: the template as is).
TriangleMesh TemplateWithPetiole(const OrganTemplate& templ,
                                 double length_ratio,
                                 double radius_ratio);

/// The parts of `templ` with the same petiole as TemplateWithPetiole, as its
/// own last part "petiole" (a single-mesh template: one part, that mesh).
std::vector<OrganPart> TemplatePartsWithPetiole(const OrganTemplate& templ,
                                                double length_ratio,
                                                double radius_ratio);

/// Appends the organs to `scene` (its branch nodes and metadata kept; a
/// "local_origin_m" of a georeferenced branch mesh is honoured). Organ
/// positions in the plant frame. InvalidInput when an organ names a template
/// or rule out of range.
Status AddOrgansToScene(const CanopySpec& canopy,
                        const std::vector<OrganTemplate>& templates,
                        const std::vector<PlacedOrgan>& organs,
                        Scene* scene,
                        CanopySceneSummary* summary = nullptr);

}  // namespace canopy
}  // namespace plantkit

#endif  // PLANTKIT_MODELING_CANOPY_CANOPY_SCENE_H_
