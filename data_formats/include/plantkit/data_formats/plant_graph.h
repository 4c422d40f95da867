#ifndef PLANTKIT_DATA_FORMATS_PLANT_GRAPH_H_
#define PLANTKIT_DATA_FORMATS_PLANT_GRAPH_H_

/// \file
/// PlantGraph: the one skeleton type of plantkit, with two views of one tree.
///
/// * The index view (node(i), size(), AddNode(int ...), Axes(), parent
///   indices, RanksFromTop(), ...): nodes in a topological storage order, a
///   parent before its children. Code that builds a graph front to back and
///   reads it never sees anything else; for such a graph node i has id i.
/// * The id view (NodeId): every node has an id that never changes while the
///   node lives and is never reused. The edit primitives (AddNode(NodeId ...),
///   RemoveSubtree, ReparentSubtree, SplitInternode, MergeIntoParent,
///   GraftSubtree, ExtractSubtree) take and return ids, keep the graph one
///   valid tree and report an id remap (EditResult). Every edit can be undone
///   exactly by Undo(result) (in reverse order of the edits).
///
/// Edits by id do not touch the index view: the storage order is re-normalized
/// lazily, on the next index-view call (O(n) once after any number of edits;
/// appending a leaf keeps the order and costs nothing). The normalized order
/// keeps the order the nodes were added in, with a node made by a split just
/// before the child it was split from (which is what a full rebuild in
/// digitizing order gives). Because const index-view calls may re-normalize,
/// call Normalize() before sharing one edited graph between threads.
///
/// Organs (leaf, bud, flower, fruit ...) are records attached to a node by id
/// (Organ); MTG complexes (the coarser-scale entities a node belongs to: axis,
/// growth unit ...) are records the nodes refer to (PlantComplex).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "plantkit/data_formats/branch_type.h"
#include "plantkit/data_formats/organ_type.h"

namespace plantkit {

/// The edge from a node to its parent, as in MTG: '<' follows on the same axis,
/// '+' starts a new axis (a branch) borne by the parent.
enum class EdgeType { kSuccessor, kBranch };

const char* ToString(EdgeType type);

/// Where a value comes from.
enum class ValueSource {
  kUnknown,   ///< not known (the value is 0 or absent)
  kMeasured,  ///< read from the plant (caliper, digitizer, file feature)
  kDerived,   ///< computed by a model (pipe model, interpolation, law)
};
/// "unknown", "measured", "derived".
const char* ToString(ValueSource source);
bool FromString(const std::string& name, ValueSource* source);

/// Stable identity of a node: unchanged by every edit while the node lives,
/// never reused after it is removed. Not an index (see PlantGraph::index_of).
struct NodeId {
  int value = -1;
  constexpr NodeId() = default;
  constexpr explicit NodeId(int v) : value(v) {}
  constexpr bool valid() const { return value >= 0; }
  constexpr bool operator==(NodeId o) const { return value == o.value; }
  constexpr bool operator!=(NodeId o) const { return value != o.value; }
  constexpr bool operator<(NodeId o) const { return value < o.value; }
};

/// Stable identity of an organ record (same rules as NodeId).
struct OrganId {
  int value = -1;
  constexpr OrganId() = default;
  constexpr explicit OrganId(int v) : value(v) {}
  constexpr bool valid() const { return value >= 0; }
  constexpr bool operator==(OrganId o) const { return value == o.value; }
  constexpr bool operator!=(OrganId o) const { return value != o.value; }
  constexpr bool operator<(OrganId o) const { return value < o.value; }
};

/// Where a node's position comes from. A digitizer or an MTG file records
/// some points; the others are placed by a rule, and a law fitted to them
/// would fit the rule, not the plant.
enum class PositionSource : unsigned char {
  kMeasured,  ///< read from the file (digitized), the default
  /// Placed between two measured points of its axis: the internode ending
  /// here is an equal (or index-weighted) part of one digitized segment
  /// (MTG `E6<<E10` with XX YY ZZ on E10 only).
  kInterpolated,
  kExtrapolated,  ///< after the last measured point of its axis
  kDerived,       ///< made by an algorithm (segmentation, sketch, cloud)
  /// No point on its whole axis (MTG: agraf's flowers): put at the axis base
  /// only so the vertex and its topology are kept; not a position.
  kUnplaced,
};

/// "measured", "interpolated", "extrapolated", "derived", "unplaced".
const char* ToString(PositionSource source);
/// Inverse of ToString; false for an unknown name.
bool FromString(const std::string& name, PositionSource* source);

/// One node of the skeleton: a point where an internode ends (MTG: the top of a
/// component).
struct PlantNode {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< [m] Z up
  double radius = 0.0;                                 ///< [m] 0 when unknown
  /// Index of the parent node in the index view, -1 for the root. Maintained
  /// by the index view: after edits by id read PlantGraph::parent(NodeId).
  int parent = -1;
  EdgeType edge = EdgeType::kSuccessor;  ///< edge to the parent
  BranchType branch_type =
      BranchType::kTrunk;  ///< type of the axis the node is on
  std::string label;       ///< e.g. the MTG label "E12"; empty when none
  /// Features carried from the input that we do not interpret (MTG columns),
  /// kept for writers.
  std::map<std::string, std::string> features;

