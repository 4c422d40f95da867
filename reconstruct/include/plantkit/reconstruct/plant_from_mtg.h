#ifndef PLANTKIT_RECONSTRUCT_PLANT_FROM_MTG_H_
#define PLANTKIT_RECONSTRUCT_PLANT_FROM_MTG_H_

// PlantGraph from an MTG document, with the AMAPmod/OpenAlea PlantFrame rules:
// XX YY ZZ are the TOPS of the components, the base of a component is the top
// of its father; components without coordinates are interpolated along their
// axis (evenly per vertex, as OpenAlea's PlantFrame, or by index increments,
// AMAPmod "UseAxisIndexes") and trailing ones are extrapolated with the last
// segment. Placed nodes are flagged PositionSource::kInterpolated /
// kExtrapolated in the graph.
//
// What a node is: one PlantGraph node per MTG vertex of the chosen scale (the
// top of that internode), plus the root, the base of the first internode. A
// branch's first node has the bearing vertex's node as parent (an insertion
// point is its parent's node), so `nodes` = graph.size() and `axes` =
// graph.Axes().size() (every '+' axis and the trunk, trunk order 0), as the
// CLI's `info` counts them.
//
// The coarser scales: every vertex of the plant above the node scale (the
// plant, axes, growth units ...) becomes a PlantComplex with its label, scale,
// complex, parent and edge as the document has them, its XX YY ZZ and
// diameter (converted like the nodes') and its other features as written;
// each node names the complex its vertex is a component of. WriteMtg writes
// them back, so `reconstruct X.mtg -o Y.mtg` keeps the decomposition.
//
// The root: the trunk's first component has no father, so, as PlantFrame
// does, the root takes the XX YY ZZ of the nearest complex that has them
// (agraf: U94 at 0,0,0); without one it is the origin (0,0,0) and the summary
// says so.

#include <map>
#include <string>
#include <vector>

#include "plantkit/data_formats/dressing_file.h"
#include "plantkit/data_formats/mtg.h"
#include "plantkit/data_formats/plant_graph.h"
#include "plantkit/data_formats/status.h"

