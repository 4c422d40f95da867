#include "plantkit/reconstruct/measurement_regulation.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <sstream>
#include <utility>

#include "plantkit/data_formats/branch_type.h"
#include "plantkit/data_formats/check.h"
#include "plantkit/data_formats/enum_names.h"

namespace plantkit {
namespace {

std::string Where(const std::string& source_name, int line, int press_number) {
  if (line > 0) {
    return source_name.empty() ? "line " + std::to_string(line)
                               : source_name + ":" + std::to_string(line);
  }
  const std::string press = "press " + std::to_string(press_number);
  return source_name.empty() ? press : source_name + ": " + press;
}

// Length, inclination, azimuth, width and pose of a digitized leaf from its
// points (see AddLeafPoint).
void UpdateLeafGeometry(Organ* leaf) {
  leaf->length = 0.0;
  leaf->width = 0.0;
  leaf->inclination.reset();
  leaf->azimuth.reset();
  leaf->normal.reset();
  leaf->size_source = ValueSource::kUnknown;
  leaf->pose_source = ValueSource::kUnknown;
  leaf->orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  if (leaf->tip) {
    const Eigen::Vector3d midrib = *leaf->tip - leaf->position;
    leaf->length = midrib.norm();
    axis = midrib / leaf->length;
    leaf->inclination = std::asin(std::clamp(axis.z(), -1.0, 1.0));
    leaf->azimuth = std::atan2(axis.y(), axis.x());
    leaf->size_source = ValueSource::kMeasured;
  }
  if (leaf->width_point) {
    const Eigen::Vector3d w = *leaf->width_point - leaf->position;
    const Eigen::Vector3d across = leaf->tip ? w - w.dot(axis) * axis : w;
    leaf->width = 2.0 * across.norm();
    leaf->size_source = ValueSource::kMeasured;
    if (leaf->tip && across.norm() > 0.0) {
      Eigen::Vector3d normal = axis.cross(across).normalized();
      if (normal.z() < 0.0) normal = -normal;
      leaf->normal = normal;
      Eigen::Matrix3d frame;
      frame << axis, normal.cross(axis), normal;
      leaf->orientation = Eigen::Quaterniond(frame);
      leaf->pose_source = ValueSource::kMeasured;
    }
  }
}

std::string Centimetres(double metres) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.2f cm", metres * 100.0);
  return buf;
}

}  // namespace

bool MeasurementRegulationOptions::IsValid(std::string* error) const {
  std::ostringstream why;
  if (!(std::isfinite(end_of_branch_tolerance) &&
        end_of_branch_tolerance > 0.0)) {
    why << "end_of_branch_tolerance = " << end_of_branch_tolerance
        << " (must be > 0 m)";
  } else if (!(std::isfinite(insertion_tolerance) &&
               insertion_tolerance > 0.0)) {
    why << "insertion_tolerance = " << insertion_tolerance
        << " (must be > 0 m)";
  } else if (!(std::isfinite(split_min_distance) &&
               split_min_distance >= 0.0)) {
    why << "split_min_distance = " << split_min_distance << " (must be >= 0 m)";
  }
  if (why.str().empty()) return true;
  if (error) *error = why.str();
  return false;
}

namespace {
constexpr EnumName<PressKind> kPressKindNames[] = {
    {PressKind::kFirstPoint, "first_point"},
    {PressKind::kNode, "node"},
    {PressKind::kEndOfBranch, "end_of_branch"},
    {PressKind::kRepeatedTip, "repeated_tip"},
    {PressKind::kInsertion, "insertion"},
    {PressKind::kLeafBase, "leaf"},
    {PressKind::kLeafTip, "leaf_tip"},
    {PressKind::kLeafWidth, "leaf_width"}};
}  // namespace

const char* ToString(PressKind kind) { return NameOf(kPressKindNames, kind); }

