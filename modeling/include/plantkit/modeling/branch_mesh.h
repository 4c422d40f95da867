#ifndef PLANTKIT_MODELING_BRANCH_MESH_H_
#define PLANTKIT_MODELING_BRANCH_MESH_H_

#include <functional>
#include <string>

#include "plantkit/data_formats/plant_graph.h"
#include "plantkit/data_formats/scene.h"
#include "plantkit/data_formats/species.h"
#include "plantkit/data_formats/status.h"

namespace plantkit {

/// Shape of the axis between its nodes: "bend" follows a cubic B-spline
/// interpolating the nodes, "straight" follows the polyline.
enum class BranchPosture { kBend, kStraight };
/// Shape of an axis tip: "oblique" ends on a closed, obliquely cut cap;
/// "cuspidal" narrows the last internode to a point (a cone).
enum class TipPosture { kOblique, kCuspidal };

const char* ToString(BranchPosture posture);
bool FromString(const std::string& name, BranchPosture* posture);
const char* ToString(TipPosture tip);
bool FromString(const std::string& name, TipPosture* tip);

/// Options of BuildBranchMesh (section 4 of "Methods and tools for modeling 3D
/// plants with detailed features"). Every field has a species-file key in the
/// `meshing` section with the same name (pipeline/plant_model.h reads them).
struct BranchMeshOptions {
  BranchPosture posture = BranchPosture::kBend;
  /// Cross-sections per internode: each internode is cut into this many
  /// portions along the curve, in [1, 1000].
  int vertical_division = 4;
  /// Points per cross-section circle, in [3, 1000]. Each ring has one more
  /// vertex (the seam is duplicated so u runs from 0 to 1).
  int horizon_division = 12;
  /// Node bulge in [0, 1]: at every node inside an axis (not its base, not
  /// its tip) the radius is r * (1 + c * b(d)) with the raised cosine
  /// b(d) = (1 + cos(pi d / w)) / 2 for d < w, 0 beyond; d is the distance
  /// from the node in internode fractions (0 at the node, 1 at the next node)
  /// and w = 0.25 the bulge half-width. c = convex_ratio * min(1, l / (8 r))
  /// with l the shorter internode at the node and r its radius: dense nodes
  /// (internodes under 8 radii) swell less, so the tube does not corrugate.
  /// Only cross-sections carry the bulge, so with vertical_division < 4 only
  /// the node ring swells.
  double convex_ratio = 0.1;
  TipPosture tip = TipPosture::kOblique;
  /// [deg] angle of the oblique cut at the tip, between the cap plane and the
  /// cross-section plane, in [0, 80). The tilt is limited so the cut never
  /// reaches the previous cross-section.
  double tip_cut_angle_deg = 30.0;
  /// Close the base of the trunk with a flat cap.
  bool cap_trunk_base = true;
  /// Close the base of every branch with a flat cap. A branch starts on its
  /// bearer's axis, so the cap lies inside the bearer and does not show; it
  /// makes every axis tube a closed surface (a per-axis volume).
  bool cap_branch_bases = true;
  /// One scene node holding every axis ("branches") instead of one node per
  /// axis ("axis_<i>").
  bool merged = false;
  /// Texture coordinates per vertex: u in [0, 1] around the circumference, v
  /// along the axis by the branch type's texture_mode: "tiling" v = arc length
  /// / texture_length, "repeat" v = (arc length / axis length) *
  /// texture_repeat (BranchTypeProperties of the species).
  bool texture_coordinates = true;
  /// Radii: nodes with radius 0 (unknown) get pipe-model radii from the
  /// species' tip radii (measured radii kept) before meshing. When false, a
  /// node without radius is an error.
  bool fill_missing_radii = true;
  /// Output budget: most triangles the branch mesh may have, checked from
  /// the node counts before any vertex is allocated. Default 2 x 10^7 (about
  /// 1 GB of mesh); raise it for really large plants (CLI: --max-triangles).
  long long max_triangles = 20000000;
  /// Called with the fraction done in [0, 1] between axes; returning false
  /// cancels (summary.cancelled, scene left unchanged). May be empty.
  std::function<bool(double)> progress;

