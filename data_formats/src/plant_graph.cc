#include "plantkit/data_formats/plant_graph.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "plantkit/data_formats/check.h"

namespace plantkit {

const char* ToString(EdgeType type) {
  return type == EdgeType::kSuccessor ? "<" : "+";
}

int PlantGraph::AddRoot(const Eigen::Vector3d& position,
                        double radius,
                        BranchType type) {
  PLANTKIT_CHECK(nodes_.empty()) << "the graph already has a root";
  PlantNode n;
  n.position = position;
  n.radius = radius;
  n.parent = -1;
  n.edge = EdgeType::kSuccessor;
  n.branch_type = type;
  nodes_.push_back(std::move(n));
  successor_.push_back(-1);
  branches_.emplace_back();
  return 0;
}

int PlantGraph::AddNode(int parent,
                        EdgeType edge,
                        const Eigen::Vector3d& position,
                        double radius,
                        BranchType type) {
  PLANTKIT_CHECK(parent >= 0 && parent < size())
      << "parent index " << parent << " out of range [0, " << size() << ")";
  const int index = size();
  if (edge == EdgeType::kSuccessor) {
    PLANTKIT_CHECK(successor_[parent] < 0)
        << "node " << parent << " already has a successor (node "
        << successor_[parent] << ")";
    successor_[parent] = index;
  } else {
    branches_[parent].push_back(index);
  }
  PlantNode n;
  n.position = position;
  n.radius = radius;
  n.parent = parent;
  n.edge = edge;
  n.branch_type = type;
  nodes_.push_back(std::move(n));
  successor_.push_back(-1);
  branches_.emplace_back();
  return index;
}

std::vector<int> PlantGraph::Children(int i) const {
  std::vector<int> out;
  if (successor_.at(i) >= 0) out.push_back(successor_[i]);
  out.insert(out.end(), branches_[i].begin(), branches_[i].end());
  return out;
}

int PlantGraph::Successor(int i) const { return successor_.at(i); }

std::vector<Axis> PlantGraph::Axes() const {
  std::vector<Axis> axes;
  if (nodes_.empty()) return axes;
  std::vector<int> axis_of(nodes_.size(), -1);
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
    for (int k = i; k >= 0; k = successor_[k]) {
      axis.nodes.push_back(k);
      axis_of[k] = static_cast<int>(axes.size());
    }
    axes.push_back(std::move(axis));
  }
  return axes;
}

std::vector<int> PlantGraph::AxisOfNodes() const {
  std::vector<int> axis_of(nodes_.size(), -1);
  const std::vector<Axis> axes = Axes();
  for (size_t a = 0; a < axes.size(); ++a) {
    for (int k : axes[a].nodes) axis_of[k] = static_cast<int>(a);
  }
  return axis_of;
}

std::vector<int> PlantGraph::BranchOrders() const {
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
  std::vector<int> rank(nodes_.size(), 0);
  for (const Axis& axis : Axes()) {
    const int n = static_cast<int>(axis.nodes.size());
    for (int k = 0; k < n; ++k) rank[axis.nodes[k]] = n - k;
  }
  return rank;
}

double PlantGraph::InternodeLength(int i) const {
  const PlantNode& n = nodes_.at(i);
  if (n.parent < 0) return 0.0;
  return (n.position - nodes_[n.parent].position).norm();
}

double PlantGraph::TotalLength() const {
  double total = 0.0;
  for (int i = 0; i < size(); ++i) total += InternodeLength(i);
  return total;
}

bool PlantGraph::IsValid(std::string* error) const {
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
  }
  if (why.str().empty() && !nodes_.empty() && roots != 1) {
    why << "the graph has " << roots << " roots (must be 1)";
  }
  if (why.str().empty()) return true;
  if (error) *error = why.str();
  return false;
}

}  // namespace plantkit