  // Typed attributes (known meaning, SI units).
  /// Where `radius` comes from (kUnknown when radius is 0 or unflagged).
  ValueSource radius_source = ValueSource::kUnknown;
  /// Where `position` comes from; kMeasured unless a reader or an algorithm
  /// placed the node by a rule.
  PositionSource position_source = PositionSource::kMeasured;
  /// [m] internode length as measured (e.g. a tape along a curved internode),
  /// when it was; InternodeLength() stays the chord between the node points.
  std::optional<double> measured_length;
  /// [rad] inclination of the internode to the horizontal, positive upward,
  /// when measured (an MTG angle feature); otherwise derive it from positions.
  std::optional<double> inclination;
  /// [rad] azimuth of the internode (counter-clockwise from +X), when measured.
  std::optional<double> azimuth;
  /// Index into PlantGraph::complexes() of the entity of the next coarser MTG
  /// scale this node is a component of (a growth unit, an axis ...); -1 none.
  int complex = -1;
};

/// An entity of a coarser MTG scale (plant, axis, growth unit ...), kept so a
/// multiscale MTG keeps its decomposition: nodes name their complex, a
/// complex names its own complex one scale up.
struct PlantComplex {
  int scale = 1;      ///< MTG scale (1 = the plant)
  std::string label;  ///< MTG label, e.g. "U3" (class letter + index)
  int complex = -1;   ///< index of its complex one scale up, -1 for none
  EdgeType edge = EdgeType::kSuccessor;  ///< edge to the previous entity
  int parent = -1;  ///< index of the entity it follows or is borne by
  /// [m] Z up: the entity's own XX YY ZZ (the top of its last component, as
  /// PlantFrame reads it), when the file gives them.
  std::optional<Eigen::Vector3d> position;
  /// [m] half the entity's own diameter feature; 0 when it has none.
  double radius = 0.0;
  /// Uninterpreted features (text as written; coordinates and the diameter
  /// are in `position` and `radius`).
  std::map<std::string, std::string> features;
};

// OrganType (the kinds of organ a node may bear): organ_type.h.

/// An organ borne by a node: where it is inserted, its pose and size, its
/// stage, and what was measured of it. Positions [m] Z up, angles [rad].
struct Organ {
  OrganType type = OrganType::kLeaf;
  NodeId node;  ///< the bearing node
  /// Organ template name (species file / canopy); empty = the type's default.
  std::string template_name;
  /// [m] insertion point (petiole base for a leaf).
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  /// Pose: the organ frame in the plant frame. For a leaf, local +X runs along
  /// the midrib toward the tip and local +Z is the blade normal (upper side).
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  double length = 0.0;  ///< [m] midrib length (0 = unknown)
  double width = 0.0;   ///< [m] blade width (0 = unknown)
  ValueSource size_source = ValueSource::kUnknown;  ///< of length and width
  ValueSource pose_source = ValueSource::kUnknown;  ///< of the orientation
  std::string stage;  ///< phenological stage ("bud", "open" ...); free text
  std::string label;  ///< e.g. the MTG label "L3"
  // Measured points and angles (absent when not measured).
  std::optional<Eigen::Vector3d> tip;          ///< [m] midrib (blade) tip
  std::optional<Eigen::Vector3d> width_point;  ///< [m] a blade margin point
  std::optional<Eigen::Vector3d> normal;       ///< unit blade normal
  /// [rad] midrib angle to the horizontal, positive upward.
  std::optional<double> inclination;
  /// [rad] midrib azimuth, counter-clockwise from +X.
  std::optional<double> azimuth;
  /// [rad] blade roll about the midrib.
  std::optional<double> roll;
  std::map<std::string, std::string> features;  ///< uninterpreted features
};

/// An axis: a maximal chain of successor edges. nodes.front() is the node whose
/// edge is kBranch (or the root); base_node is the parent node it is inserted
/// on (-1 for the trunk).
struct Axis {
  std::vector<int> nodes;  ///< node indices, base to tip
  int base_node = -1;  ///< insertion node on the bearing axis, -1 for the trunk
  int parent_axis = -1;  ///< index of the bearing axis, -1 for the trunk
  int order = 0;         ///< branch order, trunk = 0
  BranchType branch_type = BranchType::kTrunk;
};

/// What an edit did to the ids, and how to undo it (PlantGraph::Undo).
struct EditResult {
  /// Nodes the edit created, in creation order (for GraftSubtree: in the
  /// source's index order).
  std::vector<NodeId> added;
  /// Nodes the edit removed, each with the node that now stands for it
  /// (MergeIntoParent: the parent, which also took its organs) or an invalid
  /// id when it is gone with its subtree.
  std::vector<std::pair<NodeId, NodeId>> removed;
  /// Organs the edit removed (with their node) or moved to another node.
  std::vector<OrganId> removed_organs;
  std::vector<OrganId> moved_organs;
  /// GraftSubtree: source node id -> new id.
  std::vector<std::pair<NodeId, NodeId>> source_to_new;