  /// False (with the field and value in *error) when a field is out of range.
  bool IsValid(std::string* error) const;
};

/// What BuildBranchMesh produced.
struct BranchMeshSummary {
  int num_axes = 0;          ///< axes of the skeleton
  int num_meshed_axes = 0;   ///< axes that became tubes
  int num_skipped_axes = 0;  ///< axes without any internode (a lone root)
  int num_radii_filled = 0;  ///< node radii taken from the pipe model
  int num_scene_nodes = 0;   ///< scene nodes added
  long long num_vertices = 0;
  long long num_triangles = 0;
  bool cancelled = false;  ///< the progress callback asked to stop
  double seconds = 0.0;    ///< [s] wall time of the meshing
  std::string BriefReport() const;
};

/// Number of triangles of one axis tube with `num_internodes` internodes
/// (>= 1): 2 h (R - 1) side triangles over R = num_internodes * v + 1
/// cross-sections, plus h for an oblique tip cap (a cuspidal tip replaces the
/// last band by a fan of h triangles to the apex: 2 h (R - 2) + h), plus h
/// for a trunk base cap. h = horizon_division, v = vertical_division.
long long BranchTubeTriangleCount(const BranchMeshOptions& options,
                                  int num_internodes,
                                  bool base_cap);

/// Meshes every axis of `plant` as a tube and appends it to *scene.
///
/// The curve of an axis runs from its insertion point (the node of the
/// bearing axis it is borne on, i.e. a point on the parent's axis, so the
/// child starts inside its parent and no gap shows) through its nodes;
/// consecutive coincident nodes are merged, and an axis left without length
/// makes no geometry (counted in num_skipped_axes, not an error).
/// Cross-sections are placed on the curve with rotation-minimizing frames
/// (double reflection, no twist), tilted where two consecutive ones would
/// cross (tight bends, short internodes on thick axes) so the tube never
/// folds through itself; the
/// radius is interpolated linearly between node radii (the insertion point
/// takes the radius of the axis' first node) and swollen at nodes by
/// convex_ratio. Normals are per vertex (analytic normals of the swept tube);
/// triangles are counter-clockwise seen from outside. Scene nodes are root
/// nodes named "axis_<i>" (i = index in PlantGraph::Axes()), each drawing its
/// own mesh (same name), tagged OrganType::kBranch with metadata branch_type,
/// order, axis_id, and one material per branch type ("bark_" + type name,
/// colour from the species). An axis whose first node has the feature
/// `colour` ("#rrggbb", sRGB) or `texture` (an image file), as a batch edit
/// sets them (skeleton_edit.h), gets its own material
/// "bark_<type>/<rrggbb>" (its bark drawn procedurally in that colour, even
/// where the species has a bark image) or "bark_<type>/.../<image file name>"
/// (Material::image_file). With `merged` there is one node and
/// mesh "branches" with the trunk's material (per-axis colours are lost).
/// Output is deterministic.
///
/// Georeferenced plants (a root beyond 1 km of the origin, e.g. UTM
/// coordinates of 5 x 10^6 m) are meshed relative to a local origin, the root
/// rounded to whole metres, so float32 vertices keep sub-millimetre steps; the
/// origin is recorded in scene->metadata["local_origin_m"] ("x y z", metres,
/// written to glTF asset extras and OBJ/PLY comments). A scene that already
/// has a local origin keeps it.
///
/// Returns kInvalidInput for invalid options (naming the field), an invalid
/// or empty plant, or a node without radius when fill_missing_radii is off.
Status BuildBranchMesh(const PlantGraph& plant,
                       const Species& species,
                       const BranchMeshOptions& options,
                       Scene* scene,
                       BranchMeshSummary* summary);

}  // namespace plantkit

#endif  // PLANTKIT_MODELING_BRANCH_MESH_H_
