#ifndef PLANTKIT_RECONSTRUCT_MEASUREMENT_REGULATION_H_
#define PLANTKIT_RECONSTRUCT_MEASUREMENT_REGULATION_H_

/// \file
/// The measurement regulation: the rule by which an operator digitizes a plant
/// with a stylus, one press per node, and how plantkit turns the presses into a
/// PlantGraph (file format: plantkit/data_formats/digitizer_text.h and
/// docs/digitizer_format.md).
///
/// Presses, in order:
///  1. The first press is the base of the trunk (the root node).
///  2. Each following press is the next node of the current branch, base to
///  tip.
///  3. A press within end_of_branch_tolerance of the previous press ends the
///     branch (the operator presses the tip twice); it is not a new node.
///  4. The press after an end of branch is the insertion point of a new branch.
///     It must lie within insertion_tolerance of an already digitized axis
///     (distance to the axis polyline, which includes the internode from the
///     axis's bearing node to its first node). The branch is then borne by:
///       - the node at the end of the nearest internode nearer to the foot of
///         the perpendicular, when that foot lies within split_min_distance of
///         it (or at an end of the internode); or
///       - a new node inserted at the foot, splitting that internode in two,
///         when the foot lies farther than split_min_distance from both ends.
///     The split is made when the first node of the new branch is pressed (so
///     a press sequence that stops right after an insertion point leaves the
///     graph unchanged). A split node carries the feature "digitizer_split"=
///     "1"; nodes made from presses carry "digitizer_line"=<line>.
///     Farther than insertion_tolerance from every axis: kInvalidInput naming
///     the line. Ties go to the axis digitized first, then the internode
///     nearer the base.
///  5. Right after an end of branch, another press within
///     end_of_branch_tolerance of the ended tip is a repeated tip press: it is
///     accepted (kRepeatedTip) and changes nothing.
///  6. A press within end_of_branch_tolerance of the insertion point, right
///     after it, would end a branch with no node: it is rejected
///     (kInvalidInput, not accepted).
/// Axes are numbered in digitizing order, which is also the order of
/// PlantGraph::Axes(); branch types come from the branch order
/// (DefaultBranchTypeForOrder). Nodes are numbered axis by axis in digitizing
/// order, each axis base to tip, so a split renumbers the nodes after it.
///
/// Cost: each press is amortized constant time for plants of bounded density
/// (the insertion lookup uses a uniform grid of the internodes with cells of
/// 2 x insertion_tolerance; a split edits the graph in place). An outcome
/// (PressOutcome) costs O(n) once after a split, to renumber the indices;
/// pass a null outcome when replaying.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "plantkit/data_formats/digitizer_text.h"
#include "plantkit/data_formats/plant_graph.h"
#include "plantkit/data_formats/status.h"

namespace plantkit {

struct MeasurementRegulationOptions {
  /// [m] two consecutive presses at most this far apart mark the end of a
  /// branch. Default 5 mm: well above the stylus noise (< 1 mm), well below an
  /// internode.
  double end_of_branch_tolerance = 0.005;
  /// [m] an insertion point must lie at most this far from an already
  /// digitized axis. Default 3 cm: the stylus touches the bark while the axis
  /// polyline runs through the digitized node points.
  double insertion_tolerance = 0.03;
  /// [m] an insertion whose foot on the nearest internode lies closer than
  /// this to an end node is attached to that node instead of splitting the
  /// internode. Default 1 cm.
  double split_min_distance = 0.01;

