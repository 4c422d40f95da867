#include "plantkit/reconstruct/measurement_regulation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "plantkit/data_formats/branch_type.h"
#include "plantkit/data_formats/check.h"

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

const char* ToString(PressKind kind) {
  switch (kind) {
    case PressKind::kFirstPoint:
      return "first_point";
    case PressKind::kNode:
      return "node";
    case PressKind::kEndOfBranch:
      return "end_of_branch";
    case PressKind::kRepeatedTip:
      return "repeated_tip";
    case PressKind::kInsertion:
      return "insertion";
  }
  return "unknown";
}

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
  }
  return out.str();
}

MeasurementRegulation::MeasurementRegulation(
    const MeasurementRegulationOptions& options)
    : options_(options) {
  std::string error;
  PLANTKIT_CHECK(options_.IsValid(&error)) << error;
}

void MeasurementRegulation::Reset() {
  presses_.clear();
  state_ = State::kExpectFirstPoint;
  nodes_.clear();
  axes_.clear();
  pending_ = false;
  pending_insertion_ = PendingInsertion();
  last_press_.setZero();
  graph_index_.clear();
  graph_ = PlantGraph();
}

Eigen::Vector3d MeasurementRegulation::AxisPoint(const InternalAxis& axis,
                                                 int k) const {
  return nodes_[AxisPointId(axis, k)].position;
}

// The axis polyline: the bearing node (for a branch), then the axis's nodes.
int MeasurementRegulation::AxisPointId(const InternalAxis& axis, int k) const {
  if (axis.base >= 0) return k == 0 ? axis.base : axis.nodes[k - 1];
  return axis.nodes[k];
}

void MeasurementRegulation::RebuildGraph() {
  graph_ = PlantGraph();
  graph_index_.assign(nodes_.size(), -1);
  for (const InternalAxis& axis : axes_) {
    const BranchType type = DefaultBranchTypeForOrder(axis.order);
    for (size_t k = 0; k < axis.nodes.size(); ++k) {
      const int id = axis.nodes[k];
      const InternalNode& n = nodes_[id];
      int index;
      if (axis.base < 0 && k == 0) {
        index = graph_.AddRoot(n.position, 0.0, type);
      } else {
        const int parent = k == 0 ? axis.base : axis.nodes[k - 1];
        index =
            graph_.AddNode(graph_index_[parent],
                           k == 0 ? EdgeType::kBranch : EdgeType::kSuccessor,
                           n.position, 0.0, type);
      }
      graph_index_[id] = index;
      PlantNode& pn = graph_.mutable_node(index);
      if (n.split) {
        pn.features["digitizer_split"] = "1";
      } else if (n.source_line > 0) {
        pn.features["digitizer_line"] = std::to_string(n.source_line);
      }
    }
  }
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
  Status status = Apply(press, outcome ? outcome : &local);
  if (status.ok()) presses_.push_back(press);
  return status;
}