std::string PressOutcome::ToString() const {
  std::ostringstream out;
  if (source_line > 0) out << "line " << source_line << ": ";
  switch (kind) {
    case PressKind::kFirstPoint:
      out << "base of the trunk (node " << node << ")";
      break;
    case PressKind::kNode:
      out << "node " << node_in_axis << " of axis " << axis << " (node " << node
          << "), internode " << Centimetres(distance);
      if (split_node >= 0)
        out << "; inserted node " << split_node << " on axis " << bearing_axis;
      break;
    case PressKind::kEndOfBranch:
      out << "end of axis " << axis << " at node " << node;
      break;
    case PressKind::kRepeatedTip:
      out << "repeated tip press on axis " << axis << " (ignored)";
      break;
    case PressKind::kInsertion:
      out << "insertion of axis " << axis << " on axis " << bearing_axis;
      if (splits_internode) {
        out << ", splitting internode " << split_from << "->" << split_to;
      } else {
        out << " at node " << bearing_node;
      }
      out << " (" << Centimetres(distance) << " from the axis)";
      break;
    case PressKind::kLeafBase:
      out << "leaf " << organ << " on node " << node << " of axis " << axis;
      break;
    case PressKind::kLeafTip: {
      char buf[64];
      std::snprintf(buf, sizeof(buf), "%.1f", inclination_deg);
      out << "tip of leaf " << organ << ", midrib " << Centimetres(distance)
          << ", inclination " << buf << " deg";
      break;
    }
    case PressKind::kLeafWidth:
      out << "width of leaf " << organ << ": " << Centimetres(distance);
      break;
  }
  return out.str();
}

// A uniform grid over the internodes for the insertion lookup. An internode
// is registered in the cells of points sampled along it at most
// insertion_tolerance apart; with cells of 2 x insertion_tolerance, every
// internode within insertion_tolerance of a press is registered in one of the
// 27 cells around the press's cell. Entries are never removed: an internode
// that changes (a split, an undo) gets a new version and its old entries are
// skipped, so the grid only grows with the presses.
class MeasurementRegulation::SegmentGrid {
 public:
  explicit SegmentGrid(double tolerance)
      : tolerance_(tolerance), cell_(2.0 * tolerance) {}

  // (Re)registers the internode parent -> child (ids), replacing the old one.
  void Set(int child, const Eigen::Vector3d& s0, const Eigen::Vector3d& s1) {
    Grow(child);
    const int version = ++version_[child];
    const double length = (s1 - s0).norm();
    const double steps = std::ceil(length / tolerance_);
    if (!(steps <= kMaxSamples)) {
      // Very long (or non-finite) internodes are checked on every lookup.
      long_.push_back({child, version});
      return;
    }
    const int m = std::max(1, static_cast<int>(steps));
    Cell last{INT32_MIN, INT32_MIN, INT32_MIN};
    for (int k = 0; k <= m; ++k) {
      const Eigen::Vector3d q = s0 + (static_cast<double>(k) / m) * (s1 - s0);
      const Cell c = CellOf(q);
      if (c == last) continue;
      last = c;
      Insert(c, child, version);
    }
  }
  // Forgets the internode ending at child.
  void Remove(int child) {
    Grow(child);
    ++version_[child];
  }

