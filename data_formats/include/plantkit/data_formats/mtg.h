#ifndef PLANTKIT_DATA_FORMATS_MTG_H_
#define PLANTKIT_DATA_FORMATS_MTG_H_

// MTG coding files (AMAPmod / VPlants / OpenAlea, FORM-A): a reader that keeps
// what the file says (MtgDocument) and a writer for a PlantGraph. The geometry
// (PlantFrame rules, units) is interpreted in reconstruct/plant_from_mtg.h.

#include <map>
#include <string>
#include <vector>

#include "plantkit/data_formats/plant_graph.h"
#include "plantkit/data_formats/status.h"

namespace plantkit {

/// One row of the CLASSES section.
struct MtgClass {
  std::string symbol;  ///< "$", "P", "U", "E", or a longer name ("Plant")
  int scale = 0;       ///< 0 for '$', >= 1 otherwise
  std::string decomposition;  ///< as written: FREE, CONNECTED, <-LINEAR, ...
  std::string indexation;     ///< as written (unused by readers)
  std::string definition;     ///< IMPLICIT or EXPLICIT, as written
  int line = 0;               ///< 1-based source line
};

/// One row of the DESCRIPTION section: which same-scale edges are allowed.
struct MtgDescriptionRow {
  std::string left;                ///< class symbol
  std::vector<std::string> right;  ///< class symbols
  char relation = '<';             ///< '<' or '+'
  std::string max;                 ///< "?" (unbounded) or an integer
  int line = 0;                    ///< 1-based source line
};

/// One row of the FEATURES section.
struct MtgFeature {
  std::string name;      ///< e.g. "XX", "TopDia", "dist"
  std::string type;      ///< INT, REAL, STRING, ALPHA, DD/MM/YY, GEOMETRY, ...
  std::string argument;  ///< e.g. the file of "GEOMETRY f.geom"; usually empty
  int column = -1;  ///< TAB cell of the code section holding it, -1 if absent
  int line = 0;     ///< 1-based source line
};

/// The edge from an MTG vertex to its parent at the same scale.
enum class MtgEdge { kNone, kSuccessor, kBranch };

/// "" (none), "<" or "+".
const char* ToString(MtgEdge edge);

/// One entity of the code section (an MTG vertex), with ranges expanded.
struct MtgVertex {
  std::string symbol;  ///< class symbol, e.g. "E"
  int index = -1;      ///< the integer after the symbol, -1 when there is none
  std::string label;   ///< symbol + index, e.g. "E12"
  int scale = 1;       ///< scale of the class
  /// Vertex this one is a component of (scale - 1); -1 for vertices of scale 1
  /// (whose complex is the implicit '$' of the whole database).
  int complex = -1;
  /// Parent at the same scale, -1 if none. Edges across scales in the file
  /// ("E35+D94/E1") are kept at the finest scale (E1's parent is E35) and
  /// derived at the coarser one (D94's parent is E35's complex).
  int parent = -1;
  MtgEdge edge = MtgEdge::kNone;  ///< edge to `parent`
  /// Feature values as written (trimmed text), by feature name; missing (empty)
  /// cells are absent. Features a file declares but we do not interpret are
  /// kept like any other.
  std::map<std::string, std::string> features;
  /// Dated observations: one map per '*' line repeating this entity.
  std::vector<std::map<std::string, std::string>> observations;
  int line = 0;  ///< 1-based line of the file where the entity is written
};

/// What an MTG file says: header sections and vertices, in file order. A
/// vertex's complex and parent always come before it in `vertices`.
struct MtgDocument {
  std::string source_name;  ///< file name used in messages ("agraf.mtg")
  std::string code;         ///< "FORM-A" or "FORM-B"
  std::vector<MtgClass> classes;
  std::vector<MtgDescriptionRow> description;
  std::vector<MtgFeature> features;  ///< in FEATURES order
  /// Text of the '#' comment lines (without the '#'), with their 1-based line
  /// numbers; e.g. agraf's "Pommier Melgueil Braeburn13".
  std::vector<std::pair<int, std::string>> comments;
  std::vector<MtgVertex> vertices;

