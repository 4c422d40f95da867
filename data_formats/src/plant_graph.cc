#include "plantkit/data_formats/plant_graph.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "plantkit/data_formats/check.h"
#include "plantkit/data_formats/enum_names.h"

namespace plantkit {

const char* ToString(EdgeType type) {
  return type == EdgeType::kSuccessor ? "<" : "+";
}

namespace {
constexpr EnumName<ValueSource> kValueSourceNames[] = {
    {ValueSource::kUnknown, "unknown"},
    {ValueSource::kMeasured, "measured"},
    {ValueSource::kDerived, "derived"}};
constexpr EnumName<PositionSource> kPositionSourceNames[] = {
    {PositionSource::kMeasured, "measured"},
    {PositionSource::kInterpolated, "interpolated"},
    {PositionSource::kExtrapolated, "extrapolated"},
    {PositionSource::kDerived, "derived"},
    {PositionSource::kUnplaced, "unplaced"}};
}  // namespace

const char* ToString(ValueSource source) {
  return NameOf(kValueSourceNames, source);
}

bool FromString(const std::string& name, ValueSource* source) {
  return ValueOf(kValueSourceNames, name, source);
}

const char* ToString(PositionSource source) {
  return NameOf(kPositionSourceNames, source, "measured");
}

bool FromString(const std::string& name, PositionSource* source) {
  return ValueOf(kPositionSourceNames, name, source);
}

// One inverse step of an edit. Each kind is an atomic change of the tree
// whose own inverse is another kind, so an edit's undo is its steps replayed
// last to first.
struct EditResult::Step {
  enum class Kind {
    kDeleteLeaf,   // remove leaf `id` (inverse of a creation)
    kCreateLeaf,   // revive `id` with `data` under `parent` at `slot`
    kMove,         // move `id` under `parent` with `edge` at `slot`
    kContract,     // remove `id`, its successor takes its place
    kExpand,       // revive `id` with `data` in the place of `child`
    kOrganDetach,  // remove organ `organ_id`
    kOrganAttach,  // revive organ `organ_id` with `organ` at `slot`
    kOrganMove,    // move organ `organ_id` to node `parent` at `slot`
  };
  Kind kind = Kind::kDeleteLeaf;
  int id = -1;
  int parent = -1;
  int child = -1;
  EdgeType edge = EdgeType::kSuccessor;
  int slot = -1;         // branch slot (-1: successor), or organ list slot
  int list_before = -1;  // preference list: insert before this id (-1: tail)
  PlantNode data;
  int organ_id = -1;
  Organ organ;
};

EditResult::EditResult() = default;
EditResult::~EditResult() = default;
EditResult::EditResult(EditResult&&) noexcept = default;
EditResult& EditResult::operator=(EditResult&&) noexcept = default;
EditResult::EditResult(const EditResult&) = default;
EditResult& EditResult::operator=(const EditResult&) = default;

using Step = EditResult::Step;
using Kind = EditResult::Step::Kind;

// Private helpers with access to the graph's storage.
struct PlantGraph::Impl {
  static bool IsLive(const PlantGraph& g, int id) {
    return id >= 0 && id < g.id_bound() && g.pos_of_id_[id] >= 0;
  }

  // Creates or revives node `id` as a leaf (or the root when parent < 0).
  static void CreateLeaf(PlantGraph& g,
                         int id,
                         PlantNode data,
                         int parent,
                         EdgeType edge,
                         int slot,
                         int list_before) {
    data.edge = edge;
    const int pos = static_cast<int>(g.nodes_.size());
    const bool stays_clean = !g.dirty_ && list_before < 0 &&
                             static_cast<int>(g.nodes_.size()) == g.num_alive_;
    data.parent = parent >= 0 && stays_clean ? g.pos_of_id_[parent] : -1;
    g.nodes_.push_back(std::move(data));
    g.id_of_pos_.push_back(id);
    g.pos_of_id_[id] = pos;
    g.successor_id_[id] = -1;
    g.branch_ids_[id].clear();
    g.organs_of_[id].clear();
    if (parent >= 0) {
      g.AttachToParent(id, parent, edge, slot);
    } else {
      g.parent_id_[id] = -1;
      g.root_ = NodeId(id);
    }
    g.LinkBefore(id, list_before);
    ++g.num_alive_;
    if (!stays_clean) g.dirty_ = true;
  }

  // Removes leaf `id`; returns the step that revives it.
  static Step DeleteLeaf(PlantGraph& g, int id) {
    Step inverse;
    inverse.kind = Kind::kCreateLeaf;
    inverse.id = id;
    inverse.parent = g.parent_id_[id];
    const int pos = g.pos_of_id_[id];
    inverse.data = std::move(g.nodes_[pos]);
    inverse.edge = inverse.data.edge;
    inverse.list_before = g.list_next_[id];
    inverse.slot = inverse.parent >= 0 ? g.DetachFromParent(id) : -1;
    g.UnlinkList(id);
    if (inverse.parent < 0) g.root_ = NodeId();
    g.pos_of_id_[id] = -1;
    g.id_of_pos_[pos] = -1;
    --g.num_alive_;
    // Removing the last stored node of a clean graph keeps it clean.
    if (!g.dirty_ && pos + 1 == static_cast<int>(g.nodes_.size()) &&
        inverse.list_before < 0) {
      g.nodes_.pop_back();
      g.id_of_pos_.pop_back();
    } else {
      g.dirty_ = true;
    }
    return inverse;
  }

