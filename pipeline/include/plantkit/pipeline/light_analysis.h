#ifndef PLANTKIT_PIPELINE_LIGHT_ANALYSIS_H_
#define PLANTKIT_PIPELINE_LIGHT_ANALYSIS_H_

/// \file
/// What `plantkit light` computes for a dressed plant: each leaf's visibility
/// count before and after the maximum-visibility orientation, and STAR over
/// the turtle sky before and after, from the leaf organ nodes of a scene
/// (read from a GLB/glTF, or built by BuildCanopy from a skeleton).
///
/// A leaf is a node tagged organ = leaf with its mesh, plus the meshes of
/// untagged nodes below it (a glTF mesh with several primitives). Its world
/// transform is split into insertion (translation), orientation (rotation)
/// and the scale, which is baked into the leaf's shape. The leaf turns about
/// its insertion. Which leaves the visibility pass turns: those on an axis
/// inclined <= 45 deg, read from the leaf's "branch_inclination_deg" or its
/// axis node's "inclination_deg" (what BuildCanopy writes); every leaf when
/// no node says.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "plantkit/data_formats/scene.h"
#include "plantkit/data_formats/status.h"
#include "plantkit/data_formats/triangle_mesh.h"
#include "plantkit/modeling/canopy/leaf_visibility.h"
#include "plantkit/modeling/canopy/light_figures.h"

namespace plantkit {

/// One leaf organ node of a scene, in world space.
struct SceneLeaf {
  int node = -1;       ///< index into Scene::nodes
  std::string name;    ///< the node's name
  int axis = -1;       ///< "axis" extra, -1 when absent
  int rank = -1;       ///< "rank" extra, -1 when absent
  TriangleMesh shape;  ///< [m] in the leaf frame, scale baked in
  Eigen::Vector3d insertion = Eigen::Vector3d::Zero();  ///< [m] world
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d centre_local = Eigen::Vector3d::Zero();  ///< area centroid
  bool optimize = true;
};

/// The leaves of `scene` and, as the skeleton stand-in for the hemisphere,
/// the world vertices of its branch-tagged nodes (may be empty).
/// InvalidInput naming `source` when the scene has no leaf with triangles.
Status LeavesFromScene(const Scene& scene,
                       const std::string& source,
                       std::vector<SceneLeaf>* leaves,
                       std::vector<Eigen::Vector3d>* branch_points);

/// Area-weighted centroid of the triangles (the first vertex when none has
/// an area): the point of a leaf its visibility is counted from.
Eigen::Vector3d LeafAreaCentroid(const TriangleMesh& mesh);

struct LightAnalysisOptions {
  LeafVisibilityOptions visibility;
  LightFiguresOptions figures;
  /// Run the visibility pass (false: "after" equals "before").
  bool optimize = true;
  bool IsValid(std::string* error) const;
};

struct LightAnalysis {
  std::vector<SceneLeaf> leaves;  ///< orientations after the pass
  LeafVisibilitySummary visibility;
  LightFigures before, after;  ///< STAR at the input and at the final poses
};

/// Counts, optimizes (when asked) and computes the light figures.
/// `skeleton_points` [m] sets the hemisphere (the leaves when empty).
/// InvalidInput for bad options (naming the field).
Status AnalyzeLight(std::vector<SceneLeaf> leaves,
                    const std::vector<Eigen::Vector3d>& skeleton_points,
                    const LightAnalysisOptions& options,
                    LightAnalysis* analysis);

/// `scene` with every analysed leaf node turned to its new orientation (local
/// rotation = parent's world rotation^-1 * new world rotation; translation
/// and scale kept).
void ApplyLeafOrientations(const std::vector<SceneLeaf>& leaves, Scene* scene);

}  // namespace plantkit

#endif  // PLANTKIT_PIPELINE_LIGHT_ANALYSIS_H_