  /// False, with the bad field and value in *error, unless all are finite and
  /// 0 < end_of_branch_tolerance, 0 < insertion_tolerance,
  /// 0 <= split_min_distance.
  bool IsValid(std::string* error) const;
};

/// What one press was.
enum class PressKind {
  kFirstPoint,   ///< base of the trunk (the root node)
  kNode,         ///< a new node on the current branch
  kEndOfBranch,  ///< second press on the tip: the branch is complete
  kRepeatedTip,  ///< one more press on the just-ended tip; ignored
  kInsertion,    ///< insertion point of the next branch on a digitized axis
  kLeafBase,     ///< a leaf's base: a new leaf on the node pressed last
  kLeafTip,      ///< the blade tip of the leaf pressed last
  kLeafWidth,    ///< a blade margin point of the leaf pressed last
};

/// "first_point", "node", "end_of_branch", "repeated_tip", "insertion",
/// "leaf", "leaf_tip", "leaf_width".
const char* ToString(PressKind kind);

/// The result of one accepted press. Node indices refer to graph() right after
/// this press (a later split renumbers the nodes after the split point).
struct PressOutcome {
  PressKind kind = PressKind::kFirstPoint;
  int source_line = 0;  ///< as given to AddPoint
  /// Axis of the press: the current branch for kFirstPoint/kNode/kEndOfBranch/
  /// kRepeatedTip, the new branch (not yet in graph().Axes() until its first
  /// node) for kInsertion. Axes are numbered in digitizing order, trunk = 0.
  int axis = -1;
  /// kFirstPoint/kNode: index of the new node in graph(); kEndOfBranch/
  /// kRepeatedTip: the tip node.
  int node = -1;
  /// kFirstPoint/kNode: position of the node along its axis, 0 = first node
  /// of the axis (the root for the trunk).
  int node_in_axis = -1;
  /// [m] kNode: internode length (distance to the parent node, i.e. the
  /// previous node or the bearing node); kEndOfBranch/kRepeatedTip: distance
  /// to the tip; kInsertion: distance from the press to the bearing axis.
  double distance = 0.0;

  // kInsertion (and kNode for the first node of a branch that split an
  // internode: split_node is then the index of the new node it is borne by).
  int bearing_axis = -1;  ///< axis the new branch is inserted on
  /// Node the new branch is borne by, or -1 when the insertion splits an
  /// internode (the node is created with the branch's first node).
  int bearing_node = -1;
  bool splits_internode = false;
  /// kInsertion with a split: the internode split_from -> split_to (parent ->
  /// child indices in graph()) is cut at `attachment`.
  int split_from = -1;
  int split_to = -1;
  /// kNode of the first node of a branch whose insertion split an internode:
  /// index of the inserted node.
  int split_node = -1;
  Eigen::Vector3d attachment = Eigen::Vector3d::Zero();  ///< [m] on the axis

  /// Leaf presses: the leaf (organ id in graph()); `node` is its bearing
  /// node, `distance` the midrib length (kLeafTip) or the width (kLeafWidth).
  int organ = -1;
  double inclination_deg = 0.0;  ///< kLeafTip: midrib angle to horizontal

  /// One line for an operator ("line 17: node 3 of axis 2, internode 4.1 cm").
  std::string ToString() const;
};

/// Incremental reconstruction: feed presses one by one (a live digitizing
/// session) or a whole file (PlantGraphFromDigitizer).
class MeasurementRegulation {
 public:
  /// What the next press will be taken as.
  enum class State {
    kExpectFirstPoint,  ///< nothing pressed yet
    kOnBranch,         ///< next press: a node of the current branch, or its end
    kExpectInsertion,  ///< a branch just ended: next press inserts a new one
  };

  /// Throws std::invalid_argument (PLANTKIT_CHECK) when !options.IsValid().
  explicit MeasurementRegulation(const MeasurementRegulationOptions& options =
                                     MeasurementRegulationOptions());
  ~MeasurementRegulation();
  MeasurementRegulation(MeasurementRegulation&&) noexcept;
  MeasurementRegulation& operator=(MeasurementRegulation&&) noexcept;

  /// Takes one press at p [m] (Z up). source_line is carried into the outcome
  /// and messages ("line 17: ..."; 0 for "press 17" numbering by press
  /// count). On kInvalidInput the press is not accepted and nothing changes.
  /// outcome may be null.
  Status AddPoint(const Eigen::Vector3d& p,
                  int source_line,
                  PressOutcome* outcome);
  /// Same, with a name for messages ("plant.txt:17: ...").
  Status AddPoint(const Eigen::Vector3d& p,
                  int source_line,
                  const std::string& source_name,
                  PressOutcome* outcome);

  /// Takes one leaf press (docs/digitizer_format.md, leaf records): kLeafBase
  /// starts a leaf on the node pressed last (angles_deg, the stylus
  /// azimuth/elevation/roll, may be null); kLeafTip and kLeafWidth complete
  /// the leaf pressed last. The leaf's length is |tip - base|, its
  /// inclination the midrib angle to the horizontal (positive upward), its
  /// width twice the distance of the margin point from the midrib line (from
  /// the base without a tip), its normal midrib x (margin - base), upward.
  /// kInvalidInput naming the line, nothing changed: a leaf before any node,
  /// a tip or width with no leaf, a second tip or width, a tip after the
  /// width, a tip on the base.
  Status AddLeafPoint(PressKind part,
                      const Eigen::Vector3d& p,
                      const Eigen::Vector3d* angles_deg,
                      int source_line,
                      const std::string& source_name,
                      PressOutcome* outcome);

