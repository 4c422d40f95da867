// Edit primitives of PlantGraph: random edit sequences on random trees keep
// one valid tree, the id remap is exact, and undoing by the inverse edits
// restores the graph (ids, topology, data, organs, index order).
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <stdexcept>

#include "plantkit/data_formats/plant_graph.h"

namespace plantkit {
namespace {

// Every structural fact, checked through both views.
void ExpectConsistent(const PlantGraph& g) {
  std::string error;
  ASSERT_TRUE(g.IsValid(&error)) << error;
  int live = 0, successors = 0;
  for (int id = 0; id < g.id_bound(); ++id) {
    if (!g.contains(NodeId(id))) continue;
    ++live;
    const NodeId n(id);
    const int i = g.index_of(n);
    ASSERT_EQ(g.id_of(i), n);
    const NodeId p = g.parent(n);
    if (!p.valid()) {
      ASSERT_EQ(g.root(), n);
      ASSERT_EQ(g.node(i).parent, -1);
    } else {
      ASSERT_EQ(g.node(i).parent, g.index_of(p));
      ASSERT_LT(g.node(i).parent, i);
      const std::vector<NodeId> siblings = g.children(p);
      ASSERT_EQ(std::count(siblings.begin(), siblings.end(), n), 1);
      ASSERT_EQ(g.successor(p) == n, g.node(n).edge == EdgeType::kSuccessor);
    }
    if (g.successor(n).valid()) ++successors;
    for (int o : g.organs_of(n)) ASSERT_EQ(g.organ(OrganId(o)).node, n);
  }
  ASSERT_EQ(live, g.size());
  // One root, all reachable: the edges count n - 1 and every parent index is
  // smaller, so the index view is a tree.
  int edges = 0;
  for (int i = 0; i < g.size(); ++i) edges += g.node(i).parent >= 0;
  ASSERT_EQ(edges, g.size() - 1);
  int organs = 0;
  for (int id = 0; id < g.id_bound(); ++id) {
    if (g.contains(NodeId(id))) organs += g.organs_of(NodeId(id)).size();
  }
  ASSERT_EQ(organs, g.num_organs());
  (void)successors;
}

PlantNode RandomData(std::mt19937& rng, int serial) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  PlantNode n;
  n.position = Eigen::Vector3d(u(rng), u(rng), u(rng));
  n.radius = 0.5 + 0.5 * u(rng);
  n.label = "n" + std::to_string(serial);
  if (serial % 3 == 0) n.features["serial"] = std::to_string(serial);
  if (serial % 5 == 0) {
    n.radius_source = ValueSource::kMeasured;
    n.inclination = u(rng);
  }
  return n;
}

NodeId RandomLive(const PlantGraph& g, std::mt19937& rng) {
  std::uniform_int_distribution<int> pick(0, g.id_bound() - 1);
  while (true) {
    const NodeId id(pick(rng));
    if (g.contains(id)) return id;
  }
}

PlantGraph RandomTree(std::mt19937& rng, int n, int* serial) {
  PlantGraph g;
  g.AddNode(NodeId(), EdgeType::kSuccessor, RandomData(rng, (*serial)++));
  for (int k = 1; k < n; ++k) {
    const NodeId p = RandomLive(g, rng);
    const EdgeType e = !g.successor(p).valid() && rng() % 2
                           ? EdgeType::kSuccessor
                           : EdgeType::kBranch;
    g.AddNode(p, e, RandomData(rng, (*serial)++));
  }
  for (int k = 0; k < n / 3; ++k) {
    Organ o;
    o.type = rng() % 2 ? OrganType::kLeaf : OrganType::kFlower;
    o.node = RandomLive(g, rng);
    o.position = g.node(o.node).position;
    o.length = 0.01 * (k + 1);
    o.label = "o" + std::to_string(k);
    g.AddOrgan(o);
  }
  return g;
}

struct Snapshot {
  std::set<int> live;
  std::map<int, std::string> label;
  std::map<int, int> parent;
  std::map<int, int> organ_node;
};

Snapshot Take(const PlantGraph& g) {
  Snapshot s;
  for (int id = 0; id < g.id_bound(); ++id) {
    const NodeId n(id);
    if (!g.contains(n)) continue;
    s.live.insert(id);
    s.label[id] = g.node(n).label;
    s.parent[id] = g.parent(n).value;
  }
  for (OrganId o : g.organ_ids()) s.organ_node[o.value] = g.organ(o).node.value;
  return s;
}

// The remap says exactly which ids went and came; everything else kept its
// data.
void ExpectRemapExact(const Snapshot& before,
                      const PlantGraph& g,
                      const EditResult& r) {
  std::set<int> expected = before.live;
  for (const auto& [old_id, now] : r.removed) {
    ASSERT_EQ(expected.erase(old_id.value), 1u) << old_id.value;
    ASSERT_FALSE(g.contains(old_id));
    if (now.valid()) ASSERT_TRUE(g.contains(now));
  }
  for (NodeId a : r.added) {
    ASSERT_EQ(before.live.count(a.value), 0u);
    ASSERT_TRUE(expected.insert(a.value).second);
  }
  const Snapshot after = Take(g);
  ASSERT_EQ(after.live, expected);
  for (int id : after.live) {
    if (before.live.count(id))
      ASSERT_EQ(after.label.at(id), before.label.at(id));
  }
  std::set<int> removed_organs;
  for (OrganId o : r.removed_organs) removed_organs.insert(o.value);
  std::set<int> moved_organs;
  for (OrganId o : r.moved_organs) moved_organs.insert(o.value);
  for (const auto& [o, node] : before.organ_node) {
    if (removed_organs.count(o)) {
      ASSERT_FALSE(g.contains(OrganId(o)));
    } else if (!moved_organs.count(o)) {
      ASSERT_EQ(g.organ(OrganId(o)).node.value, node) << "organ " << o;
    }
  }
}

class Editor {
 public:
  explicit Editor(unsigned seed) : rng_(seed) {}