  // Calls f(child) once for each internode that may lie within tolerance.
  template <typename F>
  void ForEachNear(const Eigen::Vector3d& p, F f) {
    ++stamp_;
    const Cell c = CellOf(p);
    auto visit = [&](int child, int version) {
      if (version_[child] != version || seen_[child] == stamp_) return;
      seen_[child] = stamp_;
      f(child);
    };
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          const Cell q{Clamp(int64_t{c.x} + dx), Clamp(int64_t{c.y} + dy),
                       Clamp(int64_t{c.z} + dz)};
          for (int e = Find(q); e >= 0; e = entries_[e].next) {
            visit(entries_[e].child, entries_[e].version);
          }
        }
      }
    }
    for (const Entry& e : long_) visit(e.child, e.version);
  }

 private:
  static constexpr double kMaxSamples = 4096;
  struct Cell {
    int32_t x, y, z;
    bool operator==(const Cell& o) const {
      return x == o.x && y == o.y && z == o.z;
    }
  };
  struct Entry {
    int child;
    int version;
    int next = -1;
  };
  static int32_t Clamp(int64_t v) {
    return static_cast<int32_t>(
        std::clamp<int64_t>(v, INT32_MIN + 2, INT32_MAX - 2));
  }
  Cell CellOf(const Eigen::Vector3d& q) const {
    auto axis = [&](double v) {
      const double c = std::floor(v / cell_);
      if (!(c > -2e9)) return INT32_MIN + 2;
      if (!(c < 2e9)) return INT32_MAX - 2;
      return static_cast<int32_t>(c);
    };
    return {axis(q.x()), axis(q.y()), axis(q.z())};
  }
  static uint64_t Hash(const Cell& c) {
    uint64_t h = static_cast<uint32_t>(c.x) * 0x9E3779B97F4A7C15ull;
    h ^= static_cast<uint32_t>(c.y) * 0xC2B2AE3D27D4EB4Full + (h << 6);
    h ^= static_cast<uint32_t>(c.z) * 0x165667B19E3779F9ull + (h >> 3);
    return h ^ (h >> 29);
  }
  void Grow(int child) {
    if (child >= static_cast<int>(version_.size())) {
      version_.resize(child + 1, 0);
      seen_.resize(child + 1, 0);
    }
  }
  // Open addressing: slot -> cell and the head of its entry list.
  int Find(const Cell& c) const {
    if (keys_.empty()) return -1;
    const size_t mask = keys_.size() - 1;
    for (size_t i = Hash(c) & mask;; i = (i + 1) & mask) {
      if (heads_[i] < 0) return -1;
      if (keys_[i] == c) return heads_[i];
    }
  }
  void Insert(const Cell& c, int child, int version) {
    if ((used_ + 1) * 2 > keys_.size()) Rehash();
    const size_t mask = keys_.size() - 1;
    size_t i = Hash(c) & mask;
    while (heads_[i] >= 0 && !(keys_[i] == c)) i = (i + 1) & mask;
    if (heads_[i] < 0) {
      keys_[i] = c;
      ++used_;
    }
    entries_.push_back({child, version, heads_[i]});
    heads_[i] = static_cast<int>(entries_.size()) - 1;
  }
  void Rehash() {
    std::vector<Cell> keys = std::move(keys_);
    std::vector<int> heads = std::move(heads_);
    const size_t capacity = std::max<size_t>(1024, keys.size() * 2);
    keys_.assign(capacity, Cell{0, 0, 0});
    heads_.assign(capacity, -1);
    const size_t mask = capacity - 1;
    for (size_t j = 0; j < keys.size(); ++j) {
      if (heads[j] < 0) continue;
      size_t i = Hash(keys[j]) & mask;
      while (heads_[i] >= 0) i = (i + 1) & mask;
      keys_[i] = keys[j];
      heads_[i] = heads[j];
    }
  }

  double tolerance_;
  double cell_;
  std::vector<Cell> keys_;
  std::vector<int> heads_;
  size_t used_ = 0;
  std::vector<Entry> entries_;
  std::vector<Entry> long_;
  std::vector<int> version_;  // by child id; 0 = never registered
  std::vector<int> seen_;
  int stamp_ = 0;
};

// The nearest point of the digitized axes to a press.
struct MeasurementRegulation::Nearest {
  double d = std::numeric_limits<double>::infinity();
  int axis = -1;
  NodeId child;  // internode ending here; invalid: the root alone
  double along = 0.0;
  double length = 0.0;
  Eigen::Vector3d foot = Eigen::Vector3d::Zero();
};

MeasurementRegulation::MeasurementRegulation(
    const MeasurementRegulationOptions& options)
    : options_(options) {
  std::string error;
  PLANTKIT_CHECK(options_.IsValid(&error)) << error;
  grid_ = std::make_unique<SegmentGrid>(options_.insertion_tolerance);
}

MeasurementRegulation::~MeasurementRegulation() = default;
MeasurementRegulation::MeasurementRegulation(MeasurementRegulation&&) noexcept =
    default;
MeasurementRegulation& MeasurementRegulation::operator=(
    MeasurementRegulation&&) noexcept = default;

