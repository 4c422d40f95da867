#ifndef PLANTKIT_DATA_FORMATS_PLY_SKELETON_H_
#define PLANTKIT_DATA_FORMATS_PLY_SKELETON_H_

/// \file
/// A PlantGraph as a PLY graph (skeleton), the layout CloudCompare, MeshLab
/// and Easy3D users expect for skeletons:
///
///   ply
///   format ascii 1.0                (or binary_little_endian 1.0)
///   comment plantkit skeleton v1, units m, Z up
///   element vertex N                one per node, in PlantGraph order
///   property double x               [m]
///   property double y
///   property double z
///   property double radius          [m], 0 = unknown
///   property int branch_type        static_cast<int>(BranchType)
///   element edge M                  one per non-root node: parent -> node
///   property int vertex1            parent index
///   property int vertex2            child index
///   property uchar edge_type        0 = successor ('<'), 1 = branch ('+')
///   element organ K                 only when the plant has organs
///   property int vertex             bearing node (vertex index)
///   property uchar organ_type       static_cast<int>(OrganType) (0 = leaf)
///   property double x, y, z         [m] insertion point
///   property double qw, qx, qy, qz  orientation (unit quaternion)
///   property double length, width   [m], 0 = unknown
///   end_header
///
/// Reading accepts any property order, the PLY scalar types (char/int8 ...
/// double/float64), ascii, binary_little_endian and binary_big_endian, other
/// elements and properties (skipped; e.g. faces or colours), edges as
/// `vertex1 vertex2` or `property list ... vertex_indices` (Easy3D). Without
/// `radius` radii are 0; without `branch_type` the types follow the branch
/// order (DefaultBranchTypeForOrder); without `edge_type` the first edge out of
/// a vertex is its successor and further ones are branches. The vertices may
/// be in any order (they are renumbered parent-first from the root, the one
/// vertex without an incoming edge); the graph must be a tree.
/// Labels and features are not stored, nor the organs' measured points and
/// angles (use PlantGraph JSON for those). Readers that do not know the organ
/// element (MeshLab, CloudCompare) skip it.

#include <string>

#include "plantkit/data_formats/plant_graph.h"
#include "plantkit/data_formats/ply_encoding.h"
#include "plantkit/data_formats/status.h"

namespace plantkit {

// PlyEncoding: plantkit/data_formats/ply_encoding.h (shared with the other PLY
// writer).

/// All or nothing (WriteFileAtomically). InvalidInput for an empty or invalid
/// graph. ASCII numbers are written with 17 significant digits (exact).
Status WritePlySkeleton(const std::string& path,
                        const PlantGraph& graph,
                        PlyEncoding encoding = PlyEncoding::kAscii);
/// The file contents (binary data for kBinaryLittleEndian).
Status PlySkeletonToString(const PlantGraph& graph,
                           PlyEncoding encoding,
                           std::string* contents);

/// Errors name the file and, in ASCII data and the header, the line
/// ("tree.ply:14: expected 5 values, got 3").
Status ParsePlySkeleton(const std::string& contents,
                        const std::string& source_name,
                        PlantGraph* graph);
Status ReadPlySkeleton(const std::string& path, PlantGraph* graph);

}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_PLY_SKELETON_H_