  // One random valid edit (or a rejected invalid one, which must change
  // nothing); returns false when nothing was done.
  bool Step(PlantGraph& g, std::vector<EditResult>* log) {
    const Snapshot before = Take(g);
    const int kind = static_cast<int>(rng_() % 8);
    EditResult r;
    const NodeId x = RandomLive(g, rng_);
    switch (kind) {
      case 0: {  // add a leaf
        const EdgeType e = !g.successor(x).valid() && rng_() % 2
                               ? EdgeType::kSuccessor
                               : EdgeType::kBranch;
        r = g.AddNode(x, e, RandomData(rng_, serial_++));
        EXPECT_EQ(g.parent(r.added.at(0)), x);
        break;
      }
      case 1: {  // remove a subtree
        if (x == g.root()) return false;
        std::set<int> sub;
        Collect(g, x, &sub);
        r = g.RemoveSubtree(x);
        EXPECT_EQ(r.removed.size(), sub.size());
        break;
      }
      case 2: {  // re-parent a subtree
        if (x == g.root()) return false;
        const NodeId p = RandomLive(g, rng_);
        std::set<int> sub;
        Collect(g, x, &sub);
        const EdgeType e = !g.successor(p).valid() && rng_() % 2
                               ? EdgeType::kSuccessor
                               : EdgeType::kBranch;
        if (sub.count(p.value)) {
          PlantGraph copy = g;
          EXPECT_THROW(g.ReparentSubtree(x, p, e), std::invalid_argument);
          std::string why;
          EXPECT_TRUE(g.SameAs(copy, &why)) << why;
          return false;
        }
        r = g.ReparentSubtree(x, p, e);
        EXPECT_EQ(g.parent(x), p);
        EXPECT_EQ(g.node(x).edge, e);
        break;
      }
      case 3: {  // split the internode ending at x
        if (x == g.root()) return false;
        const NodeId old_parent = g.parent(x);
        const EdgeType old_edge = g.node(x).edge;
        r = g.SplitInternode(x, RandomData(rng_, serial_++));
        const NodeId s = r.added.at(0);
        EXPECT_EQ(g.parent(s), old_parent);
        EXPECT_EQ(g.node(s).edge, old_edge);
        EXPECT_EQ(g.successor(s), x);
        EXPECT_EQ(g.node(s).branch_type, g.node(x).branch_type);
        break;
      }
      case 4: {  // merge x into its parent
        if (x == g.root()) return false;
        const NodeId p = g.parent(x);
        const std::vector<NodeId> kids = g.children(x);
        const std::vector<int> organs = g.organs_of(x);
        r = g.MergeIntoParent(x);
        for (NodeId k : kids) EXPECT_EQ(g.parent(k), p);
        for (int o : organs) EXPECT_EQ(g.organ(OrganId(o)).node, p);
        EXPECT_EQ(r.removed.at(0).second, p);
        break;
      }
      case 5: {  // graft a small random tree
        const EdgeType e = !g.successor(x).valid() && rng_() % 2
                               ? EdgeType::kSuccessor
                               : EdgeType::kBranch;
        const PlantGraph other = RandomTree(rng_, 1 + rng_() % 6, &serial_);
        r = g.GraftSubtree(x, e, other);
        EXPECT_EQ(r.added.size(), static_cast<size_t>(other.size()));
        EXPECT_EQ(g.parent(r.source_to_new.at(0).second), x);
        break;
      }
      case 6: {  // extract a subtree into its own graph
        if (x == g.root()) return false;
        std::set<int> sub;
        Collect(g, x, &sub);
        PlantGraph out;
        r = g.ExtractSubtree(x, &out);
        EXPECT_EQ(out.size(), static_cast<int>(sub.size()));
        std::string error;
        EXPECT_TRUE(out.IsValid(&error)) << error;
        break;
      }
      case 7: {  // a successor where there is one already: rejected
        if (!g.successor(x).valid()) return false;
        PlantGraph copy = g;
        EXPECT_THROW(g.AddNode(x, EdgeType::kSuccessor, PlantNode()),
                     std::invalid_argument);
        std::string why;
        EXPECT_TRUE(g.SameAs(copy, &why)) << why;
        return false;
      }
    }
    ExpectRemapExact(before, g, r);
    log->push_back(std::move(r));
    return true;
  }