void MeasurementRegulation::Reset() {
  presses_.clear();
  records_.clear();
  state_ = State::kExpectFirstPoint;
  axes_.clear();
  axis_of_.clear();
  pending_ = false;
  last_press_.setZero();
  last_node_ = NodeId();
  last_leaf_ = OrganId();
  graph_ = PlantGraph();
  grid_ = std::make_unique<SegmentGrid>(options_.insertion_tolerance);
}

PlantGraph MeasurementRegulation::FinishedGraph() const& {
  PlantGraph out = graph_;
  out.ResetIds();
  return out;
}

PlantGraph MeasurementRegulation::FinishedGraph() && {
  PlantGraph out = std::move(graph_);
  Reset();
  out.ResetIds();
  return out;
}

NodeId MeasurementRegulation::AddGraphNode(NodeId parent,
                                           EdgeType edge,
                                           const Eigen::Vector3d& p,
                                           int source_line,
                                           int axis) {
  PlantNode data;
  data.position = p;
  data.branch_type = DefaultBranchTypeForOrder(axes_[axis].order);
  if (source_line > 0) {
    data.features["digitizer_line"] = std::to_string(source_line);
  }
  const NodeId id = graph_.AddNode(parent, edge, data).added.front();
  if (id.value >= static_cast<int>(axis_of_.size())) {
    axis_of_.resize(id.value + 1, -1);
  }
  axis_of_[id.value] = axis;
  if (parent.valid()) {
    grid_->Set(id.value, graph_.node(parent).position, p);
  }
  return id;
}

// True when internode a lies nearer the base of their common axis than b.
// Walks both toward the base in step, so adjacent internodes (the usual tie:
// a press at a node) cost one step.
bool MeasurementRegulation::NearerBase(NodeId a, NodeId b) const {
  const int axis = axis_of_[a.value];
  NodeId wa = a, wb = b;
  while (true) {
    wb = graph_.parent(wb);
    if (wb == a) return true;  // a is below b
    if (!wb.valid() || axis_of_[wb.value] != axis) return false;
    wa = graph_.parent(wa);
    if (wa == b) return false;
    if (!wa.valid() || axis_of_[wa.value] != axis) return true;
  }
}

MeasurementRegulation::Nearest MeasurementRegulation::FindNearest(
    const Eigen::Vector3d& p) {
  Nearest best;
  if (graph_.size() == 1) {
    // The trunk is the root alone.
    best.d = (p - graph_.node(graph_.root()).position).norm();
    best.axis = 0;
    best.foot = graph_.node(graph_.root()).position;
    return best;
  }
  grid_->ForEachNear(p, [&](int child_value) {
    const NodeId child(child_value);
    const Eigen::Vector3d& s0 = graph_.node(graph_.parent(child)).position;
    const Eigen::Vector3d& s1 = graph_.node(child).position;
    const Eigen::Vector3d ab = s1 - s0;
    const double length2 = ab.squaredNorm();
    double t = 0.0;
    if (length2 > 0.0) t = std::clamp((p - s0).dot(ab) / length2, 0.0, 1.0);
    const Eigen::Vector3d foot = s0 + t * ab;
    const double d = (p - foot).norm();
    const int axis = axis_of_[child_value];
    // Ties go to the axis digitized first, then the internode nearer the base.
    bool better = d < best.d;
    if (!better && d == best.d) {
      better = axis < best.axis ||
               (axis == best.axis && NearerBase(child, best.child));
    }
    if (better) {
      best.d = d;
      best.axis = axis;
      best.child = child;
      best.length = std::sqrt(length2);
      best.along = t * best.length;
      best.foot = foot;
    }
  });
  return best;
}

void MeasurementRegulation::FillIndices(PressOutcome* outcome) const {
  auto index = [&](NodeId id) { return id.valid() ? graph_.index_of(id) : -1; };
  outcome->node = index(outcome_ids_.node);
  outcome->bearing_node = index(outcome_ids_.bearing_node);
  outcome->split_from = index(outcome_ids_.split_from);
  outcome->split_to = index(outcome_ids_.split_to);
  outcome->split_node = index(outcome_ids_.split_node);
}