  /// The inverse, as steps applied last to first (opaque to callers).
  struct Step;
  std::vector<Step> undo;

  EditResult();
  ~EditResult();
  EditResult(EditResult&&) noexcept;
  EditResult& operator=(EditResult&&) noexcept;
  EditResult(const EditResult&);
  EditResult& operator=(const EditResult&);
};

/// The one skeleton type of plantkit: a rooted tree of nodes, MTG-shaped. Every
/// source (digitizer, MTG, point cloud, sketch) ends here; axes, orders, ranks
/// and internode lengths are derived views computed on demand.
///
/// Invariants: one root; a node has at most one successor child; in the index
/// view a node's parent has a smaller index.
class PlantGraph {
 public:
  PlantGraph();
  ~PlantGraph();
  PlantGraph(const PlantGraph&);
  PlantGraph& operator=(const PlantGraph&);
  PlantGraph(PlantGraph&&) noexcept;
  PlantGraph& operator=(PlantGraph&&) noexcept;

  // ---- Index view ---------------------------------------------------------

  /// Adds the root (the base of the trunk). Throws std::invalid_argument if a
  /// root exists.
  int AddRoot(const Eigen::Vector3d& position,
              double radius = 0.0,
              BranchType type = BranchType::kTrunk);
  /// Adds a node borne by the node of index `parent`; returns its index
  /// (always size() before the call). Throws std::invalid_argument on a bad
  /// parent index or a second successor of the same parent.
  int AddNode(int parent,
              EdgeType edge,
              const Eigen::Vector3d& position,
              double radius = 0.0,
              BranchType type = BranchType::kTrunk);