  /// The class with this symbol, nullptr if not declared.
  const MtgClass* FindClass(const std::string& symbol) const;
  /// The feature with this name, nullptr if not declared.
  const MtgFeature* FindFeature(const std::string& name) const;
  /// Largest scale of the declared classes (0 if none).
  int MaxScale() const;
  /// Components of vertex v (vertices whose complex is v), in file order.
  /// O(number of vertices).
  std::vector<int> Components(int v) const;
  /// The complex of v at `scale` (v itself when scale == its scale), -1 if
  /// scale is 0 or finer than v's.
  int ComplexAtScale(int v, int scale) const;
};

/// Parses FORM-A text. `source_name` (usually the file name) prefixes every
/// error: "tree.mtg:12: unknown class 'Q' in 'Q1'" (1-based line numbers).
/// Handles the CODE/CLASSES/DESCRIPTION/FEATURES/MTG sections, TAB columns
/// (leading TAB count = column; '^' continues the same column), '/', '<', '+',
/// '<<', '++' (features go to the last entity of the range), '<.<' and '+.+'
/// (every entity of the range gets the features), '*' dated lines, '(Alias)'
/// restarts, several scales, multi-letter classes, cross-scale edges, CRLF,
/// Latin-1 bytes and trailing TABs. Never crashes on any input; returns
/// InvalidInput on malformed text. Stricter than OpenAlea, which only warns:
/// feature names in the ENTITY-CODE line must be declared, INT/REAL cells
/// must be numbers, a code line holds one code. FORM-B files are read with
/// the FORM-A rules. Ranges are limited to 100,000 entities, a file to
/// 1,000,000.
Status ParseMtg(const std::string& text,
                const std::string& source_name,
                MtgDocument* document);

/// Reads and parses a file; errors name the file as `path` gives it.
Status ReadMtg(const std::string& path, MtgDocument* document);

/// How WriteMtg lays out the file.
struct MtgWriteOptions {
  /// Unit of XX YY ZZ and Diameter in the file: "mm" (default, as agraf and
  /// most digitized files; OpenAlea's default LengthUnit 1), "cm" or "m". It
  /// is written in a header comment ("# plantkit: length_unit=mm ...") that
  /// our reader uses.
  std::string length_unit = "mm";
  /// Digits after the decimal point for XX YY ZZ and Diameter (0..12). The
  /// default 4 in mm keeps positions to 0.1 um.
  int precision = 4;
  std::string plant_symbol = "P";  ///< class of the plant, scale 1
  /// Class of the nodes (scale 2), used when a node's label does not already
  /// name an alphabetic class and an index (e.g. "E12", "F3" are kept).
  std::string node_symbol = "E";
  /// Write PlantNode::features (the non-geometric features read from an MTG,
  /// e.g. agraf's "dist" or "NFe") as extra columns.
  bool write_node_features = true;

  /// False with a message naming the bad field and value.
  bool IsValid(std::string* error) const;
};

/// The FORM-A text of a plant: classes '$' (0), plant_symbol (1) and the node
/// classes (2); features XX YY ZZ (REAL, length_unit; the TOP of each node's
/// internode, as PlantFrame reads them), Diameter (REAL, length_unit, 2 x
/// radius; 0 = unknown is left empty), BranchType (STRING, ToString of the
/// axis' type), PositionSource (STRING: empty for a measured position, else
/// ToString(PositionSource)), then the nodes' own features. An interpolated
/// or extrapolated node gets no XX YY ZZ (it was not measured; a reader
/// places it again by PlantFrame's rule); a derived one keeps them. The root of
/// the graph (the base of the first internode) is the plant's XX YY ZZ and
/// BottomDiameter, which PlantFrame uses as the origin of a component without a
/// father. Branches borne by the root are further components of the plant
/// without a father.
///
/// With complexes (PlantGraph::complexes(), e.g. read from a multiscale MTG)
/// the plant is the scale-1 complex and its label, each complex class keeps
/// its scale and the nodes are one scale below the finest complexes; a
/// node's line is preceded by the lines of the complexes it starts ("+D94"
/// then "^/E1", as OpenAlea reads "E35+D94/E1"), each with its XX YY ZZ,
/// Diameter and features, and a complex without nodes is written after its
/// parent or into its complex. When the complexes cannot be written (a node
/// without one, two plants, a complex entered twice, labels that are not a
/// class and an index) only the plant and its nodes are. Characters that
/// cannot be written (TAB, CR, LF, '#') in
/// feature names or values are replaced by '_' here; WriteMtg rejects them
/// instead.
std::string MtgToString(const PlantGraph& graph,
                        const MtgWriteOptions& options = MtgWriteOptions());

/// Why MtgToString leaves the graph's complexes out (e.g. "node 12 has no
/// complex of scale 2"); empty when they are written or there are none.
std::string MtgComplexesNotWritten(
    const PlantGraph& graph,
    const MtgWriteOptions& options = MtgWriteOptions());

/// Writes MtgToString(graph, options) to `path` all or nothing
/// (WriteFileAtomically). InvalidInput for bad options, an empty graph, an
/// invalid graph, or feature names/values that cannot be written.
Status WriteMtg(const std::string& path,
                const PlantGraph& graph,
                const MtgWriteOptions& options = MtgWriteOptions());

}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_MTG_H_