Status MeasurementRegulation::AddPoint(const Eigen::Vector3d& p,
                                       int source_line,
                                       PressOutcome* outcome) {
  return AddPoint(p, source_line, std::string(), outcome);
}

Status MeasurementRegulation::AddPoint(const Eigen::Vector3d& p,
                                       int source_line,
                                       const std::string& source_name,
                                       PressOutcome* outcome) {
  Press press{p, source_line, source_name};
  PressOutcome local;
  outcome_ids_ = OutcomeIds();
  Status status = Apply(press, outcome ? outcome : &local);
  if (!status.ok()) return status;
  presses_.push_back(std::move(press));
  last_leaf_ = OrganId();  // a tip or width press follows its leaf
  if (outcome) FillIndices(outcome);
  return status;
}

Status MeasurementRegulation::Undo() {
  if (presses_.empty()) return Status::InvalidInput("undo: no press to undo");
  const PressRecord record = records_.back();
  switch (record.kind) {
    case PressKind::kFirstPoint:
      Reset();
      return Status::Ok();
    case PressKind::kEndOfBranch:
      state_ = State::kOnBranch;
      break;
    case PressKind::kRepeatedTip:
      break;
    case PressKind::kLeafBase:
      graph_.RemoveOrgan(record.organ);
      break;
    case PressKind::kLeafTip:
    case PressKind::kLeafWidth: {
      Organ& leaf = graph_.mutable_organ(record.organ);
      (record.kind == PressKind::kLeafTip ? leaf.tip : leaf.width_point)
          .reset();
      UpdateLeafGeometry(&leaf);
      break;
    }
    case PressKind::kInsertion:
      axes_.pop_back();
      pending_ = false;
      state_ = State::kExpectInsertion;
      break;
    case PressKind::kNode: {
      AxisRecord& axis = axes_[axis_of_[record.node.value]];
      const NodeId parent = graph_.parent(record.node);
      graph_.RemoveSubtree(record.node);
      grid_->Remove(record.node.value);
      if (--axis.num_nodes == 0) {
        // The first node of a branch: back to the pending insertion.
        axis.first = axis.tip = NodeId();
        pending_ = true;
        if (record.split_node.valid()) {
          const NodeId child = graph_.successor(record.split_node);
          AxisRecord& bearing = axes_[axis_of_[child.value]];
          if (bearing.first == record.split_node) bearing.first = child;
          --bearing.num_nodes;
          graph_.MergeIntoParent(record.split_node);
          grid_->Remove(record.split_node.value);
          grid_->Set(child.value, graph_.node(graph_.parent(child)).position,
                     graph_.node(child).position);
        }
      } else {
        axis.tip = parent;
      }
      break;
    }
  }
  last_press_ = record.previous_last_press;
  last_node_ = record.previous_last_node;
  last_leaf_ = record.previous_last_leaf;
  records_.pop_back();
  presses_.pop_back();
  return Status::Ok();
}

