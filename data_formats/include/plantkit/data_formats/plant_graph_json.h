#ifndef PLANTKIT_DATA_FORMATS_PLANT_GRAPH_JSON_H_
#define PLANTKIT_DATA_FORMATS_PLANT_GRAPH_JSON_H_

/// \file
/// PlantGraph as JSON, lossless (every field of every node). Layout:
///
///   {
///     "format": "plantkit.plant_graph",
///     "version": 1,
///     "units": "m",
///     "nodes": [
///       {"id": 0, "position": [0.0, 0.0, 0.0], "radius": 0.01, "parent": -1,
///        "edge": "successor", "branch_type": "trunk", "label": "",
///        "features": {"digitizer_line": "7"}},
///       {"id": 1, "position": [0.005, 0.003, 0.16], "radius": 0.0,
///        "parent": 0, "edge": "successor", "branch_type": "trunk", ...}
///     ]
///   }
///
/// * nodes are in PlantGraph order (a parent before its children); "id" is the
///   index and must equal it;
/// * position [m] Z up, radius [m] (0 = unknown), parent -1 for the root only;
/// * edge: "successor" (MTG '<', same axis) or "branch" ('+', starts an axis);
///   the reader also accepts "<" and "+";
/// * branch_type: ToString(BranchType) ("trunk", "main_branch", ...,
///   "user_<n>");
/// * label, features (string -> string) are optional when reading;
/// * a reader rejects another "format", a version above 2, or "units" other
///   than "m". Numbers are written with round-trip precision.
///
/// Version 2 (written only when the graph needs it: ids that differ from the
/// indices after edits, typed attributes, organs or MTG complexes; a plain
/// graph is written as version 1, byte for byte as before):
///
/// * "id" is the node's stable NodeId (required), "parent" the parent's id;
///   the nodes are still listed parent first. Ids are below
///   8 * (number of nodes) + 2^20.
/// * optional node keys: "radius_source" ("measured" | "derived"),
///   "position_source" ("interpolated" | "extrapolated" | "derived"; absent
///   = "measured"), "measured_length" [m], "inclination" [rad],
///   "azimuth" [rad], "complex" (index into "complexes").
/// * "organs": [{"id", "type" (leaf | leaflet | bud | flower | fruit |
///   inflorescence | other), "node" (node id), "position" [m],
///   "orientation" [w, x, y, z] (unit quaternion), "length" [m], "width" [m],
///   optional "template", "size_source", "pose_source", "stage", "label",
///   "tip" [m], "width_point" [m], "normal", "inclination" [rad],
///   "azimuth" [rad], "roll" [rad], "features"}]; organ ids are below
///   4 * (number of organs) + 4097.
/// * "complexes": [{"scale", "label", "complex", "edge", "parent",
///   "features"}]: the coarser MTG scales (PlantComplex), by index.
///
/// Version 1 files read as before (ids equal the indices).

#include <ostream>
#include <string>

#include "plantkit/data_formats/plant_graph.h"
#include "plantkit/data_formats/status.h"

namespace plantkit {

/// "plantkit.plant_graph"
extern const char kPlantGraphJsonFormat[];
/// The highest version read (2); version 1 is still read and written.
constexpr int kPlantGraphJsonVersion = 2;

/// The JSON text (pretty-printed with `indent` spaces; -1 for one line).
/// InvalidInput when the graph is not valid (PlantGraph::IsValid).
Status PlantGraphToJson(const PlantGraph& graph,
                        std::string* json,
                        int indent = 1);
Status WritePlantGraphJson(const PlantGraph& graph, std::ostream& out);
/// All or nothing (WriteFileAtomically).
Status WritePlantGraphJson(const std::string& path, const PlantGraph& graph);

/// Parses the JSON. Errors name source_name and, for syntax errors, the line
/// ("plant.json:3: syntax error ..."), for bad fields the node
/// ("plant.json: nodes[4].parent: 7 is not before node 4").
Status ParsePlantGraphJson(const std::string& text,
                           const std::string& source_name,
                           PlantGraph* graph);
Status ReadPlantGraphJson(const std::string& path, PlantGraph* graph);

}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_PLANT_GRAPH_JSON_H_