namespace plantkit {

/// How unknown positions are spread along an axis between two known tops.
enum class MtgInterpolation {
  /// Weighted by index increments (AMAPmod LengthAlgo UseAxisIndexes): for
  /// U3<U8<U14<U15 with U3, U15 known, U8 gets 5/12 of the distance. On an
  /// index decrease the increment counts from 0 (also for the first vertex
  /// of an axis, measured from its base). Equal to kHomogeneous on `E6<<E10`
  /// ranges.
  kAxisIndexes,
  /// Equal steps (OpenAlea's compute_missing_points).
  kHomogeneous,
};

/// "axis_indexes", "homogeneous".
const char* ToString(MtgInterpolation interpolation);
bool FromString(const std::string& name, MtgInterpolation* interpolation);

/// Where a PlantGraph node's position came from.
enum class MtgPlacement {
  kRoot,          ///< the root: a complex's XX YY ZZ, or the origin
  kMeasured,      ///< the vertex's own XX YY ZZ
  kInterpolated,  ///< between two known tops on its axis (or base and top)
  kExtrapolated,  ///< after the last known top of its axis, by the last step
  /// On an axis without any XX YY ZZ of its own, a vertex bearing a coarser
  /// unit that has them (the unit's first component's father): digitized
  /// files write a unit's insertion point on the unit ("+B96/E1+D96" with XX
  /// on D96, agraf line 701), which is the top of its bearer. Used only to
  /// place axes that would otherwise be left out.
  kBranchBase,
};

/// "root", "measured", "interpolated", "extrapolated", "branch_base".
const char* ToString(MtgPlacement placement);

struct PlantFromMtgOptions {
  /// Scale of the vertices that become nodes; -1 (default): the finest scale
  /// whose vertices carry XX YY ZZ (agraf: 3, the internodes E and flowers F).
  int scale = -1;
  /// If not empty, only vertices of these classes become nodes (e.g. {"E"} to
  /// leave agraf's flowers F out); a vertex of another class at the scale is
  /// left out with what it bears.
  std::vector<std::string> classes;
  /// Which plant (scale-1 vertex) to build, by its label index (P1 -> 1); -1
  /// (default): the first plant of the file.
  int plant_index = -1;
  /// Unit of XX YY ZZ when the file declares none: "mm", "cm", "m", "in", or
  /// "auto" (default): mm, the unit of digitized MTG files such as agraf
  /// (assumed, and the summary says so). A declaration of the file always
  /// wins: a comment naming it ("# units: cm", "# length_unit=cm", our
  /// writer's "# plantkit MTG export: length_unit=mm ..."); the summary
  /// then records that the option was overridden.
  std::string length_unit = "auto";
  /// Unit of the diameter feature when neither the file nor its dressing
  /// file declares it: "0.1mm", "mm", "cm", "m", "in", or "auto" (default).
  /// Order: a comment of the file ("diameter_unit=mm"); the dressing file
  /// (`dressing`: LengthUnit / DiameterUnit of the length unit, agraf.drf and
  /// walnut.drf: a tenth); this option; for a REAL diameter the length unit
  /// (OpenAlea's default DiameterUnit = 1); for an INT one a tenth of the
  /// length unit (assumed: the convention of agraf and walnut).
  std::string diameter_unit = "auto";
  /// The dressing file of the MTG (LengthUnit, DiameterUnit); `dressing_found`
  /// false when there is none. ReadPlantGraphFromMtgFile fills both from the
  /// sibling `<stem>.drf` (or `dressing.drf`) unless `dressing_found` is
  /// already set.
  DressingFile dressing;
  bool dressing_found = false;
  /// Feature holding the top diameter of each component; empty (default): the
  /// first declared of TopDia, TopDiameter, Diameter, diameter, topdiameter,
  /// TopDiam, Diam. A "radius" feature is used (x2) when none of them exists.
  std::string diameter_feature;
  /// Default: PlantFrame's rule in OpenAlea (even steps per vertex between
  /// two known tops); kAxisIndexes is AMAPmod's UseAxisIndexes option.
  MtgInterpolation interpolation = MtgInterpolation::kHomogeneous;
  /// Axes without any XX YY ZZ (agraf's flowers F, some short shoots) cannot
  /// be placed. false (default): they are left out, with what they bear, and
  /// counted in the summary; true: their nodes are put at their base point
  /// (zero-length internodes), flagged PositionSource::kUnplaced, so the
  /// vertices and their topology are kept (and a writer writes them back
  /// without XX YY ZZ).
  bool keep_unplaced_axes = false;
  /// MTG classes whose entities are organs, not internodes (e.g. {"F",
  /// kFlower} for agraf's flowers, {"L", kLeaf}): such an entity becomes an
  /// Organ on the node of the entity that bears it, never a node (no bark
  /// tube). Its XX YY ZZ is the organ's top (Organ::tip); BaseXX BaseYY
  /// BaseZZ (length unit) its insertion point, else the bearer's node; Length
  /// and Width (length unit) its size; Inclination, Azimuth, Roll (degrees)
  /// its angles; other features are kept in Organ::features. A file written
  /// by plantkit names its organ classes in a comment
  /// ("# plantkit: organ_classes=L:leaf"), which is used as well; these
  /// options win. Default: none besides the file's comment (agraf's F stay
  /// as they were: left out with their axes, since they carry no XX YY ZZ).
  std::map<std::string, OrganType> organ_classes;