Status MeasurementRegulation::Apply(const Press& press, PressOutcome* outcome) {
  const Eigen::Vector3d& p = press.position;
  const std::string where =
      Where(press.source_name, press.source_line, num_presses() + 1);
  if (!p.allFinite()) {
    return Status::InvalidInput(where + ": non-finite point");
  }
  *outcome = PressOutcome();
  outcome->source_line = press.source_line;
  const double eob = options_.end_of_branch_tolerance;
  PressRecord record;
  record.previous_last_press = last_press_;
  record.previous_last_node = last_node_;
  record.previous_last_leaf = last_leaf_;

  if (state_ == State::kExpectFirstPoint) {
    AxisRecord trunk;
    axes_.push_back(trunk);
    const NodeId root =
        AddGraphNode(NodeId(), EdgeType::kSuccessor, p, press.source_line, 0);
    axes_[0].first = axes_[0].tip = root;
    axes_[0].num_nodes = 1;
    state_ = State::kOnBranch;
    last_press_ = p;
    outcome->kind = PressKind::kFirstPoint;
    outcome->axis = 0;
    outcome_ids_.node = root;
    outcome->node_in_axis = 0;
    record.kind = PressKind::kFirstPoint;
    record.node = root;
    records_.push_back(record);
    last_node_ = root;
    return Status::Ok();
  }

  const int current = static_cast<int>(axes_.size()) - 1;

  if (state_ == State::kExpectInsertion) {
    const double to_tip = (p - last_press_).norm();
    if (to_tip <= eob) {
      outcome->kind = PressKind::kRepeatedTip;
      outcome->axis = current;
      outcome_ids_.node = axes_[current].tip;
      outcome->distance = to_tip;
      record.kind = PressKind::kRepeatedTip;
      records_.push_back(record);
      return Status::Ok();
    }
    const Nearest best = FindNearest(p);
    if (!(best.d <= options_.insertion_tolerance)) {
      // The grid only sees what is near; the message gives the true distance
      // (a scan, on this error path only).
      double nearest = best.d;
      for (int c = 0; c < graph_.id_bound(); ++c) {
        const NodeId child(c);
        if (!graph_.contains(child) || !graph_.parent(child).valid()) continue;
        const Eigen::Vector3d& s0 = graph_.node(graph_.parent(child)).position;
        const Eigen::Vector3d ab = graph_.node(child).position - s0;
        const double length2 = ab.squaredNorm();
        double t = 0.0;
        if (length2 > 0.0) t = std::clamp((p - s0).dot(ab) / length2, 0.0, 1.0);
        nearest = std::min(nearest, (p - (s0 + t * ab)).norm());
      }
      return Status::InvalidInput(
          where + ": insertion point is " + Centimetres(nearest) +
          " from the nearest digitized axis (insertion_tolerance " +
          Centimetres(options_.insertion_tolerance) +
          "); after an end of branch the next point must lie on an already "
          "digitized axis");
    }
    AxisRecord branch;
    branch.parent_axis = best.axis;
    branch.order = axes_[best.axis].order + 1;
    branch.press = p;
    if (!best.child.valid()) {
      branch.bearing_node = graph_.root();
      branch.attachment = graph_.node(graph_.root()).position;
    } else {
      const double from_end = best.length - best.along;
      if (std::min(best.along, from_end) <= options_.split_min_distance) {
        branch.bearing_node =
            best.along <= from_end ? graph_.parent(best.child) : best.child;
        branch.attachment = graph_.node(branch.bearing_node).position;
      } else {
        branch.split_child = best.child;
        branch.attachment = best.foot;
      }
    }
    outcome->kind = PressKind::kInsertion;
    outcome->axis = current + 1;
    outcome->bearing_axis = best.axis;
    outcome->distance = best.d;
    outcome->attachment = branch.attachment;
    if (branch.split_child.valid()) {
      outcome->splits_internode = true;
      outcome_ids_.split_from = graph_.parent(branch.split_child);
      outcome_ids_.split_to = branch.split_child;
    } else {
      outcome_ids_.bearing_node = branch.bearing_node;
    }
    axes_.push_back(branch);
    pending_ = true;
    state_ = State::kOnBranch;
    last_press_ = p;
    record.kind = PressKind::kInsertion;
    records_.push_back(record);
    return Status::Ok();
  }

  // State::kOnBranch.
  if (pending_) {
    AxisRecord& branch = axes_[current];
    if ((p - branch.press).norm() <= eob) {
      return Status::InvalidInput(
          where +
          ": the branch ends at its insertion point (no node digitized on "
          "it); press the first node of the branch");
    }
    NodeId base = branch.bearing_node;
    if (branch.split_child.valid()) {
      // Cut the internode in place: the new node takes the child's slot.
      const NodeId child = branch.split_child;
      const int bearing_axis = axis_of_[child.value];
      PlantNode data;
      data.position = branch.attachment;
      data.features["digitizer_split"] = "1";
      base = graph_.SplitInternode(child, data).added.front();
      if (base.value >= static_cast<int>(axis_of_.size())) {
        axis_of_.resize(base.value + 1, -1);
      }
      axis_of_[base.value] = bearing_axis;
      AxisRecord& bearing = axes_[bearing_axis];
      if (bearing.first == child) bearing.first = base;
      ++bearing.num_nodes;
      grid_->Set(base.value, graph_.node(graph_.parent(base)).position,
                 branch.attachment);
      grid_->Set(child.value, branch.attachment, graph_.node(child).position);
      record.split_node = base;
    }
    const NodeId id =
        AddGraphNode(base, EdgeType::kBranch, p, press.source_line, current);
    AxisRecord& axis = axes_[current];
    axis.first = axis.tip = id;
    axis.num_nodes = 1;
    pending_ = false;
    last_press_ = p;
    outcome->kind = PressKind::kNode;
    outcome->axis = current;
    outcome_ids_.node = id;
    outcome->node_in_axis = 0;
    const Eigen::Vector3d& base_position = graph_.node(base).position;
    outcome->distance = (p - base_position).norm();
    outcome->bearing_axis = axis.parent_axis;
    outcome_ids_.bearing_node = base;
    outcome->attachment = base_position;
    if (record.split_node.valid()) {
      outcome->splits_internode = true;
      outcome_ids_.split_node = base;
    }
    record.kind = PressKind::kNode;
    record.node = id;
    records_.push_back(record);
    last_node_ = id;
    return Status::Ok();
  }

  AxisRecord& axis = axes_[current];
  const NodeId tip = axis.tip;
  const double step = (p - last_press_).norm();
  if (step <= eob) {
    state_ = State::kExpectInsertion;
    outcome->kind = PressKind::kEndOfBranch;
    outcome->axis = current;
    outcome_ids_.node = tip;
    outcome->distance = step;
    record.kind = PressKind::kEndOfBranch;
    records_.push_back(record);
    return Status::Ok();
  }
  const NodeId id =
      AddGraphNode(tip, EdgeType::kSuccessor, p, press.source_line, current);
  AxisRecord& grown = axes_[current];
  grown.tip = id;
  ++grown.num_nodes;
  last_press_ = p;
  outcome->kind = PressKind::kNode;
  outcome->axis = current;
  outcome_ids_.node = id;
  outcome->node_in_axis = grown.num_nodes - 1;
  outcome->distance = (p - graph_.node(tip).position).norm();
  record.kind = PressKind::kNode;
  record.node = id;
  records_.push_back(record);
  last_node_ = id;
  return Status::Ok();
}