  // Moves `id` under `parent`; returns the step that moves it back.
  static Step Move(PlantGraph& g, int id, int parent, EdgeType edge, int slot) {
    Step inverse;
    inverse.kind = Kind::kMove;
    inverse.id = id;
    inverse.parent = g.parent_id_[id];
    inverse.edge = g.nodes_[g.pos_of_id_[id]].edge;
    inverse.slot = g.DetachFromParent(id);
    g.AttachToParent(id, parent, edge, slot);
    g.nodes_[g.pos_of_id_[id]].edge = edge;
    g.dirty_ = true;
    return inverse;
  }

  // New (or revived) node `id` takes the place of `child`, which becomes its
  // successor.
  static void Expand(
      PlantGraph& g, int id, PlantNode data, int child, int list_before) {
    const int parent = g.parent_id_[child];
    const EdgeType edge = g.nodes_[g.pos_of_id_[child]].edge;
    const int slot = g.DetachFromParent(child);
    data.edge = edge;
    data.parent = -1;
    const int pos = static_cast<int>(g.nodes_.size());
    g.nodes_.push_back(std::move(data));
    g.id_of_pos_.push_back(id);
    g.pos_of_id_[id] = pos;
    g.successor_id_[id] = -1;
    g.branch_ids_[id].clear();
    g.organs_of_[id].clear();
    g.AttachToParent(id, parent, edge, slot);
    g.AttachToParent(child, id, EdgeType::kSuccessor, -1);
    g.nodes_[g.pos_of_id_[child]].edge = EdgeType::kSuccessor;
    g.LinkBefore(id, list_before);
    ++g.num_alive_;
    g.dirty_ = true;
  }

  // Removes `id` (at most a successor child, no branches, no organs); the
  // successor takes its place. Returns the step that expands it back.
  static Step Contract(PlantGraph& g, int id) {
    const int child = g.successor_id_[id];
    if (child < 0) return DeleteLeaf(g, id);
    Step inverse;
    inverse.kind = Kind::kExpand;
    inverse.id = id;
    inverse.child = child;
    const int parent = g.parent_id_[id];
    const int pos = g.pos_of_id_[id];
    const EdgeType edge = g.nodes_[pos].edge;
    inverse.list_before = g.list_next_[id];
    g.DetachFromParent(child);
    const int slot = g.DetachFromParent(id);
    inverse.data = std::move(g.nodes_[pos]);
    g.AttachToParent(child, parent, edge, slot);
    g.nodes_[g.pos_of_id_[child]].edge = edge;
    g.UnlinkList(id);
    g.pos_of_id_[id] = -1;
    g.id_of_pos_[pos] = -1;
    --g.num_alive_;
    g.dirty_ = true;
    return inverse;
  }

  static Step OrganDetach(PlantGraph& g, int organ_id) {
    Step inverse;
    inverse.kind = Kind::kOrganAttach;
    inverse.organ_id = organ_id;
    inverse.organ = g.organs_[organ_id];
    std::vector<int>& list = g.organs_of_[g.organs_[organ_id].node.value];
    const auto it = std::find(list.begin(), list.end(), organ_id);
    inverse.slot = static_cast<int>(it - list.begin());
    list.erase(it);
    g.organ_alive_[organ_id] = 0;
    --g.num_organs_;
    return inverse;
  }

  static void OrganAttach(PlantGraph& g,
                          int organ_id,
                          const Organ& organ,
                          int slot) {
    g.organs_[organ_id] = organ;
    g.organ_alive_[organ_id] = 1;
    std::vector<int>& list = g.organs_of_[organ.node.value];
    const int at = slot < 0 ? static_cast<int>(list.size())
                            : std::min(slot, static_cast<int>(list.size()));
    list.insert(list.begin() + at, organ_id);
    ++g.num_organs_;
  }

  static Step OrganMove(PlantGraph& g, int organ_id, int node, int slot) {
    Step detached = OrganDetach(g, organ_id);
    Step inverse;
    inverse.kind = Kind::kOrganMove;
    inverse.organ_id = organ_id;
    inverse.parent = g.organs_[organ_id].node.value;
    inverse.slot = detached.slot;
    Organ moved = detached.organ;
    moved.node = NodeId(node);
    OrganAttach(g, organ_id, moved, slot);
    return inverse;
  }