  /// False with a message naming the bad field and value.
  bool IsValid(std::string* error) const;
};

struct PlantFromMtgSummary {
  int vertices = 0;           ///< in the document, all scales
  int plants = 0;             ///< scale-1 vertices in the document
  std::string plant_label;    ///< the plant built, e.g. "P1"
  int scale = 0;              ///< the scale used
  int vertices_at_scale = 0;  ///< vertices of the plant at that scale
  int with_coordinates = 0;   ///< of those, with XX YY ZZ (kMeasured)
  int from_branch_base = 0;   ///< placed at a borne unit's point (kBranchBase)
  int interpolated = 0;       ///< nodes placed by interpolation
  int extrapolated = 0;       ///< nodes placed by extrapolation
  /// Nodes of axes without any point kept at their base (keep_unplaced_axes),
  /// flagged PositionSource::kUnplaced.
  int collapsed = 0;
  /// Vertices of the coarser scales kept as PlantComplex (agraf: P1 and 484
  /// growth units U B W D).
  int complexes = 0;
  int parents_inferred = 0;  ///< vertices whose father came from a complex
  int unplaced = 0;          ///< vertices at the scale left out
  int organs = 0;            ///< entities of organ classes made organs
  int unplaced_organs = 0;   ///< organ entities whose bearer was left out
  /// Why vertices were left out: reason -> count, e.g. "axis without
  /// coordinates" -> 23.
  std::map<std::string, int> unplaced_reasons;
  int nodes = 0;  ///< graph.size(): one per placed vertex, plus the root
  int axes = 0;   ///< graph.Axes().size(), trunk included
  std::string length_unit;  ///< the unit used for XX YY ZZ ("mm", "in", ...)
  /// Why: "comment line 3", "option", "assumed: ...".
  std::string length_unit_source;
  bool length_unit_assumed = false;  ///< nothing declared it
  std::string diameter_feature;      ///< the feature read, empty if none
  std::string diameter_unit;         ///< the unit used for it ("0.1mm", ...)
  /// Why: "comment line 4", "agraf.drf line 52: DiameterUnit = 10", ...
  std::string diameter_unit_source;
  bool diameter_unit_assumed = false;     ///< nothing declared it
  double diameter_metres_per_unit = 0.0;  ///< [m] per unit of the feature
  std::string dressing_file;              ///< the .drf read, empty if none
  /// A unit option the file's own declaration overrode, e.g. "--units m
  /// ignored: the file declares cm (comment line 2)"; empty otherwise.
  std::string unit_option_overridden;
  std::string root_origin;  ///< e.g. "XX YY ZZ of U94 (line 52)" or "origin"
  /// One per graph node: where its position came from.
  std::vector<MtgPlacement> placement;
  /// One per graph node: the MTG vertex (index into document.vertices), -1 for
  /// the root.
  std::vector<int> vertex_of_node;
  std::vector<std::string> warnings;  ///< e.g. partial coordinates, bad values

  /// One line: "agraf.mtg: P1 scale 3: 2971 nodes, 836 measured, ...".
  std::string BriefReport() const;
  /// "XX YY ZZ in mm (assumed: ...), TopDia in 0.1mm (agraf.drf line 52:
  /// DiameterUnit = 10)".
  std::string UnitsReport() const;
  /// One line naming what was assumed and why, empty when the file (or the
  /// options) declared every unit used.
  std::string AssumedUnitsLine() const;
};

/// Builds the PlantGraph of one plant of `document`. InvalidInput (naming the
/// file line) when the document has no plant, no vertex at the scale, a
/// coordinate or diameter that is not a number, or bad options.
Status PlantGraphFromMtg(const MtgDocument& document,
                         const PlantFromMtgOptions& options,
                         PlantGraph* graph,
                         PlantFromMtgSummary* summary);

/// ReadMtg + PlantGraphFromMtg; errors name the file and line.
Status ReadPlantGraphFromMtgFile(const std::string& path,
                                 const PlantFromMtgOptions& options,
                                 PlantGraph* graph,
                                 PlantFromMtgSummary* summary = nullptr);

}  // namespace plantkit

#endif  // PLANTKIT_RECONSTRUCT_PLANT_FROM_MTG_H_