  /// Cancels the last accepted press (any kind), restoring the state before
  /// it, by the inverse edits (constant time). kInvalidInput when there is no
  /// press to undo.
  Status Undo();

  /// The skeleton so far (axes whose insertion point was pressed but no node
  /// yet are not in it).
  /// Node ids of graph() are stable while the regulation runs (a split adds a
  /// node, nothing is rebuilt); indices are renumbered by a split.
  const PlantGraph& graph() const { return graph_; }
  /// The skeleton as a finished plant: graph() with ids equal to the indices
  /// (what a reader of the recording gives).
  PlantGraph FinishedGraph() const&;
  /// Same, for a regulation that is done (std::move(regulation)
  /// .FinishedGraph()): the graph is moved out instead of copied, and the
  /// regulation is left reset (no press).
  PlantGraph FinishedGraph() &&;
  State state() const { return state_; }
  /// Number of accepted presses (all kinds).
  int num_presses() const { return static_cast<int>(presses_.size()); }
  /// The accepted presses in order (positions [m] and lines).
  struct Press {
    Eigen::Vector3d position;
    int source_line;
    std::string source_name;
  };
  const std::vector<Press>& presses() const { return presses_; }
  /// Axes started so far, including a pending one (digitizing order).
  int num_axes() const { return static_cast<int>(axes_.size()); }
  const MeasurementRegulationOptions& options() const { return options_; }

 private:
  // One axis in digitizing order: a chain of successor edges in graph_.
  struct AxisRecord {
    NodeId first;  // first node (the root for the trunk); invalid if pending
    NodeId tip;
    int num_nodes = 0;
    int parent_axis = -1;
    int order = 0;
    // The insertion that started the axis (for Undo of its first node).
    NodeId bearing_node;  // bearing node, invalid for a split or the trunk
    NodeId split_child;   // a split: the internode ending here is cut
    Eigen::Vector3d attachment = Eigen::Vector3d::Zero();
    Eigen::Vector3d press = Eigen::Vector3d::Zero();
  };
  // What an accepted press changed, for Undo.
  struct PressRecord {
    PressKind kind;
    NodeId node;        // kFirstPoint/kNode: the node made
    NodeId split_node;  // kNode: the node a split made, if any
    Eigen::Vector3d previous_last_press;
    NodeId previous_last_node;
    OrganId previous_last_leaf;
    OrganId organ;  // leaf presses
  };
  class SegmentGrid;
  struct Nearest;

  Status Apply(const Press& press, PressOutcome* outcome);
  void Reset();
  Nearest FindNearest(const Eigen::Vector3d& p);
  NodeId AddGraphNode(NodeId parent,
                      EdgeType edge,
                      const Eigen::Vector3d& p,
                      int source_line,
                      int axis);
  void FillIndices(PressOutcome* outcome) const;
  bool NearerBase(NodeId a, NodeId b) const;

  MeasurementRegulationOptions options_;
  std::vector<Press> presses_;
  std::vector<PressRecord> records_;
  State state_ = State::kExpectFirstPoint;
  std::vector<AxisRecord> axes_;
  std::vector<int> axis_of_;  // by node id
  bool pending_ = false;
  Eigen::Vector3d last_press_ = Eigen::Vector3d::Zero();
  NodeId last_node_;   // the node pressed last (bears the next leaf)
  OrganId last_leaf_;  // the leaf pressed last
  PlantGraph graph_;
  std::unique_ptr<SegmentGrid> grid_;
  // Ids of the last outcome, turned into indices only when asked for.
  struct OutcomeIds {
    NodeId node, bearing_node, split_from, split_to, split_node;
  } outcome_ids_;
};

/// Runs the regulation over a whole recording. Messages name the recording's
/// source_name and the line. *graph is replaced.
Status PlantGraphFromDigitizer(const DigitizerRecording& recording,
                               const MeasurementRegulationOptions& options,
                               PlantGraph* graph);

/// ReadDigitizerText + PlantGraphFromDigitizer.
Status ReadPlantGraphFromDigitizerFile(
    const std::string& path,
    const MeasurementRegulationOptions& options,
    PlantGraph* graph);

}  // namespace plantkit

#endif  // PLANTKIT_RECONSTRUCT_MEASUREMENT_REGULATION_H_