Status MeasurementRegulation::Undo() {
  if (presses_.empty()) return Status::InvalidInput("undo: no press to undo");
  std::vector<Press> keep(presses_.begin(), presses_.end() - 1);
  Reset();
  // Replaying is simple and obviously consistent with AddPoint; plants are
  // small enough (thousands of presses) for this to be instant.
  for (const Press& press : keep) {
    PressOutcome ignored;
    Status status = Apply(press, &ignored);
    if (!status.ok()) {
      return Status::Internal("undo: replay failed: " + status.message());
    }
    presses_.push_back(press);
  }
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

  if (state_ == State::kExpectFirstPoint) {
    nodes_.push_back({p, press.source_line, false});
    InternalAxis trunk;
    trunk.nodes.push_back(0);
    axes_.push_back(trunk);
    graph_index_.push_back(graph_.AddRoot(p, 0.0, BranchType::kTrunk));
    if (press.source_line > 0) {
      graph_.mutable_node(0).features["digitizer_line"] =
          std::to_string(press.source_line);
    }
    state_ = State::kOnBranch;
    last_press_ = p;
    outcome->kind = PressKind::kFirstPoint;
    outcome->axis = 0;
    outcome->node = 0;
    outcome->node_in_axis = 0;
    return Status::Ok();
  }

  const int current = static_cast<int>(axes_.size()) - 1;

  if (state_ == State::kExpectInsertion) {
    const double to_tip = (p - last_press_).norm();
    if (to_tip <= eob) {
      outcome->kind = PressKind::kRepeatedTip;
      outcome->axis = current;
      outcome->node = graph_index_[axes_[current].nodes.back()];
      outcome->distance = to_tip;
      return Status::Ok();
    }
    // Nearest point of every axis polyline.
    double best_d = std::numeric_limits<double>::infinity();
    int best_axis = -1;
    int best_segment = -1;  // -1: the axis is a single point
    double best_along = 0.0;
    double best_length = 0.0;
    Eigen::Vector3d best_foot = Eigen::Vector3d::Zero();
    for (int a = 0; a < static_cast<int>(axes_.size()); ++a) {
      const InternalAxis& axis = axes_[a];
      const int num_points =
          static_cast<int>(axis.nodes.size()) + (axis.base >= 0 ? 1 : 0);
      if (num_points == 1) {
        const Eigen::Vector3d q = AxisPoint(axis, 0);
        const double d = (p - q).norm();
        if (d < best_d) {
          best_d = d;
          best_axis = a;
          best_segment = -1;
          best_foot = q;
        }
        continue;
      }
      for (int k = 0; k + 1 < num_points; ++k) {
        const Eigen::Vector3d s0 = AxisPoint(axis, k);
        const Eigen::Vector3d s1 = AxisPoint(axis, k + 1);
        const Eigen::Vector3d ab = s1 - s0;
        const double length2 = ab.squaredNorm();
        double t = 0.0;
        if (length2 > 0.0) t = std::clamp((p - s0).dot(ab) / length2, 0.0, 1.0);
        const Eigen::Vector3d foot = s0 + t * ab;
        const double d = (p - foot).norm();
        if (d < best_d) {
          best_d = d;
          best_axis = a;
          best_segment = k;
          best_length = std::sqrt(length2);
          best_along = t * best_length;
          best_foot = foot;
        }
      }
    }
    if (!(best_d <= options_.insertion_tolerance)) {
      return Status::InvalidInput(
          where + ": insertion point is " + Centimetres(best_d) +
          " from the nearest digitized axis (insertion_tolerance " +
          Centimetres(options_.insertion_tolerance) +
          "); after an end of branch the next point must lie on an already "
          "digitized axis");
    }
    PendingInsertion ins;
    ins.bearing_axis = best_axis;
    ins.press = p;
    const InternalAxis& bearing = axes_[best_axis];
    if (best_segment < 0) {
      ins.bearing_node = AxisPointId(bearing, 0);
      ins.attachment = nodes_[ins.bearing_node].position;
    } else {
      const double from_end = best_length - best_along;
      if (std::min(best_along, from_end) <= options_.split_min_distance) {
        const int k = best_along <= from_end ? best_segment : best_segment + 1;
        ins.bearing_node = AxisPointId(bearing, k);
        ins.attachment = nodes_[ins.bearing_node].position;
      } else {
        ins.split_segment = best_segment;
        ins.attachment = best_foot;
      }
    }
    outcome->kind = PressKind::kInsertion;
    outcome->axis = current + 1;
    outcome->bearing_axis = best_axis;
    outcome->distance = best_d;
    outcome->attachment = ins.attachment;
    if (ins.split_segment >= 0) {
      outcome->splits_internode = true;
      outcome->split_from =
          graph_index_[AxisPointId(bearing, ins.split_segment)];
      outcome->split_to =
          graph_index_[AxisPointId(bearing, ins.split_segment + 1)];
    } else {
      outcome->bearing_node = graph_index_[ins.bearing_node];
    }
    InternalAxis branch;
    branch.parent_axis = best_axis;
    branch.order = bearing.order + 1;
    axes_.push_back(branch);  // invalidates `bearing`
    pending_ = true;
    pending_insertion_ = ins;
    state_ = State::kOnBranch;
    last_press_ = p;
    return Status::Ok();
  }

  // State::kOnBranch.
  if (pending_) {
    if ((p - pending_insertion_.press).norm() <= eob) {
      return Status::InvalidInput(
          where +
          ": the branch ends at its insertion point (no node digitized on "
          "it); press the first node of the branch");
    }
    const PendingInsertion ins = pending_insertion_;
    int base = ins.bearing_node;
    if (ins.split_segment >= 0) {
      base = static_cast<int>(nodes_.size());
      nodes_.push_back({ins.attachment, 0, true});
      InternalAxis& bearing = axes_[ins.bearing_axis];
      // Segment k of a branch polyline ends at nodes[k]; of the trunk, at
      // nodes[k + 1].
      const int insert_at = ins.split_segment + (bearing.base >= 0 ? 0 : 1);
      bearing.nodes.insert(bearing.nodes.begin() + insert_at, base);
    }
    const int id = static_cast<int>(nodes_.size());
    nodes_.push_back({p, press.source_line, false});
    InternalAxis& branch = axes_[current];
    branch.base = base;
    branch.nodes.push_back(id);
    pending_ = false;
    if (ins.split_segment >= 0) {
      RebuildGraph();
    } else {
      graph_index_.push_back(
          graph_.AddNode(graph_index_[base], EdgeType::kBranch, p, 0.0,
                         DefaultBranchTypeForOrder(branch.order)));
      if (press.source_line > 0) {
        graph_.mutable_node(graph_index_[id]).features["digitizer_line"] =
            std::to_string(press.source_line);
      }
    }
    last_press_ = p;
    outcome->kind = PressKind::kNode;
    outcome->axis = current;
    outcome->node = graph_index_[id];
    outcome->node_in_axis = 0;
    outcome->distance = (p - nodes_[base].position).norm();
    outcome->bearing_axis = ins.bearing_axis;
    outcome->bearing_node = graph_index_[base];
    outcome->attachment = nodes_[base].position;
    if (ins.split_segment >= 0) {
      outcome->splits_internode = true;
      outcome->split_node = graph_index_[base];
    }
    return Status::Ok();
  }

  InternalAxis& axis = axes_[current];
  const int tip = axis.nodes.back();
  const double step = (p - last_press_).norm();
  if (step <= eob) {
    state_ = State::kExpectInsertion;
    outcome->kind = PressKind::kEndOfBranch;
    outcome->axis = current;
    outcome->node = graph_index_[tip];
    outcome->distance = step;
    return Status::Ok();
  }
  const int id = static_cast<int>(nodes_.size());
  nodes_.push_back({p, press.source_line, false});
  axis.nodes.push_back(id);
  graph_index_.push_back(graph_.AddNode(graph_index_[tip], EdgeType::kSuccessor,
                                        p, 0.0,
                                        DefaultBranchTypeForOrder(axis.order)));
  if (press.source_line > 0) {
    graph_.mutable_node(graph_index_[id]).features["digitizer_line"] =
        std::to_string(press.source_line);
  }
  last_press_ = p;
  outcome->kind = PressKind::kNode;
  outcome->axis = current;
  outcome->node = graph_index_[id];
  outcome->node_in_axis = static_cast<int>(axis.nodes.size()) - 1;
  outcome->distance = (p - nodes_[tip].position).norm();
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
  for (const DigitizerPoint& point : recording.points) {
    Status status = regulation.AddPoint(point.position, point.line,
                                        recording.source_name, nullptr);
    if (!status.ok()) return status;
  }
  *graph = regulation.graph();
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