  int size() const { return num_alive_; }
  bool empty() const { return num_alive_ == 0; }
  const PlantNode& node(int i) const;
  /// Mutable access for attributes (position, radius, type, label, features,
  /// typed attributes); the topology (parent, edge) must not be changed
  /// through it (use the edit primitives).
  PlantNode& mutable_node(int i);
  /// All nodes in index order.
  const std::vector<PlantNode>& nodes() const;

  /// Children of node i, successor first, then branches in insertion order.
  std::vector<int> Children(int i) const;
  /// The successor child of node i on the same axis, -1 if i is an axis tip.
  int Successor(int i) const;

  /// All axes, trunk first, then in order of their first node (deterministic).
  std::vector<Axis> Axes() const;
  /// Axis index of every node (size() entries), consistent with Axes().
  std::vector<int> AxisOfNodes() const;
  /// Branch order of every node: 0 on the trunk, +1 across each branch edge.
  std::vector<int> BranchOrders() const;
  int MaxBranchOrder() const;
  /// Rank of every node counted from its axis top: the tip is 1, its
  /// predecessor 2, ... The root has the trunk rank like any other node.
  std::vector<int> RanksFromTop() const;
  /// [m] length of the internode ending at node i (distance to its parent); 0
  /// for the root.
  double InternodeLength(int i) const;
  /// [m] sum of all internode lengths.
  double TotalLength() const;

  /// Checks the invariants (one root, topological order, one successor, finite
  /// positions, non-negative radii, organs on live nodes, complex indices in
  /// range). On failure returns false and writes why.
  bool IsValid(std::string* error) const;

  // ---- Id view ------------------------------------------------------------

  /// Id of the node at index i / index of a live node (re-normalizes).
  NodeId id_of(int index) const;
  int index_of(NodeId id) const;
  /// True while the node lives.
  bool contains(NodeId id) const;
  /// One more than the largest id ever given (ids are below it).
  int id_bound() const { return static_cast<int>(parent_id_.size()); }
  NodeId root() const { return root_; }
  /// The node's data; its `parent` field is an index (see PlantNode::parent).
  const PlantNode& node(NodeId id) const;
  PlantNode& mutable_node(NodeId id);
  NodeId parent(NodeId id) const;
  EdgeType edge(NodeId id) const;
  /// Invalid id when the node is an axis tip.
  NodeId successor(NodeId id) const;
  /// Branch children in order.
  const std::vector<int>& branch_children(NodeId id) const;
  /// Successor first, then branches.
  std::vector<NodeId> children(NodeId id) const;
  /// [m] distance to the parent, 0 for the root.
  double InternodeLength(NodeId id) const;

  /// Makes the index view current now (see the file comment).
  void Normalize() const;
  /// Gives every node the id equal to its index and the organs ids 0, 1, ...
  /// in id order: for a producer handing over a finished plant (a reader, the
  /// digitizer regulation). Ids held before are meaningless afterwards; the
  /// result gives the old id of each index.
  std::vector<NodeId> ResetIds();

  // ---- Edit primitives (ids) ---------------------------------------------
  // Each keeps one valid tree, throws std::invalid_argument (naming the id)
  // on a broken precondition without changing anything, and returns what it
  // did. Undo(result) reverts it exactly (ids, topology, data, organs, index
  // order) when edits are undone last to first.