Status MeasurementRegulation::AddLeafPoint(PressKind part,
                                           const Eigen::Vector3d& p,
                                           const Eigen::Vector3d* angles_deg,
                                           int source_line,
                                           const std::string& source_name,
                                           PressOutcome* outcome) {
  const std::string where = Where(source_name, source_line, num_presses() + 1);
  auto bad = [&](const std::string& why) {
    return Status::InvalidInput(where + ": " + why);
  };
  if (!p.allFinite() || (angles_deg && !angles_deg->allFinite())) {
    return bad("non-finite leaf point");
  }
  PressRecord record;
  record.kind = part;
  record.previous_last_press = last_press_;
  record.previous_last_node = last_node_;
  record.previous_last_leaf = last_leaf_;
  PressOutcome local;
  PressOutcome* out = outcome ? outcome : &local;
  *out = PressOutcome();
  out->kind = part;
  out->source_line = source_line;
  if (part == PressKind::kLeafBase) {
    if (!last_node_.valid()) {
      return bad(
          "a leaf before any node (digitize the node that bears it "
          "first)");
    }
    Organ leaf;
    leaf.type = OrganType::kLeaf;
    leaf.node = last_node_;
    leaf.position = p;
    if (source_line > 0)
      leaf.features["digitizer_line"] = std::to_string(source_line);
    if (angles_deg) {
      constexpr double kRad = 3.14159265358979323846 / 180.0;
      leaf.roll = (*angles_deg)[2] * kRad;
      char buf[96];
      std::snprintf(buf, sizeof(buf), "%.3f %.3f %.3f", (*angles_deg)[0],
                    (*angles_deg)[1], (*angles_deg)[2]);
      leaf.features["stylus_angles_deg"] = buf;
    }
    record.organ = graph_.AddOrgan(leaf);
    last_leaf_ = record.organ;
  } else {
    if (!last_leaf_.valid() || !graph_.contains(last_leaf_)) {
      return bad(
          std::string(part == PressKind::kLeafTip ? "leaf tip" : "leaf width") +
          " without a leaf (press the leaf's base first)");
    }
    Organ& leaf = graph_.mutable_organ(last_leaf_);
    if (part == PressKind::kLeafTip) {
      if (leaf.tip)
        return bad("a second tip for leaf " + std::to_string(last_leaf_.value));
      if (leaf.width_point)
        return bad("the leaf tip after its width (order: base, tip, width)");
      if (!((p - leaf.position).norm() > 0.0))
        return bad("the leaf tip is on its base");
      leaf.tip = p;
    } else {
      if (leaf.width_point)
        return bad("a second width for leaf " +
                   std::to_string(last_leaf_.value));
      leaf.width_point = p;
    }
    UpdateLeafGeometry(&leaf);
    record.organ = last_leaf_;
    out->distance = part == PressKind::kLeafTip ? leaf.length : leaf.width;
    if (leaf.inclination)
      out->inclination_deg = *leaf.inclination * 180.0 / 3.14159265358979323846;
  }
  const Organ& leaf = graph_.organ(record.organ);
  out->organ = record.organ.value;
  out->axis = leaf.node.value < static_cast<int>(axis_of_.size())
                  ? axis_of_[leaf.node.value]
                  : -1;
  outcome_ids_ = OutcomeIds();
  outcome_ids_.node = leaf.node;
  records_.push_back(record);
  presses_.push_back(Press{p, source_line, source_name});
  if (outcome) FillIndices(outcome);
  return Status::Ok();
}

