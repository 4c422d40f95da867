#ifndef PLANTKIT_DATA_FORMATS_PLANT_GRAPH_H_
#define PLANTKIT_DATA_FORMATS_PLANT_GRAPH_H_

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "plantkit/data_formats/branch_type.h"

namespace plantkit {

/// The edge from a node to its parent, as in MTG: '<' follows on the same axis,
/// '+' starts a new axis (a branch) borne by the parent.
enum class EdgeType { kSuccessor, kBranch };

const char* ToString(EdgeType type);

/// One node of the skeleton: a point where an internode ends (MTG: the top of a
/// component).
struct PlantNode {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< [m] Z up
  double radius = 0.0;                                 ///< [m] 0 when unknown
  int parent = -1;  ///< index of the parent node, -1 for the root
  EdgeType edge = EdgeType::kSuccessor;  ///< edge to the parent
  BranchType branch_type =
      BranchType::kTrunk;  ///< type of the axis the node is on
  std::string label;       ///< e.g. the MTG label "E12"; empty when none
  /// Features carried from the input that we do not interpret (MTG columns),
  /// kept for writers.
  std::map<std::string, std::string> features;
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

/// The one skeleton type of plantkit: a rooted tree of nodes, MTG-shaped. Every
/// source (digitizer, MTG, point cloud, sketch) ends here; axes, orders, ranks
/// and internode lengths are derived views computed on demand.
///
/// Invariant: a node's parent has a smaller index (nodes are in topological
/// order), and a node has at most one successor child.
class PlantGraph {
 public:
  /// Adds the root (the base of the trunk). Throws std::invalid_argument if a
  /// root exists.
  int AddRoot(const Eigen::Vector3d& position,
              double radius = 0.0,
              BranchType type = BranchType::kTrunk);
  /// Adds a node borne by `parent`. Throws std::invalid_argument on a bad
  /// parent index or a second successor of the same parent.
  int AddNode(int parent,
              EdgeType edge,
              const Eigen::Vector3d& position,
              double radius = 0.0,
              BranchType type = BranchType::kTrunk);

  int size() const { return static_cast<int>(nodes_.size()); }
  bool empty() const { return nodes_.empty(); }
  const PlantNode& node(int i) const { return nodes_.at(i); }
  /// Mutable access for attributes (position, radius, type, label, features);
  /// the topology (parent, edge) must not be changed through it.
  PlantNode& mutable_node(int i) { return nodes_.at(i); }
  const std::vector<PlantNode>& nodes() const { return nodes_; }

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
  /// positions, non-negative radii). On failure returns false and writes why.
  bool IsValid(std::string* error) const;

 private:
  std::vector<PlantNode> nodes_;
  std::vector<int> successor_;  // successor child of each node, -1 if none
  std::vector<std::vector<int>> branches_;  // branch children of each node
};

}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_PLANT_GRAPH_H_