  // Subtree of id in pre-order (iterative: trees may be deep).
  static std::vector<int> PreOrder(const PlantGraph& g, int id) {
    std::vector<int> out;
    std::vector<int> stack{id};
    while (!stack.empty()) {
      const int u = stack.back();
      stack.pop_back();
      out.push_back(u);
      const std::vector<int>& b = g.branch_ids_[u];
      for (auto it = b.rbegin(); it != b.rend(); ++it) stack.push_back(*it);
      if (g.successor_id_[u] >= 0) stack.push_back(g.successor_id_[u]);
    }
    return out;
  }
};

PlantGraph::PlantGraph() = default;
PlantGraph::~PlantGraph() = default;
PlantGraph::PlantGraph(const PlantGraph&) = default;
PlantGraph& PlantGraph::operator=(const PlantGraph&) = default;
PlantGraph::PlantGraph(PlantGraph&&) noexcept = default;
PlantGraph& PlantGraph::operator=(PlantGraph&&) noexcept = default;

// ---- storage helpers --------------------------------------------------------

int PlantGraph::AllocateNode() {
  const int id = id_bound();
  pos_of_id_.push_back(-1);
  parent_id_.push_back(-1);
  successor_id_.push_back(-1);
  branch_ids_.emplace_back();
  list_prev_.push_back(-1);
  list_next_.push_back(-1);
  organs_of_.emplace_back();
  return id;
}

void PlantGraph::LinkBefore(int id, int before) {
  if (before < 0) {
    list_prev_[id] = list_tail_;
    list_next_[id] = -1;
    if (list_tail_ >= 0) list_next_[list_tail_] = id;
    list_tail_ = id;
    if (list_head_ < 0) list_head_ = id;
    return;
  }
  const int prev = list_prev_[before];
  list_prev_[id] = prev;
  list_next_[id] = before;
  list_prev_[before] = id;
  if (prev >= 0) {
    list_next_[prev] = id;
  } else {
    list_head_ = id;
  }
}

void PlantGraph::UnlinkList(int id) {
  const int prev = list_prev_[id];
  const int next = list_next_[id];
  if (prev >= 0) {
    list_next_[prev] = next;
  } else {
    list_head_ = next;
  }
  if (next >= 0) {
    list_prev_[next] = prev;
  } else {
    list_tail_ = prev;
  }
  list_prev_[id] = list_next_[id] = -1;
}

void PlantGraph::AttachToParent(int id,
                                int parent,
                                EdgeType edge,
                                int branch_slot) {
  parent_id_[id] = parent;
  if (edge == EdgeType::kSuccessor) {
    successor_id_[parent] = id;
  } else {
    std::vector<int>& b = branch_ids_[parent];
    const int at = branch_slot < 0
                       ? static_cast<int>(b.size())
                       : std::min(branch_slot, static_cast<int>(b.size()));
    b.insert(b.begin() + at, id);
  }
}

int PlantGraph::DetachFromParent(int id) {
  const int parent = parent_id_[id];
  parent_id_[id] = -1;
  if (parent < 0) return -1;
  if (successor_id_[parent] == id) {
    successor_id_[parent] = -1;
    return -1;
  }
  std::vector<int>& b = branch_ids_[parent];
  const auto it = std::find(b.begin(), b.end(), id);
  const int slot = static_cast<int>(it - b.begin());
  if (it != b.end()) b.erase(it);
  return slot;
}

void PlantGraph::CheckLive(NodeId id, const char* what) const {
  PLANTKIT_CHECK(Impl::IsLive(*this, id.value))
      << what << ": node id " << id.value << " is not in the graph";
}

// ---- normalization
// ------------------------------------------------------------

void PlantGraph::EnsureNormalized() const {
  if (dirty_) Normalize();
}

void PlantGraph::Normalize() const {
  if (!dirty_) return;
  // Walk the preference list; a node whose parent is not placed yet waits
  // under it and is placed right after it (depth first, in list order).
  const int bound = id_bound();
  std::vector<int> order;
  order.reserve(num_alive_);
  std::vector<char> placed(bound, 0);
  std::vector<int> wait_head(bound, -1), wait_tail(bound, -1),
      wait_next(bound, -1);
  std::vector<int> stack;
  for (int v = list_head_; v >= 0; v = list_next_[v]) {
    const int p = parent_id_[v];
    if (p >= 0 && !placed[p]) {
      if (wait_tail[p] < 0) {
        wait_head[p] = v;
      } else {
        wait_next[wait_tail[p]] = v;
      }
      wait_tail[p] = v;
      continue;
    }
    stack.push_back(v);
    while (!stack.empty()) {
      const int u = stack.back();
      stack.pop_back();
      order.push_back(u);
      placed[u] = 1;
      // Push the waiting children in reverse so they come out in list order.
      const size_t mark = stack.size();
      for (int w = wait_head[u]; w >= 0; w = wait_next[w]) stack.push_back(w);
      std::reverse(stack.begin() + mark, stack.end());
    }
  }
  std::vector<PlantNode> nodes(order.size());
  for (size_t k = 0; k < order.size(); ++k) {
    nodes[k] = std::move(nodes_[pos_of_id_[order[k]]]);
    pos_of_id_[order[k]] = static_cast<int>(k);
  }
  for (size_t k = 0; k < order.size(); ++k) {
    const int p = parent_id_[order[k]];
    nodes[k].parent = p >= 0 ? pos_of_id_[p] : -1;
  }
  nodes_ = std::move(nodes);
  id_of_pos_ = std::move(order);
  dirty_ = false;
}

std::vector<NodeId> PlantGraph::ResetIds() {
  Normalize();
  const int n = num_alive_;
  std::vector<NodeId> old_ids(n);
  std::vector<int> parent(n), successor(n), prev(n), next(n);
  std::vector<std::vector<int>> branches(n), organs_of(n);
  // Organs keep their order, renumbered densely.
  std::vector<int> organ_new(organs_.size(), -1);
  std::vector<Organ> organs;
  organs.reserve(num_organs_);
  for (size_t o = 0; o < organs_.size(); ++o) {
    if (!organ_alive_[o]) continue;
    organ_new[o] = static_cast<int>(organs.size());
    organs.push_back(std::move(organs_[o]));
  }
  for (int i = 0; i < n; ++i) {
    const int old = id_of_pos_[i];
    old_ids[i] = NodeId(old);
    parent[i] = parent_id_[old] >= 0 ? pos_of_id_[parent_id_[old]] : -1;
    successor[i] =
        successor_id_[old] >= 0 ? pos_of_id_[successor_id_[old]] : -1;
    for (int b : branch_ids_[old]) branches[i].push_back(pos_of_id_[b]);
    for (int o : organs_of_[old]) {
      organs_of[i].push_back(organ_new[o]);
      organs[organ_new[o]].node = NodeId(i);
    }
    prev[i] = i - 1;
    next[i] = i + 1 < n ? i + 1 : -1;
  }
  parent_id_ = std::move(parent);
  successor_id_ = std::move(successor);
  branch_ids_ = std::move(branches);
  organs_of_ = std::move(organs_of);
  list_prev_ = std::move(prev);
  list_next_ = std::move(next);
  list_head_ = n > 0 ? 0 : -1;
  list_tail_ = n - 1;
  pos_of_id_.resize(n);
  for (int i = 0; i < n; ++i) {
    pos_of_id_[i] = i;
    id_of_pos_[i] = i;
  }
  root_ = n > 0 ? NodeId(0) : NodeId();
  organs_ = std::move(organs);
  organ_alive_.assign(organs_.size(), 1);
  return old_ids;
}

// ---- index view -----------------------------------------------------------

int PlantGraph::AddRoot(const Eigen::Vector3d& position,
                        double radius,
                        BranchType type) {
  PLANTKIT_CHECK(num_alive_ == 0) << "the graph already has a root";
  EnsureNormalized();
  PlantNode n;
  n.position = position;
  n.radius = radius;
  n.branch_type = type;
  const int id = AllocateNode();
  Impl::CreateLeaf(*this, id, std::move(n), -1, EdgeType::kSuccessor, -1, -1);
  return 0;
}

int PlantGraph::AddNode(int parent,
                        EdgeType edge,
                        const Eigen::Vector3d& position,
                        double radius,
                        BranchType type) {
  PLANTKIT_CHECK(parent >= 0 && parent < size())
      << "parent index " << parent << " out of range [0, " << size() << ")";
  EnsureNormalized();
  const int parent_id = id_of_pos_[parent];
  if (edge == EdgeType::kSuccessor) {
    PLANTKIT_CHECK(successor_id_[parent_id] < 0)
        << "node " << parent << " already has a successor (node "
        << pos_of_id_[successor_id_[parent_id]] << ")";
  }
  PlantNode n;
  n.position = position;
  n.radius = radius;
  n.branch_type = type;
  const int index = size();
  const int id = AllocateNode();
  Impl::CreateLeaf(*this, id, std::move(n), parent_id, edge, -1, -1);
  return index;
}

const PlantNode& PlantGraph::node(int i) const {
  EnsureNormalized();
  PLANTKIT_CHECK(i >= 0 && i < size())
      << "node index " << i << " out of range [0, " << size() << ")";
  return nodes_[i];
}

PlantNode& PlantGraph::mutable_node(int i) {
  EnsureNormalized();
  PLANTKIT_CHECK(i >= 0 && i < size())
      << "node index " << i << " out of range [0, " << size() << ")";
  return nodes_[i];
}

const std::vector<PlantNode>& PlantGraph::nodes() const {
  EnsureNormalized();
  return nodes_;
}

std::vector<int> PlantGraph::Children(int i) const {
  const NodeId id = id_of(i);
  std::vector<int> out;
  if (successor_id_[id.value] >= 0)
    out.push_back(pos_of_id_[successor_id_[id.value]]);
  for (int b : branch_ids_[id.value]) out.push_back(pos_of_id_[b]);
  return out;
}

int PlantGraph::Successor(int i) const {
  const NodeId id = id_of(i);
  const int s = successor_id_[id.value];
  return s >= 0 ? pos_of_id_[s] : -1;
}

std::vector<Axis> PlantGraph::Axes() const {
  EnsureNormalized();
  std::vector<Axis> axes;
  if (empty()) return axes;
  std::vector<int> axis_of(nodes_.size(), -1);
  // Exact sizes first (each axis's chain is walked twice): growing the node
  // lists one push at a time was 4 allocations per short axis.
  int num_axes = 0;
  for (const PlantNode& n : nodes_)
    num_axes += n.parent < 0 || n.edge != EdgeType::kSuccessor;
  axes.reserve(num_axes);
  // Nodes are topologically ordered, so an axis start is met before anything it
  // bears.
  for (int i = 0; i < size(); ++i) {
    const PlantNode& n = nodes_[i];
    if (n.parent >= 0 && n.edge == EdgeType::kSuccessor) continue;
    Axis axis;
    axis.base_node = n.parent;
    axis.parent_axis = n.parent >= 0 ? axis_of[n.parent] : -1;
    axis.order = axis.parent_axis >= 0 ? axes[axis.parent_axis].order + 1 : 0;
    axis.branch_type = n.branch_type;
    size_t length = 0;
    for (int k = id_of_pos_[i]; k >= 0; k = successor_id_[k]) ++length;
    axis.nodes.reserve(length);
    for (int k = id_of_pos_[i]; k >= 0; k = successor_id_[k]) {
      const int index = pos_of_id_[k];
      axis.nodes.push_back(index);
      axis_of[index] = static_cast<int>(axes.size());
    }
    axes.push_back(std::move(axis));
  }
  return axes;
}

std::vector<int> PlantGraph::AxisOfNodes() const {
  std::vector<int> axis_of(size(), -1);
  const std::vector<Axis> axes = Axes();
  for (size_t a = 0; a < axes.size(); ++a) {
    for (int k : axes[a].nodes) axis_of[k] = static_cast<int>(a);
  }
  return axis_of;
}

std::vector<int> PlantGraph::BranchOrders() const {
  EnsureNormalized();
  std::vector<int> order(nodes_.size(), 0);
  for (int i = 0; i < size(); ++i) {
    const PlantNode& n = nodes_[i];
    if (n.parent < 0) continue;
    order[i] = order[n.parent] + (n.edge == EdgeType::kBranch ? 1 : 0);
  }
  return order;
}

int PlantGraph::MaxBranchOrder() const {
  const std::vector<int> order = BranchOrders();
  return order.empty() ? 0 : *std::max_element(order.begin(), order.end());
}

std::vector<int> PlantGraph::RanksFromTop() const {
  std::vector<int> rank(size(), 0);
  for (const Axis& axis : Axes()) {
    const int n = static_cast<int>(axis.nodes.size());
    for (int k = 0; k < n; ++k) rank[axis.nodes[k]] = n - k;
  }
  return rank;
}

double PlantGraph::InternodeLength(int i) const {
  const PlantNode& n = node(i);
  if (n.parent < 0) return 0.0;
  return (n.position - nodes_[n.parent].position).norm();
}

double PlantGraph::TotalLength() const {
  EnsureNormalized();
  double total = 0.0;
  for (int i = 0; i < size(); ++i) total += InternodeLength(i);
  return total;
}

bool PlantGraph::IsValid(std::string* error) const {
  EnsureNormalized();
  std::ostringstream why;
  int roots = 0;
  for (int i = 0; i < size(); ++i) {
    const PlantNode& n = nodes_[i];
    if (n.parent < 0) {
      ++roots;
    } else if (n.parent >= i) {
      why << "node " << i << " has parent " << n.parent
          << " that is not before it";
      break;
    }
    if (!n.position.allFinite()) {
      why << "node " << i << " has a non-finite position";
      break;
    }
    if (!(n.radius >= 0.0) || !std::isfinite(n.radius)) {
      why << "node " << i << " has radius " << n.radius << " (must be >= 0)";
      break;
    }
    if (n.complex < -1 || n.complex >= static_cast<int>(complexes_.size())) {
      why << "node " << i << " names complex " << n.complex << " of "
          << complexes_.size();
      break;
    }
  }
  if (why.str().empty() && !nodes_.empty() && roots != 1) {
    why << "the graph has " << roots << " roots (must be 1)";
  }
  if (why.str().empty()) {
    for (size_t o = 0; o < organs_.size(); ++o) {
      if (!organ_alive_[o]) continue;
      const Organ& organ = organs_[o];
      if (!Impl::IsLive(*this, organ.node.value)) {
        why << "organ " << o << " is borne by node id " << organ.node.value
            << " that is not in the graph";
        break;
      }
      if (!organ.position.allFinite() || !std::isfinite(organ.length) ||
          !std::isfinite(organ.width) || organ.length < 0.0 ||
          organ.width < 0.0) {
        why << "organ " << o << " has a non-finite position or a bad size";
        break;
      }
    }
  }
  if (why.str().empty()) return true;
  if (error) *error = why.str();
  return false;
}

// ---- id view --------------------------------------------------------------

NodeId PlantGraph::id_of(int index) const {
  EnsureNormalized();
  PLANTKIT_CHECK(index >= 0 && index < size())
      << "node index " << index << " out of range [0, " << size() << ")";
  return NodeId(id_of_pos_[index]);
}

int PlantGraph::index_of(NodeId id) const {
  CheckLive(id, "index_of");
  EnsureNormalized();
  return pos_of_id_[id.value];
}

bool PlantGraph::contains(NodeId id) const {
  return Impl::IsLive(*this, id.value);
}

const PlantNode& PlantGraph::node(NodeId id) const {
  CheckLive(id, "node");
  return nodes_[pos_of_id_[id.value]];
}

PlantNode& PlantGraph::mutable_node(NodeId id) {
  CheckLive(id, "mutable_node");
  return nodes_[pos_of_id_[id.value]];
}

NodeId PlantGraph::parent(NodeId id) const {
  CheckLive(id, "parent");
  return NodeId(parent_id_[id.value]);
}

EdgeType PlantGraph::edge(NodeId id) const { return node(id).edge; }

NodeId PlantGraph::successor(NodeId id) const {
  CheckLive(id, "successor");
  return NodeId(successor_id_[id.value]);
}

const std::vector<int>& PlantGraph::branch_children(NodeId id) const {
  CheckLive(id, "branch_children");
  return branch_ids_[id.value];
}

std::vector<NodeId> PlantGraph::children(NodeId id) const {
  CheckLive(id, "children");
  std::vector<NodeId> out;
  if (successor_id_[id.value] >= 0) out.emplace_back(successor_id_[id.value]);
  for (int b : branch_ids_[id.value]) out.emplace_back(b);
  return out;
}

double PlantGraph::InternodeLength(NodeId id) const {
  CheckLive(id, "InternodeLength");
  const int p = parent_id_[id.value];
  if (p < 0) return 0.0;
  return (nodes_[pos_of_id_[id.value]].position -
          nodes_[pos_of_id_[p]].position)
      .norm();
}

// ---- edits ----------------------------------------------------------------

EditResult PlantGraph::AddNode(NodeId parent,
                               EdgeType edge,
                               const PlantNode& data) {
  return AddNode(parent, edge, data, NodeId(id_bound()));
}

EditResult PlantGraph::AddNode(NodeId parent,
                               EdgeType edge,
                               const PlantNode& data,
                               NodeId new_id) {
  PLANTKIT_CHECK(new_id.valid() && !contains(new_id))
      << "node id " << new_id.value << " is negative or already in the graph";
  EditResult result;
  if (num_alive_ == 0) {
    PLANTKIT_CHECK(!parent.valid())
        << "the graph is empty: the first node is the root (no parent)";
  } else {
    CheckLive(parent, "AddNode");
    if (edge == EdgeType::kSuccessor) {
      PLANTKIT_CHECK(successor_id_[parent.value] < 0)
          << "node id " << parent.value << " already has a successor (id "
          << successor_id_[parent.value] << ")";
    }
  }
  while (id_bound() <= new_id.value) AllocateNode();
  const int id = new_id.value;
  Impl::CreateLeaf(*this, id, data, num_alive_ == 0 ? -1 : parent.value, edge,
                   -1, -1);
  result.added.emplace_back(id);
  Step undo;
  undo.kind = Kind::kDeleteLeaf;
  undo.id = id;
  result.undo.push_back(std::move(undo));
  return result;
}

EditResult PlantGraph::RemoveSubtree(NodeId id) {
  CheckLive(id, "RemoveSubtree");
  PLANTKIT_CHECK(parent_id_[id.value] >= 0)
      << "node id " << id.value << " is the root (cannot be removed)";
  EditResult result;
  const std::vector<int> pre = Impl::PreOrder(*this, id.value);
  // Reverse pre-order removes children before parents, later branches first.
  for (auto it = pre.rbegin(); it != pre.rend(); ++it) {
    const int u = *it;
    const std::vector<int> organs = organs_of_[u];
    for (auto o = organs.rbegin(); o != organs.rend(); ++o) {
      result.undo.push_back(Impl::OrganDetach(*this, *o));
      result.removed_organs.emplace_back(*o);
    }
    result.undo.push_back(Impl::DeleteLeaf(*this, u));
  }
  for (int u : pre) result.removed.emplace_back(NodeId(u), NodeId());
  return result;
}

EditResult PlantGraph::ReparentSubtree(NodeId id,
                                       NodeId new_parent,
                                       EdgeType edge) {
  CheckLive(id, "ReparentSubtree");
  CheckLive(new_parent, "ReparentSubtree");
  PLANTKIT_CHECK(parent_id_[id.value] >= 0)
      << "node id " << id.value << " is the root (cannot be re-parented)";
  for (int a = new_parent.value; a >= 0; a = parent_id_[a]) {
    PLANTKIT_CHECK(a != id.value)
        << "node id " << new_parent.value << " is in the subtree of node id "
        << id.value << " (the graph would not be a tree)";
  }
  if (edge == EdgeType::kSuccessor) {
    const int s = successor_id_[new_parent.value];
    PLANTKIT_CHECK(s < 0 || s == id.value)
        << "node id " << new_parent.value << " already has a successor (id "
        << s << ")";
  }
  EditResult result;
  result.undo.push_back(
      Impl::Move(*this, id.value, new_parent.value, edge, -1));
  return result;
}

EditResult PlantGraph::SplitInternode(NodeId child, const PlantNode& data) {
  CheckLive(child, "SplitInternode");
  PLANTKIT_CHECK(parent_id_[child.value] >= 0)
      << "node id " << child.value << " is the root (no internode ends there)";
  EditResult result;
  const int id = AllocateNode();
  PlantNode n = data;
  const PlantNode& c = nodes_[pos_of_id_[child.value]];
  n.branch_type = c.branch_type;
  n.complex = c.complex;
  Impl::Expand(*this, id, std::move(n), child.value, child.value);
  result.added.emplace_back(id);
  Step undo;
  undo.kind = Kind::kContract;
  undo.id = id;
  result.undo.push_back(std::move(undo));
  return result;
}

EditResult PlantGraph::MergeIntoParent(NodeId id) {
  CheckLive(id, "MergeIntoParent");
  const int x = id.value;
  const int parent = parent_id_[x];
  PLANTKIT_CHECK(parent >= 0)
      << "node id " << x << " is the root (it has no parent to merge into)";
  EditResult result;
  const std::vector<int> organs = organs_of_[x];
  for (int o : organs) {
    result.undo.push_back(Impl::OrganMove(*this, o, parent, -1));
    result.moved_organs.emplace_back(o);
  }
  const std::vector<int> branches = branch_ids_[x];
  int slot = -1;
  if (nodes_[pos_of_id_[x]].edge == EdgeType::kBranch) {
    const std::vector<int>& pb = branch_ids_[parent];
    slot =
        static_cast<int>(std::find(pb.begin(), pb.end(), x) - pb.begin()) + 1;
  }
  for (int b : branches) {
    result.undo.push_back(
        Impl::Move(*this, b, parent, EdgeType::kBranch, slot));
    if (slot >= 0) ++slot;
  }
  result.undo.push_back(Impl::Contract(*this, x));
  result.removed.emplace_back(NodeId(x), NodeId(parent));
  return result;
}

EditResult PlantGraph::GraftSubtree(NodeId parent,
                                    EdgeType edge,
                                    const PlantGraph& source,
                                    NodeId source_root) {
  PLANTKIT_CHECK(&source != this) << "grafting a graph onto itself";
  PLANTKIT_CHECK(!source.empty()) << "the source graph is empty";
  const NodeId src_root = source_root.valid() ? source_root : source.root();
  source.CheckLive(src_root, "GraftSubtree (source)");
  if (num_alive_ > 0) {
    CheckLive(parent, "GraftSubtree");
    if (edge == EdgeType::kSuccessor) {
      PLANTKIT_CHECK(successor_id_[parent.value] < 0)
          << "node id " << parent.value << " already has a successor";
    }
  }
  source.EnsureNormalized();
  std::vector<char> in_subtree(source.id_bound(), 0);
  for (int u : Impl::PreOrder(source, src_root.value)) in_subtree[u] = 1;
  EditResult result;
  std::vector<int> new_id(source.id_bound(), -1);
  for (int i = 0; i < source.size(); ++i) {
    const int s = source.id_of_pos_[i];
    if (!in_subtree[s]) continue;
    const int id = AllocateNode();
    new_id[s] = id;
    const bool is_root = s == src_root.value;
    const int p = is_root ? (num_alive_ == 0 ? -1 : parent.value)
                          : new_id[source.parent_id_[s]];
    PlantNode data = source.nodes_[i];
    // Complexes belong to their graph; a graft does not bring them along.
    data.complex = -1;
    Impl::CreateLeaf(*this, id, std::move(data), p,
                     is_root ? edge : source.nodes_[i].edge, -1, -1);
    result.added.emplace_back(id);
    result.source_to_new.emplace_back(NodeId(s), NodeId(id));
    Step undo;
    undo.kind = Kind::kDeleteLeaf;
    undo.id = id;
    result.undo.push_back(std::move(undo));
    for (int o : source.organs_of_[s]) {
      Organ organ = source.organs_[o];
      organ.node = NodeId(id);
      const OrganId oid = AddOrgan(organ);
      Step undo_organ;
      undo_organ.kind = Kind::kOrganDetach;
      undo_organ.organ_id = oid.value;
      result.undo.push_back(std::move(undo_organ));
    }
  }
  return result;
}

EditResult PlantGraph::ExtractSubtree(NodeId id, PlantGraph* out) {
  CheckLive(id, "ExtractSubtree");
  PLANTKIT_CHECK(out != nullptr && out != this) << "no output graph";
  PlantGraph sub;
  sub.GraftSubtree(NodeId(), EdgeType::kSuccessor, *this, id);
  sub.mutable_node(sub.root()).edge = EdgeType::kSuccessor;
  EditResult result = RemoveSubtree(id);
  *out = std::move(sub);
  return result;
}

void PlantGraph::ApplyStep(const Step& step) {
  switch (step.kind) {
    case Kind::kDeleteLeaf:
      Impl::DeleteLeaf(*this, step.id);
      break;
    case Kind::kCreateLeaf:
      Impl::CreateLeaf(*this, step.id, step.data, step.parent, step.edge,
                       step.slot, step.list_before);
      break;
    case Kind::kMove:
      Impl::Move(*this, step.id, step.parent, step.edge, step.slot);
      break;
    case Kind::kContract:
      Impl::Contract(*this, step.id);
      break;
    case Kind::kExpand:
      Impl::Expand(*this, step.id, step.data, step.child, step.list_before);
      break;
    case Kind::kOrganDetach:
      Impl::OrganDetach(*this, step.organ_id);
      break;
    case Kind::kOrganAttach:
      Impl::OrganAttach(*this, step.organ_id, step.organ, step.slot);
      break;
    case Kind::kOrganMove:
      Impl::OrganMove(*this, step.organ_id, step.parent, step.slot);
      break;
  }
}

void PlantGraph::Undo(const EditResult& result) {
  for (auto it = result.undo.rbegin(); it != result.undo.rend(); ++it) {
    ApplyStep(*it);
  }
}

// ---- organs -----------------------------------------------------------------

OrganId PlantGraph::AddOrgan(const Organ& organ) {
  return AddOrgan(organ, OrganId(static_cast<int>(organs_.size())));
}

OrganId PlantGraph::AddOrgan(const Organ& organ, OrganId id) {
  CheckLive(organ.node, "AddOrgan");
  PLANTKIT_CHECK(id.valid() && !contains(id))
      << "organ id " << id.value << " is negative or already in the graph";
  while (static_cast<int>(organs_.size()) <= id.value) {
    organs_.emplace_back();
    organ_alive_.push_back(0);
  }
  Impl::OrganAttach(*this, id.value, organ, -1);
  return id;
}

bool PlantGraph::contains(OrganId id) const {
  return id.value >= 0 && id.value < static_cast<int>(organs_.size()) &&
         organ_alive_[id.value];
}

void PlantGraph::RemoveOrgan(OrganId id) {
  PLANTKIT_CHECK(contains(id))
      << "organ id " << id.value << " is not in the graph";
  Impl::OrganDetach(*this, id.value);
}

const Organ& PlantGraph::organ(OrganId id) const {
  PLANTKIT_CHECK(contains(id))
      << "organ id " << id.value << " is not in the graph";
  return organs_[id.value];
}

Organ& PlantGraph::mutable_organ(OrganId id) {
  PLANTKIT_CHECK(contains(id))
      << "organ id " << id.value << " is not in the graph";
  return organs_[id.value];
}

void PlantGraph::MoveOrgan(OrganId id, NodeId node) {
  PLANTKIT_CHECK(contains(id))
      << "organ id " << id.value << " is not in the graph";
  CheckLive(node, "MoveOrgan");
  Impl::OrganMove(*this, id.value, node.value, -1);
}

std::vector<OrganId> PlantGraph::organ_ids() const {
  std::vector<OrganId> out;
  out.reserve(num_organs_);
  for (size_t o = 0; o < organs_.size(); ++o) {
    if (organ_alive_[o]) out.emplace_back(static_cast<int>(o));
  }
  return out;
}

const std::vector<int>& PlantGraph::organs_of(NodeId node) const {
  CheckLive(node, "organs_of");
  return organs_of_[node.value];
}

int PlantGraph::AddComplex(const PlantComplex& complex) {
  complexes_.push_back(complex);
  return static_cast<int>(complexes_.size()) - 1;
}

// ---- comparison
// ---------------------------------------------------------------

namespace {

bool SameNode(const PlantNode& a, const PlantNode& b) {
  return a.position == b.position && a.radius == b.radius &&
         a.parent == b.parent && a.edge == b.edge &&
         a.branch_type == b.branch_type && a.label == b.label &&
         a.features == b.features && a.radius_source == b.radius_source &&
         a.position_source == b.position_source &&
         a.measured_length == b.measured_length &&
         a.inclination == b.inclination && a.azimuth == b.azimuth &&
         a.complex == b.complex;
}

bool SameOrgan(const Organ& a, const Organ& b) {
  return a.type == b.type && a.node == b.node &&
         a.template_name == b.template_name && a.position == b.position &&
         a.orientation.coeffs() == b.orientation.coeffs() &&
         a.length == b.length && a.width == b.width &&
         a.size_source == b.size_source && a.pose_source == b.pose_source &&
         a.stage == b.stage && a.label == b.label && a.tip == b.tip &&
         a.width_point == b.width_point && a.normal == b.normal &&
         a.inclination == b.inclination && a.azimuth == b.azimuth &&
         a.roll == b.roll && a.features == b.features;
}

bool SameComplex(const PlantComplex& a, const PlantComplex& b) {
  return a.scale == b.scale && a.label == b.label && a.complex == b.complex &&
         a.edge == b.edge && a.parent == b.parent && a.position == b.position &&
         a.radius == b.radius && a.features == b.features;
}

}  // namespace

bool PlantGraph::SameAs(const PlantGraph& other,
                        std::string* difference) const {
  EnsureNormalized();
  other.EnsureNormalized();
  std::ostringstream why;
  if (size() != other.size()) {
    why << "sizes " << size() << " and " << other.size();
  } else if (root_ != other.root_) {
    why << "root ids " << root_.value << " and " << other.root_.value;
  } else {
    for (int i = 0; i < size() && why.str().empty(); ++i) {
      const int a = id_of_pos_[i];
      const int b = other.id_of_pos_[i];
      if (a != b) {
        why << "index " << i << ": ids " << a << " and " << b;
      } else if (!SameNode(nodes_[i], other.nodes_[i])) {
        why << "index " << i << " (id " << a << "): node data differ";
      } else if (successor_id_[a] != other.successor_id_[b] ||
                 branch_ids_[a] != other.branch_ids_[b] ||
                 parent_id_[a] != other.parent_id_[b]) {
        why << "index " << i << " (id " << a << "): topology differs";
      } else if (organs_of_[a] != other.organs_of_[b]) {
        why << "index " << i << " (id " << a << "): organ lists differ";
      }
    }
  }
  if (why.str().empty()) {
    const std::vector<OrganId> oa = organ_ids(), ob = other.organ_ids();
    if (oa != ob) {
      why << "organ ids differ (" << oa.size() << " and " << ob.size() << ")";
    } else {
      for (OrganId o : oa) {
        if (!SameOrgan(organs_[o.value], other.organs_[o.value])) {
          why << "organ " << o.value << " differs";
          break;
        }
      }
    }
  }
  if (why.str().empty()) {
    if (complexes_.size() != other.complexes_.size()) {
      why << "complex counts " << complexes_.size() << " and "
          << other.complexes_.size();
    } else {
      for (size_t c = 0; c < complexes_.size(); ++c) {
        if (!SameComplex(complexes_[c], other.complexes_[c])) {
          why << "complex " << c << " differs";
          break;
        }
      }
    }
  }
  if (why.str().empty()) return true;
  if (difference) *difference = why.str();
  return false;
}

}  // namespace plantkit