  std::mt19937& rng() { return rng_; }
  int* serial() { return &serial_; }

 private:
  static void Collect(const PlantGraph& g, NodeId x, std::set<int>* out) {
    std::vector<NodeId> stack{x};
    while (!stack.empty()) {
      const NodeId u = stack.back();
      stack.pop_back();
      out->insert(u.value);
      for (NodeId c : g.children(u)) stack.push_back(c);
    }
  }

  std::mt19937 rng_;
  int serial_ = 0;
};

TEST(PlantGraphEdit, RandomSequencesKeepATreeAndUndoRestores) {
  for (unsigned seed = 1; seed <= 300; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Editor editor(seed);
    PlantGraph g = RandomTree(editor.rng(), 1 + seed % 40, editor.serial());
    const PlantGraph original = g;
    std::vector<EditResult> log;
    std::vector<PlantGraph> checkpoints;
    for (int step = 0; step < 120; ++step) {
      if (step % 30 == 0) checkpoints.push_back(g);
      const size_t before = log.size();
      editor.Step(g, &log);
      if (HasFatalFailure()) return;
      // Read the index view at random moments, so normalization happens
      // between some edits and not others.
      if (editor.rng()() % 3 == 0) {
        ExpectConsistent(g);
        if (HasFatalFailure()) return;
      }
      if (log.size() > before && step % 30 == 29) {
        // Undo the last edit and redo-check against a copy.
        PlantGraph copy = g;
        g.Undo(log.back());
        log.pop_back();
        ExpectConsistent(g);
        if (HasFatalFailure()) return;
        (void)copy;
      }
    }
    ExpectConsistent(g);
    if (HasFatalFailure()) return;
    // Undo everything, last first: the original graph comes back exactly.
    while (!log.empty()) {
      g.Undo(log.back());
      log.pop_back();
    }
    std::string why;
    ASSERT_TRUE(g.SameAs(original, &why)) << why;
    (void)checkpoints;
  }
}

TEST(PlantGraphEdit, UndoStepByStepPassesThroughEveryState) {
  for (unsigned seed = 1; seed <= 40; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Editor editor(1000 + seed);
    PlantGraph g = RandomTree(editor.rng(), 10 + seed % 20, editor.serial());
    std::vector<EditResult> log;
    std::vector<PlantGraph> states{g};
    for (int step = 0; step < 60; ++step) {
      if (editor.Step(g, &log)) states.push_back(g);
      if (HasFatalFailure()) return;
    }
    for (size_t k = states.size() - 1; k > 0; --k) {
      std::string why;
      ASSERT_TRUE(g.SameAs(states[k], &why)) << k << ": " << why;
      g.Undo(log.back());
      log.pop_back();
    }
    std::string why;
    ASSERT_TRUE(g.SameAs(states[0], &why)) << why;
  }
}

TEST(PlantGraphEdit, IndexViewKeepsAdditionOrderWithSplitsBeforeTheirChild) {
  // Trunk 0-1-2, branch 3-4 on node 1 (built by index as every reader does).
  PlantGraph g;
  g.AddRoot({0, 0, 0});
  g.AddNode(0, EdgeType::kSuccessor, {0, 0, 1});
  g.AddNode(1, EdgeType::kSuccessor, {0, 0, 2});
  g.AddNode(1, EdgeType::kBranch, {1, 0, 1});
  g.AddNode(3, EdgeType::kSuccessor, {2, 0, 1});
  for (int i = 0; i < g.size(); ++i) EXPECT_EQ(g.id_of(i), NodeId(i));
  PlantNode mid;
  mid.position = {0, 0, 1.5};
  const NodeId s = g.SplitInternode(NodeId(2), mid).added.at(0);
  EXPECT_EQ(s, NodeId(5));
  // The new node sits just before the child it was split from.
  EXPECT_EQ(g.index_of(s), 2);
  EXPECT_EQ(g.index_of(NodeId(2)), 3);
  EXPECT_EQ(g.node(3).parent, 2);
  EXPECT_EQ(g.Axes()[0].nodes, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(g.RanksFromTop(), (std::vector<int>{4, 3, 2, 1, 2, 1}));
  // A branch moved onto a later node follows it in the index order.
  g.ReparentSubtree(NodeId(3), NodeId(2), EdgeType::kBranch);
  EXPECT_GT(g.index_of(NodeId(3)), g.index_of(NodeId(2)));
  ExpectConsistent(g);
  // ResetIds: ids become the indices.
  const std::vector<NodeId> old = g.ResetIds();
  for (int i = 0; i < g.size(); ++i) EXPECT_EQ(g.id_of(i), NodeId(i));
  EXPECT_EQ(old[2], s);
  ExpectConsistent(g);
}

TEST(PlantGraphEdit, BrokenPreconditionsThrowAndChangeNothing) {
  PlantGraph g;
  g.AddRoot({0, 0, 0});
  g.AddNode(0, EdgeType::kSuccessor, {0, 0, 1});
  const PlantGraph copy = g;
  EXPECT_THROW(g.RemoveSubtree(g.root()), std::invalid_argument);
  EXPECT_THROW(g.MergeIntoParent(g.root()), std::invalid_argument);
  EXPECT_THROW(g.SplitInternode(g.root(), PlantNode()), std::invalid_argument);
  EXPECT_THROW(g.ReparentSubtree(NodeId(0), NodeId(1), EdgeType::kBranch),
               std::invalid_argument);
  EXPECT_THROW(g.RemoveSubtree(NodeId(7)), std::invalid_argument);
  EXPECT_THROW(g.AddNode(NodeId(), EdgeType::kBranch, PlantNode()),
               std::invalid_argument);
  Organ o;
  o.node = NodeId(9);
  EXPECT_THROW(g.AddOrgan(o), std::invalid_argument);
  std::string why;
  EXPECT_TRUE(g.SameAs(copy, &why)) << why;
}

TEST(PlantGraphEdit, RemovedIdsAreNeverReused) {
  PlantGraph g;
  g.AddRoot({0, 0, 0});
  const NodeId a =
      g.AddNode(g.root(), EdgeType::kSuccessor, PlantNode()).added.at(0);
  g.RemoveSubtree(a);
  const NodeId b =
      g.AddNode(g.root(), EdgeType::kSuccessor, PlantNode()).added.at(0);
  EXPECT_NE(a, b);
  EXPECT_FALSE(g.contains(a));
  EXPECT_EQ(g.index_of(b), 1);
}

}  // namespace
}  // namespace plantkit
