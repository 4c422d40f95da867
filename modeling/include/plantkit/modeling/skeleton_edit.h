#ifndef PLANTKIT_MODELING_SKELETON_EDIT_H_
#define PLANTKIT_MODELING_SKELETON_EDIT_H_

/// \file
/// Editing a 3D skeleton, the seed's section 3.3 (Figures 5-6): the node mode
/// (move one node), the line mode (copy, move or delete one branch: the axis
/// alone) and the group mode (copy, move, rotate, scale or delete a branch
/// with all its sub-branches), batch property changes for every branch of a
/// type, and cluster branches added in batch along a branch. Works on any
/// PlantGraph (sketched, digitized, MTG, point cloud) through the graph's
/// edit primitives, so node ids stay stable across edits.
///
/// An edit script is a list of steps; replaying it without its last step
/// gives exactly the state before that step (undo by replay). Nodes are named
/// by their id (PlantGraph::id_of); a graph read from a file has id = index.
/// A "branch" is named by any node of its axis.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "plantkit/data_formats/branch_type.h"
#include "plantkit/data_formats/plant_graph.h"
#include "plantkit/data_formats/status.h"

namespace plantkit {

enum class SkeletonEditOp {
  kMoveNode,            ///< node mode: move one node (to or by)
  kCopyBranch,          ///< line mode: copy the axis alone
  kMoveBranch,          ///< line mode: translate the axis alone
  kDeleteBranch,        ///< line mode: delete an axis that bears no branch
  kCopyGroup,           ///< group mode: copy the axis with its sub-branches
  kMoveGroup,           ///< group mode: translate the subtree
  kRotateGroup,         ///< group mode: rotate the subtree about its base
  kScaleGroup,          ///< group mode: scale the subtree about its base
  kDeleteGroup,         ///< group mode: delete the subtree
  kSetType,             ///< batch: every branch of a type gets another type
  kSetProperty,         ///< batch: colour, texture, organs or radius by type
  kAddClusterBranches,  ///< batch: short branches spread along a branch
};

/// "move_node", "copy_branch", ... (the script's "op" names).
const char* ToString(SkeletonEditOp op);
bool FromString(const std::string& name, SkeletonEditOp* op);

/// One step. Which fields matter depends on op (see the script format in
/// docs/sketch_format.md).
struct SkeletonEdit {
  SkeletonEditOp op = SkeletonEditOp::kMoveNode;
  int node = -1;  ///< node id: the node, or any node of the branch
  /// kMoveNode: the new position when `absolute`, else the displacement;
  /// kMove*/kCopy*: the displacement [m].
  Eigen::Vector3d vector = Eigen::Vector3d::Zero();
  bool absolute = false;
  /// kCopy*: the node id of the new bearer; -1 = the original bearer.
  int bearer = -1;
  /// kRotateGroup and kCopy*: rotation axis (zero = the bearer's tangent at
  /// the insertion) and angle [deg] about the branch base.
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  double angle_deg = 0.0;
  double factor = 1.0;  ///< kScaleGroup: > 0, lengths and radii
  /// kSetType / kSetProperty: the branches of this type ...
  BranchType branch_type = BranchType::kShoot;
  BranchType new_type = BranchType::kShoot;  ///< kSetType
  /// kSetProperty: "colour" (#rrggbb, sRGB), "texture" (an image file,
  /// absolute or relative to the working directory), "organs" ("none" or the
  /// comma-separated organ types that may grow, e.g. "leaf,fruit") or
  /// "radius" (metres, every node of the branch; kept like a measurement, 0
  /// hands it back to the pipe model). Non-geometric properties go to node
  /// features ("colour", "texture", "organs") of every node of the branch:
  /// BuildBranchMesh gives such an axis its own material and image, the
  /// canopy places on a node only the organ types its "organs" names.
  std::string property;
  std::string value;
  /// kAddClusterBranches: count, length [m], angle to the bearer [deg],
  /// divergence between successive clusters [deg], their type, and the span
  /// of the bearer they cover as fractions of its length from the base.
  int count = 0;
  double length = 0.0;
  double divergence_deg = 137.5;
  BranchType cluster_type = BranchType::kLeafClusterBranch;
  double from = 0.1;
  double to = 1.0;
};

struct SkeletonEditSummary {
  int nodes_added = 0;
  int nodes_removed = 0;
  int nodes_moved = 0;
  int branches_changed = 0;
};

/// Applies one step. A broken step (unknown node, the trunk deleted, scale
/// <= 0, ...) is kInvalidInput and leaves the graph unchanged.
Status ApplySkeletonEdit(const SkeletonEdit& edit,
                         PlantGraph* graph,
                         SkeletonEditSummary* summary = nullptr);

/// JSON script: {"steps": [{"op": "move_node", "node": 4, "by": [0, 0, 0.1]},
/// ...]}. Errors name the file and the step ("steps[2].factor").
Status ParseSkeletonEditScript(const std::string& json_text,
                               const std::string& source_name,
                               std::vector<SkeletonEdit>* steps);
Status ReadSkeletonEditScript(const std::string& path,
                              std::vector<SkeletonEdit>* steps);

/// Applies steps[0, count) in order (count < 0: all). Errors name the step:
/// "steps[3] (rotate_group): node 99 does not exist". On error the graph is
/// left as it was before the script.
Status ApplySkeletonEditScript(const std::vector<SkeletonEdit>& steps,
                               int count,
                               const std::string& source_name,
                               PlantGraph* graph,
                               SkeletonEditSummary* summary = nullptr);

}  // namespace plantkit

#endif  // PLANTKIT_MODELING_SKELETON_EDIT_H_