Status PlantGraphFromDigitizer(const DigitizerRecording& recording,
                               const MeasurementRegulationOptions& options,
                               PlantGraph* graph) {
  std::string error;
  if (!options.IsValid(&error)) {
    return Status::InvalidInput("measurement regulation options: " + error);
  }
  if (recording.points.empty()) {
    return Status::InvalidInput((recording.source_name.empty()
                                     ? std::string("digitizer recording")
                                     : recording.source_name) +
                                ": no points");
  }
  MeasurementRegulation regulation(options);
  size_t next_leaf = 0;
  for (size_t k = 0; k < recording.points.size(); ++k) {
    const DigitizerPoint& point = recording.points[k];
    Status status = regulation.AddPoint(point.position, point.line,
                                        recording.source_name, nullptr);
    if (!status.ok()) return status;
    for (; next_leaf < recording.leaves.size() &&
           recording.leaves[next_leaf].after_points <= static_cast<int>(k + 1);
         ++next_leaf) {
      const DigitizerLeaf& leaf = recording.leaves[next_leaf];
      status =
          regulation.AddLeafPoint(PressKind::kLeafBase, leaf.base,
                                  leaf.has_angles ? &leaf.angles_deg : nullptr,
                                  leaf.line, recording.source_name, nullptr);
      if (status.ok() && leaf.has_tip) {
        status = regulation.AddLeafPoint(PressKind::kLeafTip, leaf.tip, nullptr,
                                         leaf.tip_line, recording.source_name,
                                         nullptr);
      }
      if (status.ok() && leaf.has_width_point) {
        status = regulation.AddLeafPoint(
            PressKind::kLeafWidth, leaf.width_point, nullptr, leaf.width_line,
            recording.source_name, nullptr);
      }
      if (!status.ok()) return status;
    }
  }
  *graph = std::move(regulation).FinishedGraph();
  return Status::Ok();
}

Status ReadPlantGraphFromDigitizerFile(
    const std::string& path,
    const MeasurementRegulationOptions& options,
    PlantGraph* graph) {
  DigitizerRecording recording;
  Status status = ReadDigitizerText(path, &recording);
  if (!status.ok()) return status;
  return PlantGraphFromDigitizer(recording, options, graph);
}

}  // namespace plantkit