  /// A new leaf borne by `parent` (a successor needs a free successor slot).
  /// With an empty graph, parent must be invalid and the node is the root.
  EditResult AddNode(NodeId parent, EdgeType edge, const PlantNode& data);
  /// Same, with the new node's id chosen by the caller (a reader restoring
  /// the ids of a file): any id that is not live.
  EditResult AddNode(NodeId parent,
                     EdgeType edge,
                     const PlantNode& data,
                     NodeId id);
  /// Removes the node and all its descendants with their organs (a leaf is a
  /// subtree of one node). The root cannot be removed.
  EditResult RemoveSubtree(NodeId id);
  /// Moves the node with its subtree to be borne by new_parent (not in the
  /// subtree); a successor needs a free successor slot.
  EditResult ReparentSubtree(NodeId id, NodeId new_parent, EdgeType edge);
  /// Inserts a new node on the internode that ends at `child`: it takes the
  /// child's place (edge, slot) and the child becomes its successor. The new
  /// node copies the child's branch type and complex; data sets the rest
  /// (its position, radius, label, features).
  EditResult SplitInternode(NodeId child, const PlantNode& data);
  /// Removes the node, joining the internodes on either side: its successor
  /// takes its place (edge and slot), its branches and organs move to its
  /// parent (branches right after it in the parent's branch list, in order).
  /// The root cannot be merged.
  EditResult MergeIntoParent(NodeId id);
  /// Copies the subtree of `source` rooted at source_root (all of it with an
  /// invalid source_root) with its organs under `parent`; its root gets
  /// `edge`. New ids; result.source_to_new maps them.
  EditResult GraftSubtree(NodeId parent,
                          EdgeType edge,
                          const PlantGraph& source,
                          NodeId source_root = NodeId());
  /// Copies the subtree rooted at id into *out (a new graph, index order kept)
  /// and removes it from this graph (RemoveSubtree).
  EditResult ExtractSubtree(NodeId id, PlantGraph* out);
  /// Reverts an edit (see above).
  void Undo(const EditResult& result);

  // ---- Organs -------------------------------------------------------------

  /// Attaches an organ to organ.node (a live node). Returns its id.
  OrganId AddOrgan(const Organ& organ);
  /// Same, with the id chosen by the caller (a reader): any id not live.
  OrganId AddOrgan(const Organ& organ, OrganId id);
  /// Removes an organ (its id is not reused).
  void RemoveOrgan(OrganId id);
  bool contains(OrganId id) const;
  const Organ& organ(OrganId id) const;
  /// Mutable record; its `node` must not be changed through it (MoveOrgan).
  Organ& mutable_organ(OrganId id);
  /// Moves an organ to another live node.
  void MoveOrgan(OrganId id, NodeId node);
  /// Live organs, in id order.
  std::vector<OrganId> organ_ids() const;
  int num_organs() const { return num_organs_; }
  /// Organs borne by a node, in the order they were attached.
  const std::vector<int>& organs_of(NodeId node) const;

  // ---- MTG complexes --------------------------------------------------------

  /// Appends a complex; returns its index.
  int AddComplex(const PlantComplex& complex);
  const std::vector<PlantComplex>& complexes() const { return complexes_; }
  std::vector<PlantComplex>& mutable_complexes() { return complexes_; }

  /// Same ids, topology, node data, organs and complexes, and the same index
  /// order (a structural equality for tests and undo).
  bool SameAs(const PlantGraph& other, std::string* difference) const;

 private:
  struct Impl;
  friend struct Impl;
  void EnsureNormalized() const;
  void ApplyStep(const EditResult::Step& step);
  int AllocateNode();                   // a new id (not yet stored)
  void LinkBefore(int id, int before);  // preference list
  void UnlinkList(int id);
  void AttachToParent(int id, int parent, EdgeType edge, int branch_slot);
  int DetachFromParent(int id);  // returns the branch slot or -1
  void CheckLive(NodeId id, const char* what) const;

  // Storage: node data by storage position (the index order when clean).
  mutable std::vector<PlantNode> nodes_;
  mutable std::vector<int> id_of_pos_;  // -1 for a hole
  // By id.
  mutable std::vector<int> pos_of_id_;  // -1 when not alive
  std::vector<int> parent_id_;
  std::vector<int> successor_id_;
  std::vector<std::vector<int>> branch_ids_;
  std::vector<int> list_prev_, list_next_;  // preference order (ids)
  std::vector<std::vector<int>> organs_of_;
  int list_head_ = -1, list_tail_ = -1;
  NodeId root_;
  int num_alive_ = 0;
  mutable bool dirty_ = false;
  // Organs by id.
  std::vector<Organ> organs_;
  std::vector<char> organ_alive_;
  int num_organs_ = 0;
  std::vector<PlantComplex> complexes_;
};

}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_PLANT_GRAPH_H_
